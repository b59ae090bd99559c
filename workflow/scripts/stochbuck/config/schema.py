"""JSON-schema checks with messages that name the offending key path."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import yaml

SCHEMA_DIR = Path(__file__).resolve().parents[3] / "schemas"


class ConfigError(ValueError):
    """A configuration or parameter file is invalid; the message names the key path."""


def load_yaml(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    with path.open() as handle:
        try:
            data = yaml.safe_load(handle)
        except yaml.YAMLError as err:
            raise ConfigError(f"{path}: not valid YAML ({err})") from err
    return data if data is not None else {}


def _key_path(error: jsonschema.ValidationError) -> str:
    return ".".join(str(part) for part in error.absolute_path) or "<top level>"


def _describe(error: jsonschema.ValidationError) -> str:
    where = _key_path(error)
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        unexpected = sorted(set(error.instance) - set(allowed))
        prefix = "" if where == "<top level>" else where + "."
        keys = ", ".join(prefix + key for key in unexpected)
        return f"{keys}: unknown key (expected one of: {', '.join(allowed)})"
    if error.validator == "required":
        missing = error.message.split("'")[1]
        prefix = "" if where == "<top level>" else where + "."
        return f"{prefix}{missing}: missing required key"
    if error.validator == "exclusiveMinimum":
        return f"{where}: {error.instance!r} must be > {error.validator_value}"
    if error.validator == "minimum":
        return f"{where}: {error.instance!r} must be >= {error.validator_value}"
    if error.validator == "enum":
        return f"{where}: {error.instance!r} is not one of {error.validator_value}"
    if error.validator == "type":
        return f"{where}: {error.instance!r} is not of type {error.validator_value}"
    if error.validator == "pattern":
        return f"{where}: {error.instance!r} does not match {error.validator_value}"
    return f"{where}: {error.message}"


def _leaf_errors(errors):
    # if/then failures nest the real cause inside context; report the innermost ones.
    for error in errors:
        if error.context:
            yield from _leaf_errors(error.context)
        else:
            yield error


def check_against_schema(data: dict, schema_name: str, source: str) -> dict:
    """Validate ``data`` against ``workflow/schemas/<schema_name>``; fill schema defaults."""
    schema = load_yaml(SCHEMA_DIR / schema_name)
    validator_class = jsonschema.Draft202012Validator
    validator = validator_class(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        lines = sorted({_describe(e) for e in _leaf_errors(errors)})
        raise ConfigError(f"{source}: invalid configuration:\n  " + "\n  ".join(lines))
    _fill_defaults(data, schema, schema)
    return data


def _fill_defaults(data, schema, root):
    """Recursively set `default` values of object properties (draft 2020-12 does not)."""
    if "$ref" in schema:
        ref = schema["$ref"].removeprefix("#/").split("/")
        schema = root
        for part in ref:
            schema = schema[part]
    if not isinstance(data, dict):
        return
    for key, sub in schema.get("properties", {}).items():
        if key not in data and "default" in sub:
            data[key] = sub["default"]
        if key in data:
            _fill_defaults(data[key], sub, root)
