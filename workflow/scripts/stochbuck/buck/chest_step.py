"""The coupled chest's per-step arithmetic in one compiled call (buck.chest.CoupledChest.step).

A coupling step used to pass through some two hundred Python calls: the belt's pressing forces,
the airbag's push, a PointLoads object per contact group, the cage's load sum into LoadResult
objects, its backward-Euler step and its commit. `coupled_cage_step` runs the same kernels in
the same order, so every sum is rounded as before (the peaks and histories are bit-identical):
pressing_forces, airbag_node_forces, the load sum of RibCage.evaluate_loads
(ribcage.loads.summed_point_loads), kernels.advance and, when the step is sound,
kernels.commit and the yielding joints' commit (yielding.joint_forces with update, whose
correction the next step adds; RibCage.finish_coupled_step keeps it). The frame changes of the
contact groups, the frame's motion and the cage's status stay in Python (numpy's small matrix
products round as OpenBLAS does; chest.py).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..ribcage.kernels import advance, commit
from ..ribcage.loads import summed_point_loads
from ..ribcage.yielding import joint_forces
from .chest_kernels import airbag_node_forces, pressing_forces


@njit(cache=True)
def coupled_cage_step(
    c, first, start, factor, perm, dt_s, share, belt_forces_w, rot, normals_th,
    has_bag, skin0, bag_normal, bag_area, front, hub_th, axis_th, bag_depth, bag_radius,
    bag_force_th, positions, skin_offset, normal, area, points, forces, bounds, radius,
    footprint, full_weight, frame, disp, vel, u, v, peak_site, peak_mid, correction,
    y_indptr, y_indices, y_data, y_k, y_scale, y_backbone, y_plastic,
):  # fmt: skip
    """One coupling step of the cage under the belt (share, the body nodes' forces
    belt_forces_w, world, their normals normals_th), the bag (has_bag; its patch arguments of
    airbag_node_forces, thorax frame) and the point-load groups (points, forces, bounds,
    radius, footprint, full_weight: summed_point_loads), thorax frame, and the yielding
    joints' free-DOF correction at u (internal forces, RibCage.yield_node_forces). Returns the
    belt nodes' pressing forces, the summed load (node forces, direct force and moment,
    resultant force and moment, contact flag), the stepped state (u1, v1, sound) and, if sound,
    the inertia of the committed step (force, moment), the chest deflection then (m) and the
    joints' correction at u1 after their yield there (y_*: yielding.joint_forces' arrays,
    y_plastic updated); zeros, nan and an empty correction when the step was not committed."""
    f_n, node_f = pressing_forces(share, belt_forces_w, rot, normals_th)
    if has_bag:
        if bag_force_th[0] != 0.0 or bag_force_th[1] != 0.0 or bag_force_th[2] != 0.0:
            bag_f = airbag_node_forces(
                skin0, bag_normal, bag_area, front, disp, hub_th, axis_th, bag_depth, bag_radius,
                bag_force_th,
            )  # fmt: skip
        else:
            bag_f = np.zeros_like(node_f)
        node_f = node_f + bag_f
    total, direct_f, direct_m, force_n, moment_n, contact = summed_point_loads(
        positions, skin_offset, normal, area, node_f, points, forces, bounds, radius, footprint,
        full_weight,
    )  # fmt: skip
    internal = np.zeros(total.size)  # RibCage.yield_node_forces: zero but on the free DOFs
    internal[c.free_dof] = correction
    u_new, v_new, sound = advance(
        c, first, start, factor, perm, dt_s, total + internal.reshape(total.shape), frame,
        positions, u, v,
    )  # fmt: skip
    inertia_f, inertia_m = np.zeros(3), np.zeros(3)
    deflection_m = np.nan
    next_correction = np.zeros(0)
    if sound:
        inertia_f, inertia_m = commit(
            c, dt_s, u_new, v_new, v, disp, vel, positions, peak_site, peak_mid
        )
        # RibCage.chest_deflection_mm(peak=False) * 1e-3 of the committed state
        upper, lower, w = c.mid_sternum
        deflection_m = (-((1.0 - w) * disp[upper, 0] + w * disp[lower, 0]) * 1e3) * 1e-3
        # YieldingJoints.commit(u_new)
        next_correction = np.zeros(u_new.size)
        joint_forces(
            y_indptr, y_indices, y_data, u_new, y_k, y_scale, y_backbone, y_plastic, True,
            next_correction,
        )  # fmt: skip
    return (
        f_n, total, direct_f, direct_m, force_n, moment_n, contact, u_new, v_new, sound,
        inertia_f, inertia_m, deflection_m, next_correction,
    )  # fmt: skip
