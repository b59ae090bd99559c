# Phase 3 field fits: NASS/CDS cases -> thesis selection -> weighted distribution fits
# (results/fitting/fitted_parameters.yaml, used by `source: fitted` entries) and Figures 21-24.


def field_input_files(wildcards):
    """The NASS/CDS files the configured field data consist of (so edits rerun the fits)."""
    field = config["field_data"]
    root = Path(field["nass_dir"])
    files = []
    if field["occupants_file"]:
        files.append(root / field["occupants_file"])
    for table in field["yearly_tables"]:
        files += sorted(root.glob(f"{table['prefix']}*.csv"))
    return [str(f) for f in files]


rule fit_field:
    input:
        field_input_files,
    output:
        fitted="results/fitting/fitted_parameters.yaml",
        flow="results/fitting/cohort_flow.csv",
        cases="results/fitting/field_cases.parquet",
        fits="results/fitting/fits.yaml",
        fig21=report(
            "results/figures/fig21_delta_v_fit.png",
            caption="../report/fig21_delta_v_fit.rst",
            category="Boundary conditions",
        ),
        fig22=report(
            "results/figures/fig22_pdof_fit.png",
            caption="../report/fig22_pdof_fit.rst",
            category="Boundary conditions",
        ),
        fig23=report(
            "results/figures/fig23_ip_intrusion_fit.png",
            caption="../report/fig23_ip_intrusion_fit.rst",
            category="Boundary conditions",
        ),
        fig24=report(
            "results/figures/fig24_floor_intrusion_fit.png",
            caption="../report/fig24_floor_intrusion_fit.rst",
            category="Boundary conditions",
        ),
    log:
        "logs/fitting/fit_field.log",
    params:
        field=config["field_data"],
    script:
        "../scripts/fit_field.py"


rule field:
    input:
        rules.fit_field.output,
