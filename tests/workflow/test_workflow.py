"""The workflow through the real snakemake CLI: end-to-end run and rerun precision."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import REPO, run_snakemake

pytestmark = pytest.mark.slow


def scheduled_rules(workdir, target="validate") -> set[str]:
    """Rules a dry run would execute (parsed from its job-stats table)."""
    out = run_snakemake(workdir, "-n", target, "--quiet", "rules").stdout
    rules = set()
    in_table = False
    for line in out.splitlines():
        if line.startswith("job") and "count" in line:
            in_table = True
            continue
        if in_table:
            match = re.match(r"^(\w+)\s+(\d+)$", line.strip())
            if match and match.group(1) != "total":
                rules.add(match.group(1))
    return rules


@pytest.fixture(scope="module")
def finished_workdir(tmp_path_factory):
    from conftest import make_workdir

    workdir = make_workdir(tmp_path_factory.mktemp("e2e"))
    run_snakemake(workdir, "validate")
    return workdir


def test_end_to_end_validate(finished_workdir):
    samples = pd.read_parquet(finished_workdir / "results/design/samples.parquet")
    assert len(samples) == 24
    assert samples["sample"].tolist() == list(range(24))
    bolt = pd.read_csv(finished_workdir / "results/figures/fig02_bolt_monte_carlo.csv")
    assert bolt.loc[0, "mean_stress_mpa"] == pytest.approx(1.03, abs=0.01)
    for figure in ("results/design/marginals.png", "results/figures/fig02_bolt_monte_carlo.png"):
        assert (finished_workdir / figure).stat().st_size > 10_000
    # every sample ran through the buck; failed runs would be kept with their status
    peaks = pd.read_parquet(finished_workdir / "results/simulation/peaks.parquet")
    assert peaks["sample"].tolist() == list(range(24))
    assert (peaks["status"] == "ok").mean() >= 0.9
    assert peaks.loc[peaks.status == "ok", "shoulder_belt_force_kn"].gt(0.5).all()
    counts = pd.read_csv(finished_workdir / "results/simulation/status_counts.csv")
    assert counts["n_samples"].sum() == 24
    # the rib cage filled all 24 strains of every ok run, and the risk phase used them
    ok = peaks[peaks.status == "ok"]
    strains = ok.filter(like="rib_strain_")
    assert strains.shape[1] == 24 and strains.notna().all().all() and (strains >= 0).all().all()
    risk_table = pd.read_parquet(finished_workdir / "results/risk/risk.parquet")
    configured = risk_table[(risk_table.age_source == "configured") & (risk_table.status == "ok")]
    assert configured["p_ais3"].between(0, 1).all()
    assert (finished_workdir / "results/validation/summary.md").stat().st_size > 500
    # the field path runs on the real NASS/CDS files the test config points at
    flow = pd.read_csv(finished_workdir / "results/fitting/cohort_flow.csv")
    assert flow["n"].iloc[0] == 32644 and flow["n"].is_monotonic_decreasing
    fitted = yaml.safe_load(
        (finished_workdir / "results/fitting/fitted_parameters.yaml").read_text()
    )
    assert set(fitted["parameters"]) == {
        "delta_v_kmh",
        "pdof_deg",
        "ip_intrusion_mm",
        "floor_intrusion_mm",
    }
    # the committed default pulse basis is exactly what the pulse phase regenerates
    regenerated = (finished_workdir / "results/pulse/pulse_basis.csv").read_bytes()
    assert regenerated == (REPO / "resources/pulse_basis_lumped_mass.csv").read_bytes()
    # nothing left to do after a complete run
    assert scheduled_rules(finished_workdir) == set()


def test_parameter_edit_reruns_design_not_bolt(finished_workdir):
    path = finished_workdir / "config/parameters.yaml"
    original = path.read_text()
    data = yaml.safe_load(original)
    data["parameters"]["belt_limiter_kn"]["mu"] = 4.5
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        rules = scheduled_rules(finished_workdir)
    finally:
        path.write_text(original)
    assert "sample_design" in rules and "validate" in rules
    assert "bolt_figure" not in rules


def test_bolt_edit_reruns_only_bolt(finished_workdir):
    config_path = finished_workdir / "test_config.yaml"
    original = config_path.read_text()
    data = yaml.safe_load(original)
    data["bolt"]["diameter_sd_mm"] = 0.8
    config_path.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        rules = scheduled_rules(finished_workdir)
    finally:
        config_path.write_text(original)
    assert rules == {"bolt_figure", "validate"}


def test_bad_config_fails_with_the_key(workdir):
    config_path = workdir / "test_config.yaml"
    data = yaml.safe_load(config_path.read_text())
    data["n_samples"] = -3
    config_path.write_text(yaml.safe_dump(data))
    result = run_snakemake(workdir, "-n", "validate", check=False)
    assert result.returncode != 0
    assert "n_samples: -3 must be >= 1" in result.stdout + result.stderr


def test_risk_and_validation_rules_on_given_peaks(finished_workdir):
    """Risk and validation phases through snakemake on a peaks table whose rib strains grow with
    delta-V (as the simulation phase would write it): the chain must recover that trend."""
    from stochbuck import risk

    samples = pd.read_parquet(finished_workdir / "results/design/samples.parquet")
    rng = np.random.default_rng(0)
    peaks = pd.DataFrame({"sample": samples["sample"], "status": "ok"})
    dv = samples["delta_v_kmh"].to_numpy()
    for column in risk.rib_columns():
        peaks[column] = np.clip(4e-4 * dv + rng.normal(0, 2e-3, len(dv)), 0, None)
    peaks.loc[3, "status"] = "blow-up (test)"
    (finished_workdir / "results/simulation").mkdir(parents=True, exist_ok=True)
    peaks.to_parquet(finished_workdir / "results/simulation/peaks.parquet", index=False)
    targets = [
        "results/risk/risk.parquet",
        "results/figures/fig38_rib_fracture_probability.csv",
        "results/validation/summary.md",
    ]
    # the peaks table stands in for the simulation phase: do not let snakemake rerun it
    downstream = ["weibull_fit", "risk", "rib_probability_figure", "simulation_risk_curves"]
    downstream += ["full_regression", "validation_summary", "field_risk_curves", "fit_field"]
    run_snakemake(finished_workdir, *targets, "--allowed-rules", *downstream)
    table = pd.read_parquet(finished_workdir / targets[0])
    # configured ages 30 and 70 plus each sample's own age
    assert len(table) == 3 * len(samples)
    assert set(table["age_source"]) == {"configured", "sampled"}
    flagged = table[table["sample"] == 3]
    assert (flagged["status"] == "blow-up (test)").all() and flagged["p_ais3"].isna().all()
    at30 = table[(table.age_years == 30) & (table.status == "ok")].set_index("sample")
    at70 = table[(table.age_years == 70) & (table.status == "ok")].set_index("sample")
    assert (at70["p_ais3"] >= at30["p_ais3"]).all()
    fig38 = pd.read_csv(finished_workdir / targets[1], index_col=0)
    assert fig38.loc["sum", "inboard"] == pytest.approx(fig38.drop("sum")["inboard"].sum())

    regression = pd.read_csv(finished_workdir / "results/validation/full_regression.csv")
    assert list(regression.columns) == [
        "term",
        "estimate",
        "std_error",
        "p_value",
        "practical_significance",
    ]
    assert set(regression["term"]) == {"Intercept", *samples.columns.drop("sample")}
    # strains grow with delta-V, so the simulated AIS3+ risk must too; WinSMASH scatter flattens
    coef = pd.read_csv(finished_workdir / "results/validation/simulation_coefficients.csv")
    slope = coef[(coef.term == "delta_v_kmh") & (coef.outcome == "ais3")].set_index("source")
    true_slope = slope.loc["simulation, true delta-V", "estimate"]
    assert true_slope > 0
    assert slope.loc["simulation, WinSMASH delta-V", "estimate"] < true_slope
    summary = (finished_workdir / targets[2]).read_text()
    assert "blow-up (test)" in summary
    assert "No field data were given" not in summary  # the test config has field data
    for figure in (
        "fig33_field_vs_simulation",
        "fig34_under_reporting",
        "fig40_practical_significance",
    ):
        assert (finished_workdir / f"results/figures/{figure}.png").exists()


def test_fitted_yaw_scale_reaches_the_design(workdir):
    from test_yaw_fit import synthetic_histories

    rng = np.random.default_rng(1)
    synthetic_histories(rng.normal(-0.004, 0.001, 10), rng).to_csv(workdir / "yaw.csv", index=False)
    params_path = workdir / "config/parameters.yaml"
    data = yaml.safe_load(params_path.read_text())
    data["parameters"]["yaw_scale"]["source"] = "fitted"
    params_path.write_text(yaml.safe_dump(data, sort_keys=False))
    # without histories the error says which key to set
    result = run_snakemake(workdir, "-n", "results/design/samples.parquet", check=False)
    assert result.returncode != 0
    assert "pulse.yaw_histories_file" in result.stdout + result.stderr
    config = yaml.safe_load((workdir / "test_config.yaml").read_text())
    config.setdefault("pulse", yaml.safe_load((REPO / "config/config.yaml").read_text())["pulse"])
    config["pulse"]["yaw_histories_file"] = "yaw.csv"
    (workdir / "test_config.yaml").write_text(yaml.safe_dump(config))
    run_snakemake(workdir, "results/design/samples.parquet")
    fitted = yaml.safe_load((workdir / "results/fitting/fitted_yaw_scale.yaml").read_text())
    samples = pd.read_parquet(workdir / "results/design/samples.parquet")
    assert fitted["parameters"]["yaw_scale"]["mu"] == pytest.approx(-0.004, abs=7e-4)
    assert samples["yaw_scale"].mean() == pytest.approx(
        fitted["parameters"]["yaw_scale"]["mu"], abs=5e-4
    )


def test_edr_matched_cases_give_table6_and_figure25(workdir):
    from test_field import _edr_table

    _edr_table(np.random.default_rng(2)).to_csv(workdir / "edr.csv", index=False)
    config = yaml.safe_load((workdir / "test_config.yaml").read_text())
    config["field_data"]["edr_matched_file"] = "edr.csv"
    (workdir / "test_config.yaml").write_text(yaml.safe_dump(config))
    run_snakemake(workdir, "results/fitting/winsmash_vs_edr.csv")
    table6 = pd.read_csv(workdir / "results/fitting/winsmash_vs_edr.csv").set_index("term")
    assert (abs(table6["estimate"] - table6["published"]) < 4 * table6["std_error"]).all()
    slope = pd.read_csv(workdir / "results/fitting/pdof_vs_pulse_angle.csv")
    assert slope.loc[0, "slope"] == pytest.approx(0.65, abs=0.05)
    assert (workdir / "results/figures/fig25_pdof_vs_pulse_angle.png").exists()
