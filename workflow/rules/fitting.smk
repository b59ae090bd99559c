# Phase 3 field fits: NASS/CDS cases -> thesis selection -> weighted distribution fits
# (results/fitting/fitted_parameters.yaml, used by `source: fitted` entries) and Figures 21-24.


rule fit_field:
    input:
        field_input_files,
    output:
        fitted="results/fitting/fitted_parameters.yaml",
        flow="results/fitting/cohort_flow.csv",
        cases="results/fitting/field_cases.parquet",
        fits="results/fitting/fits.yaml",
        fig21=report_if_exists(
            "results/figures/fig21_delta_v_fit.png",
            caption="../report/fig21_delta_v_fit.rst",
            category="Boundary conditions",
        ),
        fig22=report_if_exists(
            "results/figures/fig22_pdof_fit.png",
            caption="../report/fig22_pdof_fit.rst",
            category="Boundary conditions",
        ),
        fig23=report_if_exists(
            "results/figures/fig23_ip_intrusion_fit.png",
            caption="../report/fig23_ip_intrusion_fit.rst",
            category="Boundary conditions",
        ),
        fig24=report_if_exists(
            "results/figures/fig24_floor_intrusion_fit.png",
            caption="../report/fig24_floor_intrusion_fit.rst",
            category="Boundary conditions",
        ),
    log:
        "logs/fitting/fit_field.log",
    params:
        field=config["field_data"],
        winsmash_factor=config["validation"]["winsmash_factor"],
    script:
        "../scripts/fit_field.py"


rule field:
    input:
        rules.fit_field.output,


rule fit_yaw_scale:
    input:
        histories=yaw_histories_input,
    output:
        fitted=FITTED_YAW_FILE,
        factors="results/fitting/yaw_scale_per_test.csv",
        figure="results/fitting/yaw_scale_fit.png",
    log:
        "logs/fitting/fit_yaw_scale.log",
    script:
        "../scripts/fit_yaw_scale.py"


rule fit_edr_bias:
    input:
        cases=config["field_data"]["edr_matched_file"] or [],
    output:
        table6="results/fitting/winsmash_vs_edr.csv",
        angle="results/fitting/pdof_vs_pulse_angle.csv",
        fig25=report_if_exists(
            "results/figures/fig25_pdof_vs_pulse_angle.png",
            caption="../report/fig25_pdof_vs_pulse_angle.rst",
            category="Boundary conditions",
        ),
    log:
        "logs/fitting/fit_edr_bias.log",
    script:
        "../scripts/fit_edr_bias.py"
