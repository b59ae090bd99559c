"""Headline numbers, flagged runs and summary.md (validation.summary)."""

from __future__ import annotations

import pandas as pd
import pytest
from validation_cases import WINSMASH, full_design, simulated_risk

from stochbuck import validation as v


@pytest.fixture(scope="module")
def sim_frame() -> pd.DataFrame:
    risk, samples = simulated_risk()
    return v.simulation_frame(risk, samples)


def test_summary_says_when_field_data_are_missing(sim_frame):
    curves, coefs, _ = v.winsmash_curves(sim_frame, "ais3", n_replicates=2, seed=1, **WINSMASH)
    head = v.headline_table(curves, coefs)
    assert {"delta_v50_kmh", "odds_ratio_per_10kmh", "age_coef_per_year"} <= set(head.columns)
    risk, samples = full_design(n=80)
    reg = v.full_regression(risk, samples)
    status = pd.DataFrame({"sample": [0, 0, 1, 2], "status": ["timeout", "timeout", "ok", "nan"]})
    flagged = v.flagged_runs(status)
    assert flagged["n_samples"].sum() == 2
    text = v.summary_markdown(head, reg, flagged)
    unstable = pd.DataFrame(
        {
            "sample": [3, 7, 9],
            "status": [
                "rib cage unstable: node displacement 151 mm > 150 mm at t = 69.3 ms",
                "rib cage unstable: node displacement 155 mm > 150 mm at t = 80.5 ms",
                "blow-up (link speed 61 m/s)",
            ],
        }
    )
    kinds = v.flagged_runs(unstable)
    assert kinds["n_samples"].tolist() == [2, 1]
    assert kinds.loc[0, "status"] == "rib cage unstable: node displacement # mm > # mm at t = # ms"
    assert kinds.loc[0, "samples"] == "3 7"
    assert "No field data were given" in text
    assert "`field_data.nass_dir`" in text and '"Field data"' in text
    assert "2 samples have a non-ok status" in text and "delta_v_kmh" in text
    with_field = v.summary_markdown(head, reg, flagged, field_description="NASS/CDS, n = 10")
    assert "No field data" not in with_field and "NASS/CDS, n = 10" in with_field
