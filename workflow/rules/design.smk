# Phase 1+3 inputs -> the Latin-hypercube population of pseudo-real-life crashes.


rule sample_design:
    input:
        parameters=config["parameters_file"],
        fitted=fitted_parameters_input,
    output:
        samples="results/design/samples.parquet",
        marginals=report_if_exists(
            "results/design/marginals.png",
            caption="../report/design_marginals.rst",
            category="Design",
        ),
    log:
        "logs/design.log",
    params:
        n_samples=config["n_samples"],
        seed=config["seed"],
        lhs_optimization=config["lhs_optimization"],
        population_age=config["population_age"],
    script:
        "../scripts/design.py"


rule design:
    input:
        rules.sample_design.output,
