# Shared helpers for the rules: paths and which optional inputs a phase needs.


def fitted_parameters_input(wildcards):
    """The fitting phase's output, only when some parameter asks for `source: fitted`."""
    if uses_fitted(config["parameters_file"]):
        return config["fitted_parameters_file"]
    return []
