"""Published phase-5 results (Iraeus 2015, study.md Phase 5): the data the DOE is compared with.

Validation data only, never a search target. The grid the DOE runs is config["mechanisms"].
"""

from __future__ import annotations

# published AIS3+ risk, 30-year-old, keyed (pdof_deg, delta_v_kmh); cells not listed were not run
PUBLISHED_AIS3_AGE30 = {
    (-15.0, 40.0): 0.00, (-15.0, 50.0): 0.08, (-15.0, 60.0): 0.28, (-15.0, 70.0): 0.68,
    (-15.0, 80.0): 0.90,
    (-25.0, 30.0): 0.00, (-25.0, 40.0): 0.00, (-25.0, 50.0): 0.15, (-25.0, 60.0): 0.42,
    (-25.0, 70.0): 0.95, (-25.0, 80.0): 0.99,
    (-35.0, 30.0): 0.00, (-35.0, 40.0): 0.59, (-35.0, 50.0): 0.84, (-35.0, 60.0): 0.95,
    (-35.0, 70.0): 0.99,
    (-45.0, 30.0): 0.01, (-45.0, 40.0): 0.70, (-45.0, 50.0): 0.93, (-45.0, 60.0): 1.00,
}  # fmt: skip
# delta-V at 50 % AIS3+ risk (30-year-old), km/h, as (low, high) per PDOF
PUBLISHED_DV50_KMH = {-15.0: (62.0, 65.0), -25.0: (62.0, 65.0), -35.0: (37.0, 38.0),
                      -45.0: (37.0, 38.0)}  # fmt: skip
# mechanism II starts between -25 and -35 deg
PUBLISHED_ONSET_PDOF_DEG = (-25.0, -35.0)
