"""In-situ stress in a jointed model: it starts in equilibrium, and joint strength applies to the total traction."""
import numpy as np
import pytest

import fdem
from fdem.errors import SceneError
from fdem.kernels.joints import SOFTENING_INTEGRAL
from tests.conftest import scene_from_text
from verification.cases.joint_energy import OneJoint

BLOCK = """
[geometry]
mesh_size = 0.25
rectangles = [{ name = "block", corner = [0.0, 0.0], size = [2.0, 1.0], material = "rock" }]
[materials.rock]
density = 2700.0
youngs_modulus = 30e9
poisson_ratio = 0.25
tensile_strength = 5e6
cohesion = 20e6
pf = 3e11
[in_situ_stress]
sxx = -10e6
syy = -4e6
sxy = 2e6
[[mechanical_bc]]
boundary = "block.left"
type = "fixed"
[[mechanical_bc]]
boundary = "block.right"
type = "fixed"
[[mechanical_bc]]
boundary = "block.top"
type = "fixed"
[[mechanical_bc]]
boundary = "block.bottom"
type = "fixed"
[time]
steps = 400
"""


def test_prestressed_jointed_block_starts_at_rest(tmp_path):
    """Fixed edges and a uniform in-situ stress (with shear): the joints carry their share from the start
    (Cohesion.in_situ_offsets inverts their pre-peak laws), so nothing moves. Bound: kinetic energy below 1e-9 J
    after 400 steps (it is about 1e-17 J); with the offsets zeroed the joints' share of the pre-stress, some
    200 J here, is released as waves."""
    sim = fdem.Simulation(scene_from_text(tmp_path, BLOCK))
    assert sim.has("cohesion")
    sim.run(steps=400)
    ke = 0.5 * (sim.model.node_mass[:, None] * sim.node_v ** 2).sum()
    assert ke < 1e-9, ke
    assert not sim.effect("cohesion").damage.any()


def test_in_situ_tension_beyond_the_joints_strength_is_refused(tmp_path):
    """A pre-stress the joints cannot carry is bad input, named, not a silent start beyond the peak."""
    with pytest.raises(SceneError) as e:
        fdem.Simulation(scene_from_text(tmp_path, BLOCK.replace("sxx = -10e6", "sxx = 6e6")))
    assert e.value.key == "in_situ_stress" and "ft = 5e+06" in str(e.value)


def test_joint_under_in_situ_compression_opens_only_past_ft_in_total():
    """A joint whose offset carries sigma_n0 = -2 ft: pulling it apart first unloads the compression, and damage
    starts only where the total traction reaches ft: at the peak opening of the law less the offset."""
    L, ft, pf = 0.1, 1e6, 1e10
    sig_n0 = -2.0 * ft
    offset = [sig_n0 * L / pf, 0.0]
    op = 2.0 * ft * L / pf
    joint = OneJoint(L, ft, 2e6, pf, GI=1e-4 * SOFTENING_INTEGRAL * ft, GII=SOFTENING_INTEGRAL * 2e6, offset=offset)
    joint.step()                                           # at rest: the joint carries sigma_n0
    assert abs(joint.tractions()[0, 0] - sig_n0) < 1e-9 * ft
    # the normal of triangle A points to -y here (t = +x, n = (t_y, -t_x)): opening moves B along -y
    joint.x[2:, 1] = -(op - offset[0]) * 0.999
    joint.step()
    assert joint.damage.max() == 0.0
    joint.x[2:, 1] = -(op - offset[0]) - 0.01 * 1e-4
    joint.step()
    assert joint.damage.max() > 0.0
