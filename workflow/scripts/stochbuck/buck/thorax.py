"""Torso loading record: the interface the rib-cage model (a later issue) will consume.

The rib cage needs, per recorded step, the thorax segment's pose in the buck frame and every
restraint load acting on it: belt node forces (with their points), airbag chest forces and the
side-structure / steering-rim contact resultants with their centres of pressure. run.py fills a
ThoraxLoadHistory with exactly that; the peak rib strains and chest deflection stay NaN in the
peaks table until the rib-cage issue turns this history into strains.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

LOAD_SOURCES = ("belt", "airbag", "side_structure", "steering_rim")


@dataclass
class ThoraxLoadHistory:
    """Arrays over recorded steps (buck frame, SI units).

    t_s (n,); position_m (n, 3) thorax CoM; quat_xyzw (n, 4) thorax orientation (x forward
    normal to the torso line, z along it); loads[source] = (points_m (n, k, 3),
    forces_n (n, k, 3)) with k load points per source (a zero force where a source is inactive).
    """

    t_s: list = field(default_factory=list)
    position_m: list = field(default_factory=list)
    quat_xyzw: list = field(default_factory=list)
    loads: dict = field(default_factory=lambda: {s: ([], []) for s in LOAD_SOURCES})

    def append(self, t_s: float, position, quat, loads: dict) -> None:
        self.t_s.append(t_s)
        self.position_m.append(np.asarray(position, float))
        self.quat_xyzw.append(np.asarray(quat, float))
        for source in LOAD_SOURCES:
            points, forces = loads[source]
            self.loads[source][0].append(np.asarray(points, float).reshape(-1, 3))
            self.loads[source][1].append(np.asarray(forces, float).reshape(-1, 3))

    def as_arrays(self) -> dict:
        """Stacked numpy arrays (the form the rib-cage model reads)."""
        out = {
            "t_s": np.asarray(self.t_s),
            "position_m": np.asarray(self.position_m).reshape(-1, 3),
            "quat_xyzw": np.asarray(self.quat_xyzw).reshape(-1, 4),
        }
        for source, (points, forces) in self.loads.items():
            out[f"{source}_points_m"] = np.asarray(points)
            out[f"{source}_forces_n"] = np.asarray(forces)
        return out

    def resultant_n(self) -> np.ndarray:
        """Magnitude of the summed restraint force on the thorax at each recorded step."""
        total = 0.0
        for _, forces in self.loads.values():
            total = total + np.asarray(forces).sum(axis=1)
        return np.linalg.norm(np.asarray(total).reshape(-1, 3), axis=1)
