"""Study settings (config/config.yaml): schema check plus the population-age marginal."""

from __future__ import annotations

from ..design.distributions import Marginal, check_support
from .schema import ConfigError, check_against_schema, load_yaml


def check_config(config: dict, source: str = "config") -> dict:
    """Validate a loaded config dict in place (defaults filled) and return it."""
    check_against_schema(config, "config.schema.yaml", source)
    population_age_marginal(config, source)
    return config


def load_config(path) -> dict:
    return check_config(load_yaml(path), str(path))


def population_age_marginal(config: dict, source: str = "config") -> Marginal:
    spec = config["population_age"]
    # the age uses the catalogue's families and rules, so reuse its schema
    try:
        check_against_schema({"parameters": {"age_years": spec}}, "parameters.schema.yaml", source)
    except ConfigError as err:
        raise ConfigError(str(err).replace("parameters.age_years", "population_age")) from None
    marginal = Marginal("age_years", spec["family"], spec)
    if marginal.covariate is not None:
        raise ConfigError(f"{source}: population_age.family: must not depend on a covariate")
    check_support(marginal, f"{source}: population_age")
    return marginal
