# Phase 1+2: every sample of the design through the pybullet buck, in batches.

N_BATCHES = -(-config["n_samples"] // config["batch_size"])
BATCHES = [f"{b:04d}" for b in range(N_BATCHES)]


rule simulate_batch:
    input:
        samples=rules.sample_design.output.samples,
        buck=config["buck_file"],
        ribcage=config["ribcage_file"],
        basis=config["pulse"]["basis_file"],
    output:
        peaks="results/simulation/batch_{batch}.parquet",
    log:
        "logs/simulation/batch_{batch}.log",
    benchmark:
        "results/benchmarks/simulate/batch_{batch}.tsv"
    wildcard_constraints:
        batch=r"\d{4}",
    group:
        "simulation"
    params:
        batch_size=config["batch_size"],
        physics_code=PHYSICS_CODE,
    script:
        "../scripts/simulate_batch.py"


rule gather_peaks:
    input:
        expand(rules.simulate_batch.output.peaks, batch=BATCHES),
    output:
        peaks="results/simulation/peaks.parquet",
        status="results/simulation/status_counts.csv",
    log:
        "logs/simulation/gather_peaks.log",
    script:
        "../scripts/gather_peaks.py"


rule simulate:
    input:
        rules.gather_peaks.output,
