"""The coupled chest's compiled step (buck.chest_step) against the load objects' path it stands
for: the same belt, airbag, rim and side loads through `CoupledChest.step` and through
`_step_loads` (PointLoads handed to RibCage.step) give the same reactions, deflections, rib
strains and cage states, bit for bit: both run the same kernels and add in the same order, so
the equality holds on any machine."""

import numpy as np
import pytest

from stochbuck.buck.belt_path import ellipsoid_surface
from stochbuck.buck.chest import CoupledChest
from stochbuck.ribcage import RibCage

SEMI_M = np.array([0.110, 0.165, 0.135])  # the thorax ellipsoid of the buck config
DT_S = 2e-4


def _loaded_chests(repo):
    """Two coupled chests with the same belt contact: 14 nodes down the chest's front."""
    chests = [
        CoupledChest(RibCage.from_config(repo / "config" / "ribcage.yaml"), DT_S, 1)
        for _ in range(2)
    ]
    t = np.linspace(0.0, 1.0, 14)[:, None]
    direction = (1.0 - t) * np.array([1.0, 0.5, 0.6]) + t * np.array([1.0, -0.5, -0.6])
    points, normals = ellipsoid_surface(direction, np.tile(SEMI_M, (14, 1)))
    for chest in chests:
        chest.node_offsets(points, normals, (np.zeros(3), np.eye(3)))
    return chests, normals


def _loads(k: int, normals: np.ndarray):
    """Step k's loads, world = thorax frame turned a little: the belt pressing harder with
    time, a bag pushing from 20 steps on, the upper arm from 26, the rim from 30 and the door
    pad from 31 steps on."""
    angle = 0.01 * k
    rot = np.array(
        [[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0, 0, 1.0]]
    )
    pose = (np.array([0.001 * k, 0.0, 0.0]), rot)
    belt = -(40.0 * k) * normals @ rot.T
    bag = None
    if k >= 20:
        bag = (np.array([0.35, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]), 0.25, 0.33,
               np.array([-30.0 * (k - 20), 0.0, 0.0]))  # fmt: skip
    rim = ([np.array([0.10, y, -0.08]) for y in (-0.04, 0.0, 0.04)],
           [np.array([-100.0, 0.0, 10.0])] * 3 if k >= 30 else [np.zeros(3)] * 3, False)  # fmt: skip
    # the door pad and the arm it pushes load the same flank, so their sums overlap
    door = ([np.array([0.0, 0.15, -0.02])], [np.array([0.0, -50.0 * max(k - 30, 0), 0.0])], True)
    arm = ([np.array([0.01, 0.15, -0.04]), np.array([0.02, 0.15, 0.0])],
           [np.array([5.0, -30.0 * max(k - 25, 0), 0.0])] * 2, True)  # fmt: skip
    velocity = (np.array([-0.3 * k, 0.01 * k, 0.0]), np.array([0.0, 0.0, 0.05 * k]))
    return belt, bag, [rim, door, arm], pose, velocity


@pytest.mark.parametrize("frozen", [False, True])
def test_the_compiled_step_equals_the_load_objects_path(repo, frozen):
    (fused, reference), normals = _loaded_chests(repo)
    if frozen:  # a failed cage passes its loads to the thorax on both paths
        fused.cage.status = reference.cage.status = "unstable: test"
    for k in range(60):
        belt, bag, others, pose, (lin, ang) = _loads(k, normals)
        got = fused.step(belt, bag, others, pose, lin, ang)
        groups = reference._point_groups(others, *pose)
        motion = reference._frame_motion(pose[1], lin, ang)
        expected = reference._step_loads(belt, bag, groups, *pose, motion)
        np.testing.assert_array_equal(got[0], expected[0])
        np.testing.assert_array_equal(got[1], expected[1])
        assert fused.deflection_m == reference.deflection_m
    np.testing.assert_array_equal(fused.cage.displacement_m, reference.cage.displacement_m)
    np.testing.assert_array_equal(fused.cage.rib_strains(), reference.cage.rib_strains())
    np.testing.assert_array_equal(
        fused.cage.peak_rib_strain_array(), reference.cage.peak_rib_strain_array()
    )
    np.testing.assert_array_equal(fused.f_n, reference.f_n)
    # the compiled step yields the joints itself (their plastic rotation and next correction)
    plastic = fused.cage.yielding.plastic_rad
    np.testing.assert_array_equal(plastic, reference.cage.yielding.plastic_rad)
    np.testing.assert_array_equal(
        fused.cage.yield_node_forces(), reference.cage.yield_node_forces()
    )
    if not frozen:
        assert fused.deflection_m > 0.005  # the belt and the bag have pushed the chest in
        assert np.count_nonzero(plastic) > 0  # and some ribs have yielded
