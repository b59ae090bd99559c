"""NASS/CDS codes: the conversions of angles and intrusion classes, the NASS 2015 SAS-format
labels, and decoding a column of codes, labels or both.

Conventions (angles as in the study spec, "Crash-angle convention"):

- PDOF in degrees on (-180, 180]: 0 = frontal, negative = from the left = near side for the
  driver. NASS PDOF 0..359 (clockwise seen from above) maps by wrapping: 345 -> -15.
- PDOF from the delta-V components, when PDOF1 is lost: NASS DVLONG < 0 for a frontal impact
  and DVLAT > 0 when the force comes from the left (checked on the 2015 tables: every vehicle
  with left-side damage, GAD1 = L, and every 10 and 11 o'clock DOF1 has DVLAT > 0). The force
  comes from the direction opposite to the velocity change, so
  pdof_deg = atan2(-DVLAT, -DVLONG). Components are whole km/h, so at low delta-V the angle is
  coarse (a 1 km/h step at 20 km/h is about 3 deg); such values are treated as exact.
- Clock directions (pdo1, 1..12) are interval-censored: hour h covers 30*h +- 15 deg, e.g.
  11 o'clock -> -30 deg in [-45, -15], 12 -> [-15, 15], 1 -> [15, 45]. Exact values have
  pdof_lo_deg == pdof_hi_deg == pdof_deg.
- Intrusion magnitudes are NASS classes (cm): 3-7, 8-14, 15-29, 30-45, 46-60, >= 61, i.e. the
  mm intervals [30, 80), [80, 150), [150, 300), [300, 460), [460, 610), [610, inf). Less than
  3 cm is not coded: "not intruded" rows carry 0 mm with the interval [0, 30). The point
  value of a class is its midpoint (the lower bound for the open class); fits use the interval.
  `INTRUSION_THRESHOLD_MM` is the coding threshold.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

CLOCK_HALF_WIDTH_DEG = 15.0
NEAR_SIDE_PDOF_DEG = (-45.0, 0.0)
# Clock directions 10..2: a clock-coded near-side cohort (11 and 12 o'clock only) cannot
# identify both mu and sigma, so the PDOF normal is fitted on this frontal window instead.
FRONTAL_PDOF_WINDOW_DEG = (-75.0, 75.0)
INTRUSION_THRESHOLD_MM = 30.0
# NASS intrusion magnitude classes 1..6 as [lower, upper) in mm (class 6 is open-ended).
INTRUSION_CLASS_MM = {
    1: (30.0, 80.0),
    2: (80.0, 150.0),
    3: (150.0, 300.0),
    4: (300.0, 460.0),
    5: (460.0, 610.0),
    6: (610.0, np.inf),
}
# intrus_p of the 2000-2014 extract: the classes converted to inches (README of the data).
INTRUS_P_INCH_TO_CLASS = {2.0: 1, 4.5: 2, 9.0: 3, 15.0: 4, 21.0: 5, 24.0: 6}


# ---- NASS 2015 SAS-format labels (nass2015formats.sas), for tables relabelled upstream ----

_ROWS = ["FRONT", "SECOND", "THIRD", "FOURTH", "FIFTH"]
SEATPOS_LABELS = {97: "UNENCLOSED AREA", 98: "OTHER SEAT"}
for _row, _name in enumerate(_ROWS, start=1):
    _side = " SIDE" if _name == "FRONT" else ""
    SEATPOS_LABELS.update(
        {
            10 * _row + 1: f"{_name} LEFT{_side}",
            10 * _row + 2: f"{_name} MIDDLE",
            10 * _row + 3: f"{_name} RIGHT{_side}",
            10 * _row + 4: f"{_name} OTHER",
            10 * _row + 5: f"{_name} ON/IN LAP",
            10 * _row + 9: f"UNKNOWN SEAT, {_name} ROW",
        }
    )
AIS_LABELS = {
    0: "NOT INJURED",
    1: "MINOR INJURY",
    2: "MODERATE INJURY",
    3: "SERIOUS INJURY",
    4: "SEVERE INJURY",
    5: "CRITICAL INJURY",
    6: "MAXIMUM INJURY",
}
# Codes 7 and 9 share this label; both mean "injured, severity unknown" -> NA severity.
AIS_NA_LABELS = ("INJURED, UNK SEV", "NOT COLLECTED", "UNK IF INJURED", "NOT AIS98-COMPATIBLE")
BODYREG_LABELS = {
    0: "WHOLE",
    1: "HEAD",
    2: "FACE",
    3: "NECK",
    4: "THORAX",
    5: "ABDOMEN",
    6: "SPINE",
    7: "UPPER EXTREMITY",
    8: "LOWER EXTREMITY",
    9: "UNSPECIFIED",
}
AGE_LABELS = {0: "LESS THAN ONE YR", 97: "97 YEARS + OVER"}
ROLLOVER_LABELS = {0: "NO ROLLOVER", 1: "1 QUARTER TURN", 17: ">16 QTR TURNS", 98: "END-OVER-END"}
ROLLOVER_LABELS.update({n: f"{n} QUARTER TURNS" for n in range(2, 17)})
ROLINDIR_LABELS = {
    0: "NO ROLLOVER",
    1: "ROLL RIGHT - PRIMARILY ABOUT THE LONG AXIS",
    2: "ROLL LEFT - PRIMARILY ABOUT THE LONG AXIS",
    8: "ROLLOVER END-OVER-END",
}
DV_LABELS = {0: "LESS THAN 0.5KPH", 160: "159.5 KPH + OVER"}
DV_COMPONENT_LABELS = {-160: "-159.5KPH + OVER", 0: "ZERO", 160: "159.5 KPH + OVER"}
GAD_LABELS = {
    "F": "FRONT",
    "R": "RIGHT SIDE",
    "L": "LEFT SIDE",
    "B": "BACK/TRK BACK",
    "T": "TOP",
    "U": "UNDERCARRIAGE",
}
INLOC_LABELS = {
    11: "FRONT ROW - LEFT",
    12: "FRONT ROW - MIDDLE",
    13: "FRONT ROW - RIGHT",
    21: "SECOND ROW - LEFT",
    22: "SECOND ROW - MIDDLE",
    23: "SECOND ROW - RIGHT",
    31: "THIRD ROW - LEFT",
    32: "THIRD ROW - MIDDLE",
    33: "THIRD ROW - RIGHT",
    41: "FOURTH ROW - LEFT",
    42: "FOURTH ROW - MIDDLE",
    43: "FOURTH ROW - RIGHT",
    51: "FIFTH ROW - LEFT",
    52: "FIFTH ROW - MIDDLE",
    53: "FIFTH ROW - RIGHT",
    88: "MULTIPLE/OTHER SEVERE INTRUSIONS",
    97: "CATASTROPHIC",
    98: "OTH ENCLOSE AREA",
}
INCOMP_IP = (2, 3, 4)  # instrument panel left, centre, right
INCOMP_TOE_PAN = (5,)
INCOMP_LABELS = {
    1: "STEER ASSEMBLY",
    2: "INSTR PANEL LEFT",
    3: "INSTR PANEL CTR",
    4: "INSTR PANEL RT",
    5: "TOE PAN",
    6: "A (A1/A2)-PILLAR",
    7: "B-PILLAR",
    8: "C-PILLAR",
    9: "D-PILLAR",
    10: "SIDE PANEL- FWD OF THE A1/A2 PILLAR",
    11: "DOOR PANEL",
    12: "SIDE PANEL- REAR OF THE A1/A2 PILLAR",
    13: "ROOF/CONVERT TOP",
    14: "ROOF SIDE RAIL",
    15: "WINDSHIELD",
    16: "WINDSHIELD HDR",
    17: "WINDOW FRAME",
    18: "FLOOR PAN (INCLUDES SILL)",
    19: "BACKLIGHT HEADER",
    20: "FRONT SEAT BACK",
    21: "SECOND SEAT BACK",
    22: "THIRD SEAT BACK",
    23: "FOURTH SEAT BACK",
    24: "FIFTH SEAT BACK",
    25: "SEAT CUSHION",
    26: "BACK DOOR/PANEL",
    27: "OTHER INTERIOR COMPONENT",
    30: "HOOD",
    31: "OUTSIDE SURFACE OF THIS VEH",
    32: "OTH EXTERIOR OBJ IN THE ENVIR",
    33: "UNK EXTERIOR OBJ",
    34: "GRAB HANDLES",
    35: "DOOR/FORWARD UPPER QUADRANT",
    36: "DOOR/FORWARD LOWER QUADRANT",
    37: "DOOR/REAR UPPER QUADRANT",
    38: "DOOR/REAR LOWER QUADRANT",
    41: "DOOR/UNDETERMINED LOCATION",
    96: "MULTIPLE/OTHER SEVERE INTRUSIONS",
    97: "CATASTROPHIC",
    98: "INTRUSION OF EXTERIOR UNLIST COMPONENT",
}
INMAG_LABELS = {
    1: "3-7 CENTIMETERS",
    2: "8-14 CENTIMETERS",
    3: "15-29 CENTIMETER",
    4: "30-45 CENTIMETER",
    5: "46-60 CENTIMETER",
    6: "61 OR MORE CM",
    7: "CATASTROPHIC",
    8: "MULTIPLE/OTHER SEVERE INTRUSIONS",
}
PDOF_NA_LABELS = ("NON HORIZONTAL FORCE", "UNKNOWN")
COMMON_NA_LABELS = ("UNKNOWN", "NON CDS VEHICLE", "NOT COLLECTED", "NOT COLLECTED FOR THIS OCC")


# ---- angle and class conversions --------------------------------------------------------


def nass_pdof_to_study_deg(pdof_nass) -> np.ndarray:
    """NASS PDOF 0..359 deg -> (-180, 180] deg (345 -> -15); anything else -> NaN."""
    p = np.asarray(pdof_nass, dtype=float)
    valid = (p >= 0) & (p < 360)
    return np.where(valid, 180.0 - np.mod(180.0 - p, 360.0), np.nan)


def pdof_from_components_deg(dvlong_kmh, dvlat_kmh) -> np.ndarray:
    """Study-convention PDOF from NASS DVLONG/DVLAT (see module docstring for the signs)."""
    dvlong = np.asarray(dvlong_kmh, dtype=float)
    dvlat = np.asarray(dvlat_kmh, dtype=float)
    angle = np.degrees(np.arctan2(-dvlat, -dvlong)) + 0.0  # + 0.0 turns -0.0 into 0.0
    angle = np.where(angle == -180.0, 180.0, angle)  # keep the half-open range (-180, 180]
    return np.where((dvlong == 0) & (dvlat == 0), np.nan, angle)


def clock_to_pdof_deg(clock) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clock direction 1..12 -> (centre, lower, upper) in deg; 6 o'clock is [165, 195]."""
    h = np.asarray(clock, dtype=float)
    valid = np.isin(h, np.arange(1, 13))
    centre = np.where(valid, nass_pdof_to_study_deg(np.mod(30.0 * h, 360.0)), np.nan)
    return centre, centre - CLOCK_HALF_WIDTH_DEG, centre + CLOCK_HALF_WIDTH_DEG


def clock_selection_window_deg(window_deg=NEAR_SIDE_PDOF_DEG) -> tuple[float, float]:
    """Union of the clock intervals that overlap `window_deg` ([-45, 15] for [-45, 0]).

    A clock-coded case is selected when its interval overlaps the window, so the selected
    population, in true PDOF, is this union: the truncation of an interval-censored fit.
    """
    _, lo, hi = clock_to_pdof_deg(np.arange(1, 13))
    keep = (lo < window_deg[1]) & (hi > window_deg[0])
    return float(lo[keep].min()), float(hi[keep].max())


def intrusion_interval_mm(class_code) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """NASS class (0 = none, 1..6, 7/8 = catastrophic/multiple) -> (point, lower, upper) mm.

    Catastrophic and "multiple/other severe" intrusions are intruded with unknown magnitude:
    [30 mm, inf). Other values -> NaN.
    """
    code = np.asarray(class_code, dtype=float)
    lo = np.full(code.shape, np.nan)
    hi = np.full(code.shape, np.nan)
    lo[code == 0], hi[code == 0] = 0.0, INTRUSION_THRESHOLD_MM
    for k, (a, b) in INTRUSION_CLASS_MM.items():
        lo[code == k], hi[code == k] = a, b
    severe = np.isin(code, (7, 8))
    lo[severe], hi[severe] = INTRUSION_THRESHOLD_MM, np.inf
    point = np.where(np.isfinite(hi), 0.5 * (lo + hi), lo)
    point = np.where(code == 0, 0.0, point)
    return point, lo, hi


# ---- decoding of codes and labels ---------------------------------------------------------


def _norm_label(text: str) -> str:
    return " ".join(str(text).split()).casefold()


def _decode(
    values: pd.Series,
    labels: dict,
    where: str,
    notes: list[str],
    na_labels=COMMON_NA_LABELS,
    valid=None,
) -> pd.Series:
    """NASS codes from a column of codes, SAS labels or a mix; returns float codes, NaN if unknown.

    `labels` maps code -> label; `na_labels` are labels meaning "unknown"; `valid(codes)` says
    which numeric codes are real values (special numeric codes such as 999 become NaN).
    Labels that match nothing become NaN and are listed in `notes`.
    """
    reverse: dict[str, float | None] = {_norm_label(t): None for t in na_labels}
    for code, label in labels.items():
        key = _norm_label(label)
        # a label shared by two codes cannot be mapped back
        reverse[key] = float(code) if key not in reverse else None
    unmatched = []
    mapping = {}
    for raw in pd.unique(values.dropna()):
        if isinstance(raw, (int, float, np.integer, np.floating)):
            mapping[raw] = float(raw)
            continue
        text = str(raw).strip()
        try:
            mapping[raw] = float(text)
        except ValueError:
            key = _norm_label(text)
            if key in reverse:
                code = reverse[key]
                mapping[raw] = np.nan if code is None else code
            else:
                mapping[raw] = np.nan
                unmatched.append(text)
    if unmatched:
        shown = ", ".join(repr(t) for t in sorted(unmatched)[:5])
        more = f" and {len(unmatched) - 5} more" if len(unmatched) > 5 else ""
        notes.append(f"{where}: unknown labels set to NA: {shown}{more}")
    codes = values.map(mapping).astype(float)
    if valid is not None:
        codes = codes.where(valid(codes))
    return codes


def _numeric(values: pd.Series, where: str) -> pd.Series:
    """A column that must be numeric: text that is not a number is a ValueError."""
    out = pd.to_numeric(values, errors="coerce")
    bad = values.notna() & out.isna()
    if bad.any():
        example = values[bad].iloc[0]
        raise ValueError(f"{where}: non-numeric value {example!r} in a numeric column")
    return out.astype(float)
