"""joints.newly_softening: the joints that passed their peak since the last call, each reported once (the fluid's
'softening' entry, fluid.enter_joints), against the NumPy expression it replaces."""
import numpy as np

from fdem.kernels import joints


def test_newly_softening_reports_each_joint_once_as_numpy_would():
    rng = np.random.default_rng(3)
    nj = 500
    damage = np.zeros((nj, 2))
    reported = rng.random(nj) < 0.1            # broken at the start: reported already
    for _ in range(6):
        grow = rng.random((nj, 2)) < 0.05       # a few ends start to soften, at either end
        damage[grow] += rng.random(grow.sum())
        expected = np.flatnonzero((damage.max(axis=1) > 0.0) & ~reported)
        before = reported.copy()
        got = joints.newly_softening(damage, reported)
        assert got.dtype == np.int64 and np.array_equal(got, expected)
        assert np.array_equal(reported, before | np.isin(np.arange(nj), expected))
    assert len(joints.newly_softening(damage, reported)) == 0        # nothing new: nothing again
    one_end = np.zeros((3, 2))
    one_end[2, 1] = 1e-12                       # damage at the second end only counts
    assert list(joints.newly_softening(one_end, np.zeros(3, bool))) == [2]
