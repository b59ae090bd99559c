# Phase 5: boundary-condition ablation (Iraeus & Lindquist 2014). A seeded random subset of the
# population (samples with an ok complete run) is rerun without yaw, with a constant pulse angle
# and without IP intrusion, in batches (a sample's result does not depend on its batch); the
# summary compares the expected number of fractured ribs with the complete boundary conditions
# (thesis Table 9, Figures 28 and 30 analogs).

from stochbuck.ablation import VARIANTS as ABLATION_VARIANTS

ABLATION = config["ablation"]
# Batches are laid out for the requested subset size: at most batch_size samples and at least
# two batches per variant, so even a small subset keeps two cores busy. If fewer samples have an
# ok complete run, the last batches are empty (stochbuck.ablation.batch_rows).
N_ABLATION = min(ABLATION["n_samples"], config["n_samples"])
ABLATION_BATCH_SIZE = min(config["batch_size"], max(1, -(-N_ABLATION // 2)))
ABLATION_BATCHES = [f"{b:04d}" for b in range(-(-N_ABLATION // ABLATION_BATCH_SIZE))]


rule ablation_subset:
    input:
        peaks="results/simulation/peaks.parquet",
        samples="results/design/samples.parquet",
        buck=config["buck_file"],
        basis=config["pulse"]["basis_file"],
    output:
        subset="results/ablation/subset.parquet",
        samples=expand(
            "results/ablation/samples_{variant}.parquet", variant=ABLATION_VARIANTS
        ),
    log:
        "logs/ablation/subset.log",
    params:
        n_samples=ABLATION["n_samples"],
        seed=ABLATION["seed"],
        variants=list(ABLATION_VARIANTS),
    script:
        "../scripts/ablation_subset.py"


rule ablation_batch:
    input:
        samples="results/ablation/samples_{variant}.parquet",
        buck=config["buck_file"],
        ribcage=config["ribcage_file"],
        basis=config["pulse"]["basis_file"],
    output:
        peaks="results/ablation/batch_{variant}_{batch}.parquet",
    log:
        "logs/ablation/batch_{variant}_{batch}.log",
    benchmark:
        "results/benchmarks/ablation/batch_{variant}_{batch}.tsv"
    wildcard_constraints:
        variant="|".join(ABLATION_VARIANTS),
        batch=r"\d{4}",
    group:
        "ablation"
    params:
        batch_size=ABLATION_BATCH_SIZE,
        physics_code=PHYSICS_CODE,
    script:
        "../scripts/ablation_batch.py"


rule ablation_gather:
    input:
        samples="results/ablation/samples_{variant}.parquet",
        batches=expand(
            "results/ablation/batch_{{variant}}_{batch}.parquet",
            batch=ABLATION_BATCHES,
        ),
    output:
        peaks="results/ablation/peaks_{variant}.parquet",
    log:
        "logs/ablation/gather_{variant}.log",
    wildcard_constraints:
        variant="|".join(ABLATION_VARIANTS),
    script:
        "../scripts/ablation_gather.py"


rule ablation_summary:
    input:
        subset="results/ablation/subset.parquet",
        complete="results/simulation/peaks.parquet",
        variants=expand(
            "results/ablation/peaks_{variant}.parquet", variant=ABLATION_VARIANTS
        ),
        fit="results/risk/weibull_fit.yaml",
    output:
        runs="results/ablation/ablation_runs.csv",
        table="results/ablation/table9_relative_error.csv",
        markdown="results/ablation/table9_relative_error.md",
        rib_change="results/ablation/rib_probability_change.csv",
        fig28=report_if_exists(
            "results/figures/fig28_ablation_error_vs_yaw.png",
            caption="../report/ablation_fig28_error_vs_yaw.rst",
            category="Boundary-condition ablation",
        ),
        fig30=report_if_exists(
            "results/figures/fig30_ablation_rib_change_no_yaw.png",
            caption="../report/ablation_fig30_rib_change_no_yaw.rst",
            category="Boundary-condition ablation",
        ),
    log:
        "logs/ablation/summary.log",
    params:
        variants=list(ABLATION_VARIANTS),
        n_samples=ABLATION["n_samples"],
        seed=ABLATION["seed"],
        n_bootstrap=ABLATION["n_bootstrap"],
        age_years=ABLATION["age_years"],
        band_edges=ABLATION["pdof_band_edges_deg"],
    script:
        "../scripts/ablation_summary.py"


rule ablation:
    """Boundary-condition ablation: Table 9 analog and Figures 28 and 30 analogs."""
    input:
        rules.ablation_summary.output,
