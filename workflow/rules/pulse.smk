# Phase 3: crash-pulse shape analysis (EDR processing, SVD basis, EV regressions) on the
# lumped-mass pulse library, with thesis Figures 9, 26 and 27.


rule pulse_analysis:
    input:
        parameters=config["parameters_file"],
    output:
        basis="results/pulse/pulse_basis.csv",
        regressions="results/pulse/ev_regressions.csv",
        reconstruction="results/pulse/reconstruction_error.csv",
        records="results/pulse/library_records.csv",
        fig26=report_if_exists(
            "results/figures/fig26_pulse_eigenvectors.png",
            caption="../report/fig26_pulse_eigenvectors.rst",
            category="Boundary conditions",
        ),
        fig27=report_if_exists(
            "results/figures/fig27_pulse_shape_vs_delta_v.png",
            caption="../report/fig27_pulse_shape_vs_delta_v.rst",
            category="Boundary conditions",
        ),
        fig09=report_if_exists(
            "results/figures/fig09_pulse_reconstruction.png",
            caption="../report/fig09_pulse_reconstruction.rst",
            category="Boundary conditions",
        ),
    log:
        "logs/pulse/pulse_analysis.log",
    params:
        library_cases=config["pulse"]["library_cases"],
        library_seed=config["pulse"]["library_seed"],
        n_eigvecs=config["pulse"]["n_eigvecs"],
    script:
        "../scripts/pulse_analysis.py"
