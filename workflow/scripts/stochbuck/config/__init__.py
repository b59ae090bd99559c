"""Settings: the study config (`settings`) and the parameter catalogue (`catalogue`), each
checked against its JSON schema (`schema`, workflow/schemas/) on load, with a ConfigError that
names the offending key and file.

Only the schema layer is re-exported here: the catalogue builds on stochbuck.design's
distributions, which raise ConfigError, so importing it from this package's top would be a cycle.
"""

from .schema import ConfigError, check_against_schema, load_yaml

__all__ = ["ConfigError", "check_against_schema", "load_yaml"]
