"""Parameter catalogue and study settings: schema errors name the key; fitted overrides; nominals."""

from __future__ import annotations

import copy

import pytest
import yaml

from stochbuck.config.catalogue import load_parameter_catalogue, nominal_sample
from stochbuck.config.schema import ConfigError
from stochbuck.config.settings import check_config


@pytest.fixture()
def raw_catalogue(repo):
    return yaml.safe_load((repo / "config" / "parameters.yaml").read_text())


def write(tmp_path, data, name="parameters.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (
            lambda p: p["airbag_radius_mm"].update(family="gamma"),
            "parameters.airbag_radius_mm.family",
        ),
        (
            lambda p: p["airbag_radius_mm"].pop("sigma"),
            "parameters.airbag_radius_mm.sigma: missing",
        ),
        (
            lambda p: p["belt_limiter_kn"].update(sigma=0.0),
            "parameters.belt_limiter_kn.sigma: 0.0 must be > 0",
        ),
        (lambda p: p["delta_v_kmh"].update(sdlog=-0.4), "parameters.delta_v_kmh.sdlog"),
        (
            lambda p: p["belt_friction"].update(min=0.5),
            "parameters.belt_friction.min: 0.5 must be < max",
        ),
        (
            lambda p: p["pdof_deg"].update(truncation={"lower": 300.0, "upper": 400.0}),
            "parameters.pdof_deg.truncation: [300.0, 400.0] excludes",
        ),
        (
            lambda p: p["ip_distance_mm"].update(truncation={"lower": 10.0, "upper": -10.0}),
            "parameters.ip_distance_mm.truncation: lower 10.0 must be < upper",
        ),
        (
            lambda p: p["airbag_trigger_ms"].update(truncation={"upper": -1.0}),
            "parameters.airbag_trigger_ms.truncation: upper -1.0 excludes",
        ),
        (
            lambda p: p["seat_friction"].update(colour="red"),
            "parameters.seat_friction.colour: unknown key",
        ),
        (
            lambda p: p["ev1"].update(covariate="speed_kmh"),
            "parameters.ev1.covariate: unknown parameter",
        ),
        (lambda p: p["ev2"].update(source="guessed"), "parameters.ev2.source"),
        (
            lambda p: p["ev3"].update(intercept="high"),
            "parameters.ev3.intercept: 'high' is not of type",
        ),
    ],
)
def test_each_schema_error_names_the_key(tmp_path, raw_catalogue, edit, expected):
    edit(raw_catalogue["parameters"])
    with pytest.raises(ConfigError) as info:
        load_parameter_catalogue(write(tmp_path, raw_catalogue))
    assert expected in str(info.value)


def test_unknown_top_level_key(tmp_path, raw_catalogue):
    raw_catalogue["paramters"] = {}
    with pytest.raises(ConfigError, match="paramters: unknown key"):
        load_parameter_catalogue(write(tmp_path, raw_catalogue))


def test_missing_file_named(tmp_path):
    with pytest.raises(ConfigError, match="nothing.yaml: file not found"):
        load_parameter_catalogue(tmp_path / "nothing.yaml")


def test_fitted_source_takes_fitted_values(tmp_path, raw_catalogue):
    raw_catalogue["parameters"]["delta_v_kmh"]["source"] = "fitted"
    path = write(tmp_path, raw_catalogue)
    with pytest.raises(ConfigError, match="delta_v_kmh.source: 'fitted' needs"):
        load_parameter_catalogue(path)
    fitted = {
        "parameters": {
            "delta_v_kmh": {"family": "lognormal", "meanlog": 3.5, "sdlog": 0.3, "unit": "km/h"}
        }
    }
    catalogue = load_parameter_catalogue(path, write(tmp_path, fitted, "fitted.yaml"))
    assert catalogue["delta_v_kmh"].spec["meanlog"] == 3.5
    assert catalogue["delta_v_kmh"].spec["source"] == "fitted"
    # other entries keep their published values
    assert catalogue["pdof_deg"].spec["mu"] == -2.2
    fitted["parameters"] = {"pdof_deg": fitted["parameters"]["delta_v_kmh"]}
    with pytest.raises(ConfigError, match="parameters.delta_v_kmh: missing"):
        load_parameter_catalogue(path, write(tmp_path, fitted, "fitted.yaml"))


def test_nominal_sample_medians_and_conditionals(catalogue):
    nominal = nominal_sample(catalogue, {"delta_v_kmh": 56.0})
    assert nominal["delta_v_kmh"] == 56.0
    assert nominal["airbag_radius_mm"] == pytest.approx(332.0)
    assert nominal["steering_slide_mm"] == pytest.approx(0.0)
    assert nominal["ev2"] == pytest.approx(0.97 - 0.030 * 56.0)
    # at 56 km/h fewer than half the cases have IP intrusion -> median 0
    assert nominal["ip_intrusion_mm"] == 0.0
    with pytest.raises(ConfigError, match="belt_limit_kn"):
        nominal_sample(catalogue, {"belt_limit_kn": 4.0})


def test_config_errors_name_the_key(repo):
    base = yaml.safe_load((repo / "config" / "config.yaml").read_text())
    check_config(copy.deepcopy(base))
    cases = [
        (lambda c: c.update(n_samples=0), "n_samples: 0 must be >= 1"),
        (lambda c: c.update(n_sample=10), "n_sample: unknown key"),
        (lambda c: c.pop("seed"), "seed: missing required key"),
        (lambda c: c["bolt"].update(diameter_sd_mm=-1), "bolt.diameter_sd_mm: -1 must be > 0"),
        (lambda c: c["population_age"].update(sdlog=0), "population_age.sdlog: 0 must be > 0"),
        (lambda c: c["population_age"].update(family="beta"), "population_age.family"),
        (
            lambda c: c["population_age"].update(truncation={"lower": 150.0, "upper": 100.0}),
            "population_age.truncation: lower 150.0 must be < upper",
        ),
        (lambda c: c.update(lhs_optimization="lloyd"), "lhs_optimization: 'lloyd' is not one of"),
    ]
    for edit, expected in cases:
        config = copy.deepcopy(base)
        edit(config)
        with pytest.raises(ConfigError) as info:
            check_config(config)
        assert expected in str(info.value), (expected, str(info.value))
