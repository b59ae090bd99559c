from pathlib import Path

# Shared helpers for the rules: paths and which optional inputs a phase needs.


def fitted_parameters_input(wildcards):
    """The fitting phase's output, only when some parameter asks for `source: fitted`."""
    if uses_fitted(config["parameters_file"]):
        return config["fitted_parameters_file"]
    return []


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


def validation_summary_inputs(wildcards):
    """Simulation-side results always; the field curves only when field data are configured."""
    inputs = {
        "simulation_curves": "results/validation/simulation_curves.csv",
        "simulation_coefficients": "results/validation/simulation_coefficients.csv",
        "regression": "results/validation/full_regression.csv",
        "regression_meta": "results/validation/full_regression_meta.yaml",
        "risk": "results/risk/risk.parquet",
    }
    if config["field_data"]["nass_dir"]:
        inputs["field_curves"] = "results/validation/field_curves.csv"
        inputs["field_coefficients"] = "results/validation/field_coefficients.csv"
    return inputs
