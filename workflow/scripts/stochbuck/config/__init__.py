"""Settings: the study config and the parameter catalogue, each checked against its JSON schema
(workflow/schemas/) on load, with a ConfigError that names the offending key and file."""

from .catalogue import fitted_parameter_names, load_parameter_catalogue, nominal_sample
from .schema import ConfigError, check_against_schema, load_yaml
from .settings import check_config, load_config, population_age_marginal

__all__ = [
    "ConfigError",
    "check_against_schema",
    "check_config",
    "fitted_parameter_names",
    "load_config",
    "load_parameter_catalogue",
    "load_yaml",
    "nominal_sample",
    "population_age_marginal",
]
