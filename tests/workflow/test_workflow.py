"""The workflow through the real snakemake CLI: end-to-end run and rerun precision."""

from __future__ import annotations

import os
import re
import shutil
from contextlib import contextmanager
from itertools import combinations

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import REPO, run_snakemake
from matplotlib import image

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


@contextmanager
def restored(path):
    """Afterwards `path` has its original text and modification time again, so the shared
    finished run (conftest.finished_workdir) stays up to date for the other tests."""
    original = path.read_text()
    stat = path.stat()
    try:
        yield
    finally:
        path.write_text(original)
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def assert_drawn(png, min_pixels=(300, 400), coloured=True) -> None:
    """The PNG is a drawn figure: at least min_pixels (height, width), a share of the canvas inked
    and several colours (axes, text, data); with `coloured`, some saturated pixels (data drawn in
    colour: empty axes are black, grey and white only)."""
    pixels = image.imread(png)
    height, width = pixels.shape[:2]
    assert height >= min_pixels[0] and width >= min_pixels[1], (png, pixels.shape)
    rgb = pixels[..., :3].reshape(-1, 3)
    background = np.median(rgb, axis=0)
    inked = np.abs(rgb - background).max(axis=1) > 0.1
    assert 0.005 < inked.mean() < 0.9, (png, inked.mean())
    assert len(np.unique(np.round(rgb, 2), axis=0)) >= 8, png
    if coloured:
        saturated = rgb.max(axis=1) - rgb.min(axis=1) > 0.2
        assert saturated.mean() > 0.002, (png, saturated.mean())


def p_at_least_3_of(p_rib: np.ndarray) -> np.ndarray:
    """P(N >= 3) for N the number of successes of independent Bernoulli(p_rib[:, i]) trials, by
    summing the probabilities of exactly 0, 1 and 2 fractures over the rib subsets (not the
    dynamic programme stochbuck.risk uses)."""
    q = 1.0 - p_rib
    n_ribs = p_rib.shape[1]
    at_most_2 = np.prod(q, axis=1)
    for i in range(n_ribs):
        at_most_2 += p_rib[:, i] * np.prod(np.delete(q, i, axis=1), axis=1)
    for i, j in combinations(range(n_ribs), 2):
        at_most_2 += p_rib[:, i] * p_rib[:, j] * np.prod(np.delete(q, [i, j], axis=1), axis=1)
    return 1.0 - at_most_2


def assert_committed_pulse_basis_regenerated(workdir) -> None:
    """The committed default pulse basis is what the pulse phase regenerates: the same source
    line and columns, and values equal to 1e-5 (a changed pulse model moves them by 1e-2 and
    more; BLAS kernels of other CPUs move the higher eigenvectors by up to 1e-6)."""
    regenerated = workdir / "results/pulse/pulse_basis.csv"
    committed = REPO / "resources/pulse_basis_lumped_mass.csv"
    assert regenerated.read_text().splitlines()[:2] == committed.read_text().splitlines()[:2]
    basis_now, basis_committed = (pd.read_csv(f, comment="#") for f in (regenerated, committed))
    assert basis_now.shape == basis_committed.shape
    np.testing.assert_allclose(basis_now.to_numpy(), basis_committed.to_numpy(), rtol=0, atol=1e-5)


def test_end_to_end_validate(finished_workdir):
    samples = pd.read_parquet(finished_workdir / "results/design/samples.parquet")
    assert len(samples) == 24
    assert samples["sample"].tolist() == list(range(24))
    # Figure 2's table against the closed form: stress F / (pi d^2 / 4) is 1 MPa at the mean
    # diameter (10 mm, 78.54 N); with d ~ N(10, 1) mm the mean stress is, to fourth order,
    # (1 + 3 cv^2 + 15 cv^4) MPa (cv = 0.1), above the deterministic value (Jensen), right-skewed
    bolt = pd.read_csv(finished_workdir / "results/figures/fig02_bolt_monte_carlo.csv").iloc[0]
    assert bolt["deterministic_stress_mpa"] == pytest.approx(1.0, rel=1e-9)
    standard_error = bolt["sd_stress_mpa"] / np.sqrt(bolt["n_samples"])
    assert bolt["mean_stress_mpa"] == pytest.approx(1 + 3e-2 + 15e-4, abs=4 * standard_error)
    assert bolt["median_stress_mpa"] < bolt["mean_stress_mpa"] and bolt["skewness"] > 0
    assert bolt["n_samples"] == 20000
    for figure in ("results/design/marginals.png", "results/figures/fig02_bolt_monte_carlo.png"):
        assert_drawn(finished_workdir / figure)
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
    # the risk table against the Weibull failure-strain model computed here: per-rib fracture
    # probability 1 - exp(-(strain / (scale (1 - 0.0051 (age - 25))))^shape), AIS3+ = P(NFR >= 3)
    risk_table = pd.read_parquet(finished_workdir / "results/risk/risk.parquet")
    fit = yaml.safe_load((finished_workdir / "results/risk/weibull_fit.yaml").read_text())
    assert len(risk_table) == 3 * 24  # configured ages 30 and 70, then each sample's own age
    rows = risk_table[risk_table.status == "ok"].merge(
        ok[["sample", *strains.columns]], on="sample", validate="m:1"
    )
    configured = rows["age_source"] == "configured"
    assert sorted(rows.loc[configured, "age_years"].unique()) == [30.0, 70.0]
    own_age = samples.set_index("sample").loc[rows.loc[~configured, "sample"], "age_years"]
    assert rows.loc[~configured, "age_years"].to_numpy() == pytest.approx(own_age.to_numpy())
    scale = fit["scale_strain"] * (1 - 0.0051 * (rows["age_years"].to_numpy() - 25))
    p_rib = -np.expm1(-((rows[strains.columns].to_numpy() / scale[:, None]) ** fit["shape"]))
    assert rows["p_ais3"].to_numpy() == pytest.approx(p_at_least_3_of(p_rib), abs=1e-9)
    assert rows["expected_nfr"].to_numpy() == pytest.approx(p_rib.sum(axis=1), rel=1e-9)
    # the summary reports this run: its sample count and its flagged runs
    summary = (finished_workdir / "results/validation/summary.md").read_text()
    n_flagged = int((peaks["status"] != "ok").sum())
    assert f"Simulation: {24 - n_flagged} ok runs of 24 samples" in summary
    noun = "sample has" if n_flagged == 1 else "samples have"
    flagged_line = f"{n_flagged} {noun} a non-ok status" if n_flagged else "No run has a non-ok"
    assert flagged_line in summary
    # every simulation batch and mechanisms DOE row wrote its benchmark (one timed run)
    benchmarks = finished_workdir / "results/benchmarks"
    for name in ("simulate/batch_0000", "simulate/batch_0002", "mechanisms/doe_pdof-15"):
        bench = pd.read_csv(benchmarks / f"{name}.tsv", sep="\t")
        assert len(bench) == 1 and bench.loc[0, "s"] > 0
    assert not (REPO / "benchmarks" / "simulate").exists()
    # the field path runs on the real NASS/CDS files the test config points at
    flow = pd.read_csv(finished_workdir / "results/fitting/cohort_flow.csv")
    # the 2000-2014 occupant file and the 2015 tables; the case years keep 2000-2012 only
    assert flow["n"].iloc[0] == 32644 + 5479 and flow["n"].is_monotonic_decreasing
    assert flow["n"].iloc[1] == 30718
    # the rib-specific check on the 2015 tables, and the global sensitivity, are in the summary
    rib = pd.read_csv(finished_workdir / "results/validation/rib_check_summary.csv")
    assert rib.loc[rib["source"].eq("field, rib-specific"), "n"].tolist() == [368, 368]
    assert "Rib-specific field check" in summary and "Global sensitivity" in summary
    assert "MAIS, not a rib-specific comparison" in summary  # the main field file has no ribs
    sensitivity = pd.read_csv(finished_workdir / "results/validation/sensitivity.csv")
    assert set(sensitivity["method"]) == {"delta", "rbd_fast_s1"}
    assert set(sensitivity["age_years"]) == {30.0, 70.0}
    fitted = yaml.safe_load(
        (finished_workdir / "results/fitting/fitted_parameters.yaml").read_text()
    )
    assert set(fitted["parameters"]) == {
        "delta_v_kmh",
        "pdof_deg",
        "ip_intrusion_mm",
        "floor_intrusion_mm",
    }
    assert_committed_pulse_basis_regenerated(finished_workdir)
    # nothing left to do after a complete run
    assert scheduled_rules(finished_workdir) == set()


def test_parameter_edit_reruns_design_not_bolt(finished_workdir):
    path = finished_workdir / "config/parameters.yaml"
    with restored(path):
        data = yaml.safe_load(path.read_text())
        data["parameters"]["belt_limiter_kn"]["mu"] = 4.5
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        rules = scheduled_rules(finished_workdir)
    assert "sample_design" in rules and "validate" in rules
    assert "bolt_figure" not in rules


def test_bolt_edit_reruns_only_bolt(finished_workdir):
    config_path = finished_workdir / "test_config.yaml"
    with restored(config_path):
        data = yaml.safe_load(config_path.read_text())
        data["bolt"]["diameter_sd_mm"] = 0.8
        config_path.write_text(yaml.safe_dump(data, sort_keys=False))
        rules = scheduled_rules(finished_workdir)
    assert rules == {"bolt_figure", "validate"}


def test_bad_config_fails_with_the_key(workdir):
    config_path = workdir / "test_config.yaml"
    data = yaml.safe_load(config_path.read_text())
    data["n_samples"] = -3
    config_path.write_text(yaml.safe_dump(data))
    result = run_snakemake(workdir, "-n", "validate", check=False)
    assert result.returncode != 0
    assert "n_samples: -3 must be >= 1" in result.stdout + result.stderr


def test_risk_and_validation_rules_on_given_peaks(finished_workdir, tmp_path):
    """Risk and validation phases through snakemake on a peaks table whose rib strains grow with
    delta-V (as the simulation phase would write it): the chain must recover that trend."""
    from stochbuck import risk

    # on a copy: the shared finished run keeps its own peaks (test_executor compares with them)
    workdir = shutil.copytree(finished_workdir, tmp_path / "given_peaks", symlinks=True)
    samples = pd.read_parquet(workdir / "results/design/samples.parquet")
    rng = np.random.default_rng(0)
    peaks = pd.DataFrame({"sample": samples["sample"], "status": "ok"})
    dv = samples["delta_v_kmh"].to_numpy()
    for column in risk.rib_columns():
        peaks[column] = np.clip(4e-4 * dv + rng.normal(0, 2e-3, len(dv)), 0, None)
    peaks.loc[3, "status"] = "blow-up (test)"
    (workdir / "results/simulation").mkdir(parents=True, exist_ok=True)
    peaks.to_parquet(workdir / "results/simulation/peaks.parquet", index=False)
    targets = [
        "results/risk/risk.parquet",
        "results/figures/fig38_rib_fracture_probability.csv",
        "results/validation/summary.md",
    ]
    # the peaks table stands in for the simulation phase: do not let snakemake rerun it
    downstream = ["weibull_fit", "risk", "rib_probability_figure", "simulation_risk_curves"]
    downstream += ["full_regression", "validation_summary", "field_risk_curves", "fit_field"]
    downstream += ["global_sensitivity", "rib_field_check"]
    run_snakemake(workdir, *targets, "--allowed-rules", *downstream)
    table = pd.read_parquet(workdir / targets[0])
    # configured ages 30 and 70 plus each sample's own age
    assert len(table) == 3 * len(samples)
    assert set(table["age_source"]) == {"configured", "sampled"}
    flagged = table[table["sample"] == 3]
    assert (flagged["status"] == "blow-up (test)").all() and flagged["p_ais3"].isna().all()
    at30 = table[(table.age_years == 30) & (table.status == "ok")].set_index("sample")
    at70 = table[(table.age_years == 70) & (table.status == "ok")].set_index("sample")
    assert (at70["p_ais3"] >= at30["p_ais3"]).all()
    fig38 = pd.read_csv(workdir / targets[1], index_col=0)
    assert fig38.loc["sum", "inboard"] == pytest.approx(fig38.drop("sum")["inboard"].sum())

    regression = pd.read_csv(workdir / "results/validation/full_regression.csv")
    assert list(regression.columns) == [
        "term",
        "estimate",
        "std_error",
        "p_value",
        "practical_significance",
    ]
    assert set(regression["term"]) == {"Intercept", *samples.columns.drop("sample")}
    # strains grow with delta-V, so the simulated AIS3+ risk must too; WinSMASH scatter flattens
    coef = pd.read_csv(workdir / "results/validation/simulation_coefficients.csv")
    slope = coef[(coef.term == "delta_v_kmh") & (coef.outcome == "ais3")].set_index("source")
    true_slope = slope.loc["simulation, true delta-V", "estimate"]
    assert true_slope > 0
    assert slope.loc["simulation, WinSMASH delta-V", "estimate"] < true_slope
    summary = (workdir / targets[2]).read_text()
    assert "blow-up (test)" in summary
    assert "No field data were given" not in summary  # the test config has field data
    # the figures drawn from the given peaks were drawn again
    peaks_written = (workdir / "results/simulation/peaks.parquet").stat().st_mtime
    figures = ["fig33_field_vs_simulation", "fig34_under_reporting", "fig40_practical_significance"]
    for figure in figures + ["fig33b_rib_specific_field_check", "fig40b_global_sensitivity"]:
        assert (workdir / f"results/figures/{figure}.png").stat().st_mtime >= peaks_written
    assert_drawn(workdir / "results/figures/fig33_field_vs_simulation.png")
    assert_drawn(workdir / "results/figures/fig34_under_reporting.png")
    # the 23 ok samples cannot carry the full regression's coefficients: Figure 40 says so
    meta = yaml.safe_load((workdir / "results/validation/full_regression_meta.yaml").read_text())
    n_ok = int((peaks["status"] == "ok").sum())
    n_coefficients = re.fullmatch(rf"failed: {n_ok} samples for (\d+) coefficients", meta["status"])
    assert n_coefficients and int(n_coefficients.group(1)) >= n_ok, meta["status"]
    assert regression[["estimate", "practical_significance"]].isna().all().all()
    assert_drawn(workdir / "results/figures/fig40_practical_significance.png", coloured=False)


def test_fitted_yaw_scale_reaches_the_design(workdir):
    from pulse.test_yaw_fit import synthetic_histories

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
    from field.field_cases import edr_table

    edr_table(np.random.default_rng(2)).to_csv(workdir / "edr.csv", index=False)
    config = yaml.safe_load((workdir / "test_config.yaml").read_text())
    config["field_data"]["edr_matched_file"] = "edr.csv"
    (workdir / "test_config.yaml").write_text(yaml.safe_dump(config))
    run_snakemake(workdir, "results/fitting/winsmash_vs_edr.csv")
    table6 = pd.read_csv(workdir / "results/fitting/winsmash_vs_edr.csv").set_index("term")
    assert (abs(table6["estimate"] - table6["published"]) < 4 * table6["std_error"]).all()
    slope = pd.read_csv(workdir / "results/fitting/pdof_vs_pulse_angle.csv")
    assert slope.loc[0, "slope"] == pytest.approx(0.65, abs=0.05)
    assert_drawn(workdir / "results/figures/fig25_pdof_vs_pulse_angle.png")


def test_sobol_target_is_opt_in(finished_workdir):
    """`validate` ran no Sobol' design; the opt-in target would run its own design and runs."""
    assert not (finished_workdir / "results/sensitivity").exists()
    rules = scheduled_rules(finished_workdir, "sensitivity_sobol")
    assert rules == {
        "sobol_design",
        "sobol_batch",
        "sobol_gather",
        "sobol_indices",
        "sensitivity_sobol",
    }
