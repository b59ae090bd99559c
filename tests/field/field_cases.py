"""Shared tables of the field tests: the NASS/CDS paths, the thesis cohort flow, coded NHTSA
tables, synthetic clock, intrusion and EDR-matched samples, and the config's WinSMASH factor."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import special

from stochbuck import field

REPO = Path(__file__).resolve().parents[2]
NASS_DIR = REPO.parent / "shared" / "data" / "nass"
OCCUPANTS_CSV = NASS_DIR / "cds_occupants_2000_2014.csv"

needs_nass = pytest.mark.skipif(not NASS_DIR.is_dir(), reason=f"no NASS data at {NASS_DIR}")

# The thesis selection on the 2000-2014 extract, case years 2000-2012 (checked by hand: each
# step only removes rows, drivers are about 80 % of front-outboard occupants, the extract has
# no missing delta-V or age).
COHORT_N = [32644, 30718, 15126, 9424, 7462, 6098, 5897, 5897, 5897]
COHORT_WEIGHTED_N = [
    14200330.5,
    13004581.8,
    5344646.8,
    3171318.4,
    2600519.2,
    2139365.6,
    2097345.9,
    2097345.9,
    2097345.9,
]


# The bias the workflow removes from NASS delta-V (config validation.winsmash_factor).
WINSMASH_FACTOR = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["validation"][
    "winsmash_factor"
]


def coded_tables() -> dict[str, pd.DataFrame]:
    """Two cases in NHTSA numeric codes (as in NHTSA's own files, not relabelled)."""
    acc = pd.DataFrame(
        {"PSU": [2, 2], "CASENO": [1, 2], "RATWGT": [10.0, 30.0], "PSUSTRAT": [3, 3]}
    ).assign(YEAR=2015)
    veh = {"PSU": [2, 2], "CASENO": [1, 2], "VEHNO": [1, 1]}
    gv = pd.DataFrame(
        {
            **veh,
            "DVTOTAL": [30, np.nan],
            "DVLONG": [-29, -16],
            "DVLAT": [8, -12],
            "MODELYR": [2005, 9999],
            "ROLLOVER": [0, 2],
        }
    )
    ve = pd.DataFrame({**veh, "GAD1": ["F", "L"], "PDOF1": [345, 999]})
    oa = pd.DataFrame(
        {**veh, "OCCNO": [1, 1], "SEATPOS": [11, 13], "AGE": [42, 999], "MAIS08": [3, 0]}
    )
    oi = pd.DataFrame(
        {
            "PSU": [2, 2],
            "CASENO": [1, 1],
            "VEHNO": [1, 1],
            "OCCNO": [1, 1],
            "REGION08": [4, 8],
            "STRTYP08": [5, 5],
            "STRSPC08": [2, 10],
            "AIS08": [2, 3],
        }
    )
    vi = pd.DataFrame(
        {**veh, "INLOC1": [11, np.nan], "INCOMP1": [2, np.nan], "INMAG1": [3, np.nan]}
    ).assign(INLOC2=[11, np.nan], INCOMP2=[6, np.nan], INMAG2=[5, np.nan])
    return {"accident": acc, "gv": gv, "ve": ve, "oa": oa, "oi": oi, "vi": vi}


def write_tables(tables: dict[str, pd.DataFrame], directory: Path, prefix="cds2015_") -> None:
    for name, frame in tables.items():
        frame.to_csv(directory / f"{prefix}{name}.csv", index=False)


def clock_sample(rng, n, mu, sigma, window=(-75.0, 75.0)):
    x = rng.normal(mu, sigma, 4 * n)
    x = x[(x >= window[0]) & (x <= window[1])][:n]
    hour = np.round(x / 30.0)
    return field.clock_to_pdof_deg(np.where(hour <= 0, hour + 12, hour))


def intrusion_sample(rng, dv, intercept, slope, rate):
    intruded = rng.random(dv.size) < special.expit(intercept + slope * dv)
    magnitude = field.INTRUSION_THRESHOLD_MM + rng.exponential(1.0 / rate, dv.size)
    edges = np.array([lo for lo, _ in field.INTRUSION_CLASS_MM.values()] + [np.inf])
    k = np.searchsorted(edges, magnitude, side="right") - 1
    lo = np.where(intruded, edges[k], 0.0)
    hi = np.where(intruded, edges[k + 1], field.INTRUSION_THRESHOLD_MM)
    return lo, hi


def edr_table(rng, n=1000):
    edr = rng.uniform(15.0, 70.0, n)
    table = pd.DataFrame(
        {
            "edr_dvx_kmh": edr,
            "small_overlap": (rng.random(n) < 0.2).astype(int),
            "winsmash_2008": (rng.random(n) < 0.5).astype(int),
            "examiner_comment": rng.choice([-1, 0, 1], n, p=[0.15, 0.7, 0.15]),
        }
    )
    beta = field.PUBLISHED["winsmash_vs_edr"]
    table["winsmash_dvx_kmh"] = edr * (
        beta["edr_dvx"]
        + beta["edr_dvx_x_small_overlap"] * table["small_overlap"]
        + beta["edr_dvx_x_winsmash_2008"] * table["winsmash_2008"]
        + beta["edr_dvx_x_examiner_comment"] * table["examiner_comment"]
    ) + rng.normal(0.0, 4.0, n)
    angle = rng.uniform(-45.0, 10.0, n)
    table["edr_pulse_angle_deg"] = angle
    table["pdof_deg"] = 0.65 * angle + rng.normal(0.0, 5.0, n)
    return table
