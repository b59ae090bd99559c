"""The parameter catalogue (config/parameters.yaml): loading, checks, fitted overrides, nominals."""

from __future__ import annotations

from pathlib import Path

from ..design.distributions import Marginal, check_support
from .schema import ConfigError, check_against_schema, load_yaml


def _check_catalogue(data: dict, source: str) -> dict[str, Marginal]:
    check_against_schema(data, "parameters.schema.yaml", source)
    marginals = {}
    for name, spec in data["parameters"].items():
        marginal = Marginal(name=name, family=spec["family"], spec=spec)
        check_support(marginal, f"{source}: parameters.{name}")
        marginals[name] = marginal
    for name, marginal in marginals.items():
        cov = marginal.covariate
        if cov is None:
            continue
        if cov not in marginals:
            raise ConfigError(
                f"{source}: parameters.{name}.covariate: unknown parameter {cov!r} "
                f"(expected one of: {', '.join(marginals)})"
            )
        if marginals[cov].covariate is not None:
            raise ConfigError(
                f"{source}: parameters.{name}.covariate: {cov!r} is itself conditional; "
                "a covariate must be sampled unconditionally"
            )
    return marginals


def _merged_fitted(paths) -> tuple[dict, str]:
    """All fitted files as one mapping; a parameter fitted in two files is an error."""
    merged, origin = {}, {}
    for path in paths:
        fitted = load_yaml(path)
        check_against_schema(fitted, "parameters.schema.yaml", str(path))
        for name, spec in fitted["parameters"].items():
            if name in merged:
                raise ConfigError(f"{path}: parameters.{name}: also fitted in {origin[name]}")
            merged[name], origin[name] = spec, str(path)
    return merged, ", ".join(map(str, paths))


def load_parameter_catalogue(
    path: str | Path, fitted_path: str | Path | list | None = None
) -> dict[str, Marginal]:
    """Read and check the catalogue; entries with ``source: fitted`` take the fitted values.

    ``fitted_path``: one fitted file or a list of them (the field fits, the yaw fit, ...).
    """
    data = load_yaml(path)
    source = str(path)
    check_against_schema(data, "parameters.schema.yaml", source)
    fitted_names = [n for n, s in data["parameters"].items() if s.get("source") == "fitted"]
    if fitted_names:
        paths = [fitted_path] if isinstance(fitted_path, (str, Path)) else list(fitted_path or [])
        if not paths:
            raise ConfigError(
                f"{source}: parameters.{fitted_names[0]}.source: 'fitted' needs the fitting "
                "phase's fitted_parameters.yaml, but no fitted file was given"
            )
        fitted, fitted_source = _merged_fitted(paths)
        for name in fitted_names:
            if name not in fitted:
                raise ConfigError(
                    f"{fitted_source}: parameters.{name}: missing, but {source} asks for "
                    "source: fitted"
                )
            spec = dict(fitted[name])
            spec["source"] = "fitted"
            data["parameters"][name] = spec
    return _check_catalogue(data, source)


def fitted_parameter_names(path: str | Path) -> set[str]:
    """Catalogue entries that ask for fitted values (decides the design's workflow inputs)."""
    data = load_yaml(path)
    return {n for n, s in (data.get("parameters") or {}).items() if s.get("source") == "fitted"}


def nominal_sample(
    catalogue: dict[str, Marginal], overrides: dict[str, float] | None = None
) -> dict[str, float]:
    """Median of every parameter; conditional ones at the sample's own covariate values.

    ``overrides`` fix some values first (e.g. delta_v_kmh), so the EV means follow them.
    """
    overrides = dict(overrides or {})
    unknown = sorted(set(overrides) - set(catalogue))
    if unknown:
        raise ConfigError(
            f"unknown parameter(s) {', '.join(unknown)} (expected one of: {', '.join(catalogue)})"
        )
    values = {}
    for name, marginal in catalogue.items():
        if marginal.covariate is None:
            values[name] = float(overrides.get(name, marginal.median()))
    for name, marginal in catalogue.items():
        if marginal.covariate is not None:
            cov_value = values[marginal.covariate]
            values[name] = float(overrides.get(name, marginal.median(cov_value)))
    return {name: values[name] for name in catalogue}
