"""fluid.scheme = 'auto': explicit sub-cycles in a solid step that needs few, one implicit solve in one that would need
more than fdem.effects.AUTO_SUBSTEPS; each branch the same bits as the scheme it takes, the mass balance kept, and
the scenes it does not fit refused by key."""
import numpy as np
import pytest

from fdem import effects
from fdem.bench import coupled
from fdem.errors import SceneError
from fdem.scene import parse_scene
from fdem.simulation import Simulation

H = 0.0198   # m: the bench's confined network block at 3k triangles (its explicit fluid needs 3 sub-steps a step)


def run(scheme, steps=40):
    sim = Simulation(coupled.network_scene(H, scheme))
    coupled.fill_network(sim)
    subs = []
    for _ in range(steps):
        sim.step()
        subs.append(sim.effect("fluid_flow").subcycles_last)
    return sim, subs


@pytest.mark.parametrize("threshold, twin", [(1, "implicit"), (10 ** 6, "explicit")])
def test_auto_takes_the_scheme_its_threshold_picks(monkeypatch, threshold, twin):
    """At a threshold below the sub-steps every solid step needs, auto is the implicit scheme bit for bit; at one
    above them, the explicit scheme bit for bit; its count of implicit steps says which."""
    monkeypatch.setattr(effects, "AUTO_SUBSTEPS", threshold)
    auto, subs = run("auto")
    ref, ref_subs = run(twin)
    fa, fr = auto.effect("fluid_flow"), ref.effect("fluid_flow")
    for k in ("p", "e", "s", "V"):
        assert np.array_equal(getattr(fa, k), getattr(fr, k)), k
    assert np.array_equal(auto.node_x, ref.node_x)
    assert fa.implicit_steps == (40 if twin == "implicit" else 0)
    if twin == "explicit":
        assert subs == ref_subs and max(subs) > 1      # the block's fluid does need sub-steps
    else:
        assert subs == [1] * 40


def test_auto_switches_both_ways_and_keeps_the_mass_balance(monkeypatch):
    """Explicit for 15 steps, implicit for 15, explicit again for 10 (the threshold moved between them): the state
    passes between the schemes, and the fluid's mass balance (injected = stored + out) holds to rounding, 1e-12
    relative, as in either scheme."""
    sim = Simulation(coupled.network_scene(H, "auto"))
    coupled.fill_network(sim)
    fl = sim.effect("fluid_flow")
    for threshold, steps in ((10 ** 6, 15), (1, 15), (10 ** 6, 10)):
        monkeypatch.setattr(effects, "AUTO_SUBSTEPS", threshold)
        for _ in range(steps):
            sim.step()
        assert fl.subcycles_last == (1 if threshold == 1 else 3)
    assert fl.implicit_steps == 15
    _, err = fl.mass_balance()
    assert abs(err) < 1e-12
    assert np.isfinite(fl.p).all() and fl.p.max() <= coupled.NETWORK_P_IN * 1.01   # bounded by the inlet's pressure


def test_auto_is_refused_where_it_cannot_choose():
    raw = {"geometry": {"mesh_size": 0.25, "rectangles": [{"name": "b", "corner": [0, 0], "size": [1, 1],
                                                           "material": "rock"}]},
           "materials": {"rock": {"density": 2700.0, "youngs_modulus": 1e10, "poisson_ratio": 0.2}},
           "fluid": {"scheme": "auto"}, "time": {"steps": 1}}
    with pytest.raises(SceneError, match="fluid.scheme"):
        parse_scene(dict(raw, model={"rigid": True}), "<rigid>")
    with pytest.raises(SceneError, match="fluid.subcycles"):
        parse_scene(dict(raw, fluid={"scheme": "auto", "subcycles": 4}), "<subcycles>")


def test_the_scene_reference_names_the_threshold():
    from fdem.scene import schema_markdown
    assert f"more than {effects.AUTO_SUBSTEPS} fluid sub-steps" in schema_markdown()
