"""The calibration report (`calibration` target) is generated from the DOE table and configs."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import REPO

from stochbuck import mechanisms as mech
from stochbuck.mechanisms import calibration as cal

PATHS = {"doe": "doe.csv", "peaks": "doe_peaks.parquet", "dv50": "dv50.csv",
         "summary": "summary.yaml", "buck": "config/buck.yaml",
         "ribcage": "config/ribcage.yaml", "ranges": "resources/calibration_parameters.yaml"}  # fmt: skip


def synthetic_doe(tmp_path) -> pd.DataFrame:
    """Every published cell at ages 30 and 70, with risks off the published ones by a known
    pattern, written to and read back from a CSV as the workflow's doe.csv is."""
    rows = []
    for k, ((pdof, dv), published) in enumerate(mech.PUBLISHED_AIS3_AGE30.items()):
        p30 = float(np.clip(published + (0.1 if k % 2 else -0.05), 0.0, 1.0))
        mechanism = "I" if pdof == -15.0 else ("II" if pdof <= -35.0 else "I+II")
        for age, p in ((30.0, p30), (70.0, min(1.0, p30 + 0.2))):
            rows.append({"delta_v_kmh": dv, "pdof_deg": pdof, "age_years": age, "p_ais2": p,
                         "p_ais3": p, "expected_nfr": 4.0 * p, "mechanism": mechanism})  # fmt: skip
    pd.DataFrame(rows, columns=mech.DOE_COLUMNS).to_csv(tmp_path / "doe.csv", index=False)
    return pd.read_csv(tmp_path / "doe.csv")


def inputs(doe: pd.DataFrame):
    peaks = doe[doe["age_years"] == 30.0][["pdof_deg", "delta_v_kmh"]].assign(side_share_ii=0.5)
    comparison = mech.published_comparison(doe, 30.0)
    rmse = mech.rmse_covered(comparison)
    summary = {"n_runs": len(peaks), "n_ok": len(peaks), "status_counts": {"ok": len(peaks)},
               "mechanism_counts": {"I": 5, "I+II": 6, "II": 9},
               "rmse_vs_published_age30": round(rmse, 4)}  # fmt: skip
    configs = {k: yaml.safe_load((REPO / "config" / f"{k}.yaml").read_text())
               for k in ("buck", "ribcage")}  # fmt: skip
    ranges = yaml.safe_load((REPO / PATHS["ranges"]).read_text())["parameters"]
    return peaks, mech.dv50_table(doe, [30.0, 70.0]), summary, configs, ranges


def test_report_rmse_and_tables_come_from_the_doe_table(tmp_path):
    doe = synthetic_doe(tmp_path)
    peaks, dv50, summary, configs, ranges = inputs(doe)
    report = cal.calibration_markdown(doe, peaks, dv50, summary, configs, ranges, PATHS)
    rmse = mech.rmse_vs_published(doe)
    # the +0.1 / -0.05 pattern, clipped to [0, 1], computed independently of the package
    published = np.array(list(mech.PUBLISHED_AIS3_AGE30.values()))
    shifted = np.clip(published + np.where(np.arange(published.size) % 2, 0.1, -0.05), 0, 1)
    assert rmse == pytest.approx(np.sqrt(np.mean((shifted - published) ** 2)))
    assert f"**RMSE over the 20 of 20 published cells this grid covers: {rmse:.3f}**" in report
    assert mech.markdown_table(mech.layout_table(doe, "p_ais3", 30.0)) in report
    assert mech.markdown_table(mech.layout_table(doe, "p_ais3", 70.0)) in report
    assert "| -15 | 30 | " in report and "| 62-65 |" in report


def test_report_values_come_from_the_configs(tmp_path):
    doe = synthetic_doe(tmp_path)
    peaks, dv50, summary, configs, ranges = inputs(doe)
    configs["buck"]["interior"]["door"]["y_trim_mm"] = 401.5  # a value no config holds
    report = cal.calibration_markdown(doe, peaks, dv50, summary, configs, ranges, PATHS)
    assert "| `config/buck.yaml: interior.door.y_trim_mm` | 401.5 | 360-420 |" in report


def test_calibrated_values_lie_inside_their_documented_ranges():
    _, _, _, configs, ranges = inputs(synthetic_doe_frame())
    assert ranges
    for spec in ranges:
        low, high = spec["range"]
        value = cal.config_value(configs[spec["file"]], spec["key"])
        assert low <= value <= high, spec["key"]


def synthetic_doe_frame() -> pd.DataFrame:
    rows = [{"delta_v_kmh": v, "pdof_deg": p, "age_years": 30.0, "p_ais3": r}
            for (p, v), r in mech.PUBLISHED_AIS3_AGE30.items()]  # fmt: skip
    return pd.DataFrame(rows)


def test_a_stale_summary_is_refused(tmp_path):
    doe = synthetic_doe(tmp_path)
    peaks, dv50, summary, configs, ranges = inputs(doe)
    summary["rmse_vs_published_age30"] = 0.5
    with pytest.raises(ValueError, match="summary.yaml RMSE"):
        cal.calibration_markdown(doe, peaks, dv50, summary, configs, ranges, PATHS)
