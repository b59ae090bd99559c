"""Yaw scale factor from measured yaw-rate and delta-V histories (thesis: 43 IIHS offset tests).

The thesis fitted yaw rate(t) = factor * delta-V(t) per test and described the population of
factors by a normal distribution. Here each test's factor is the least-squares slope through the
origin (stochbuck.pulse.fit_yaw_scale on that test alone); the catalogue entry is the normal of
those per-test factors (mean, sample SD), in the parameter catalogue's units and sign.

Input table, one row per time step of each test:
    test_id, t_ms, yaw_rate_deg_per_s (vehicle frame, z up, + = nose to the left),
    delta_v_kmh (resultant delta-V history of the same test)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .yaw import fit_yaw_scale

REQUIRED_COLUMNS = ("test_id", "t_ms", "yaw_rate_deg_per_s", "delta_v_kmh")
KMH_TO_MPS = 1 / 3.6


def read_yaw_histories(path: str | Path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: yaw-history file not found")
    table = pd.read_csv(path)
    for column in REQUIRED_COLUMNS:
        if column not in table.columns:
            raise ValueError(f"{path}: missing column {column!r}")
    for column in REQUIRED_COLUMNS[1:]:
        values = pd.to_numeric(table[column], errors="coerce")
        if values.isna().any():
            row = int(values.isna().to_numpy().argmax())
            raise ValueError(f"{path}: column {column!r} row {row} is not a number")
        table[column] = values
    return table.sort_values(["test_id", "t_ms"], kind="stable", ignore_index=True)


def per_test_factors(histories: pd.DataFrame) -> pd.Series:
    """One yaw scale factor per test (published units: (deg/ms)/(m/s), SAE sign)."""
    factors = {}
    for test_id, rows in histories.groupby("test_id", sort=True):
        yaw_rad_s = np.deg2rad(rows["yaw_rate_deg_per_s"].to_numpy())
        dv_mps = rows["delta_v_kmh"].to_numpy() * KMH_TO_MPS
        factors[test_id] = fit_yaw_scale([yaw_rad_s], [dv_mps])
    return pd.Series(factors, name="yaw_scale")


def yaw_scale_entry(factors: pd.Series, source: str) -> dict:
    """A catalogue entry (parameters.yaml format) for the population of per-test factors."""
    if len(factors) < 2:
        raise ValueError(f"{source}: need at least 2 tests to fit a distribution of yaw factors")
    return {
        "family": "normal",
        "mu": float(factors.mean()),
        "sigma": float(factors.std(ddof=1)),
        "unit": "(deg/ms)/(m/s)",
        "source": "fitted",
        "reference": f"normal of per-test least-squares factors, {len(factors)} tests from {source}",
    }


def write_fitted_yaw(entry: dict, path: str | Path) -> None:
    with open(path, "w") as handle:
        handle.write(
            "# Yaw scale factor fitted by stochbuck.pulse.yaw_fit (parameters.yaml format).\n"
        )
        yaml.safe_dump({"parameters": {"yaw_scale": entry}}, handle, sort_keys=False)
