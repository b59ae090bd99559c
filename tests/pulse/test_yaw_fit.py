"""Yaw factor fitted from histories: recovers a known population and feeds the design."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from stochbuck import pulse
from stochbuck.config.catalogue import load_parameter_catalogue
from stochbuck.config.schema import ConfigError
from stochbuck.pulse import yaw_fit


def synthetic_histories(factors, rng) -> pd.DataFrame:
    rows = []
    t_ms = np.arange(0, 150, 1.0)
    for k, factor in enumerate(factors):
        dv_kmh = 55 * (1 - np.exp(-t_ms / 40))
        yaw = np.rad2deg(pulse.yaw_rate_history(factor, dv_kmh / 3.6))
        yaw = yaw + rng.normal(0, 2.0, t_ms.size)  # gyro noise, deg/s
        rows.append(
            pd.DataFrame(
                {
                    "test_id": f"T{k:02d}",
                    "t_ms": t_ms,
                    "yaw_rate_deg_per_s": yaw,
                    "delta_v_kmh": dv_kmh,
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def test_per_test_factors_recover_the_population(tmp_path):
    rng = np.random.default_rng(4)
    true = rng.normal(-0.0068, 0.0019, 43)  # as many tests as the thesis' IIHS set
    path = tmp_path / "yaw.csv"
    synthetic_histories(true, rng).to_csv(path, index=False)
    factors = yaw_fit.per_test_factors(yaw_fit.read_yaw_histories(path))
    assert np.allclose(factors.to_numpy(), true, atol=2e-4)
    entry = yaw_fit.yaw_scale_entry(factors, str(path))
    assert entry["mu"] == pytest.approx(true.mean(), abs=1e-4)
    assert entry["sigma"] == pytest.approx(true.std(ddof=1), rel=0.1)


def test_fitted_yaw_entry_replaces_the_published_one(tmp_path, repo):
    entry = {"family": "normal", "mu": -0.005, "sigma": 0.001, "unit": "(deg/ms)/(m/s)"}
    fitted = tmp_path / "fitted_yaw.yaml"
    yaw_fit.write_fitted_yaw(entry, fitted)
    data = yaml.safe_load((repo / "config/parameters.yaml").read_text())
    data["parameters"]["yaw_scale"]["source"] = "fitted"
    data["parameters"]["delta_v_kmh"]["source"] = "fitted"
    catalogue_path = tmp_path / "parameters.yaml"
    catalogue_path.write_text(yaml.safe_dump(data))
    field = tmp_path / "fitted_field.yaml"
    field.write_text(
        yaml.safe_dump(
            {
                "parameters": {
                    "delta_v_kmh": {
                        "family": "lognormal",
                        "meanlog": 3.2,
                        "sdlog": 0.4,
                        "unit": "km/h",
                    }
                }
            }
        )
    )
    catalogue = load_parameter_catalogue(catalogue_path, [field, fitted])
    assert catalogue["yaw_scale"].spec["mu"] == -0.005
    assert catalogue["delta_v_kmh"].spec["meanlog"] == 3.2
    # the same parameter fitted twice is ambiguous
    with pytest.raises(ConfigError, match="parameters.yaw_scale: also fitted in"):
        load_parameter_catalogue(catalogue_path, [field, fitted, fitted])


def test_bad_yaw_file_names_the_column(tmp_path):
    path = tmp_path / "yaw.csv"
    pd.DataFrame(
        {"test_id": ["a"], "t_ms": [0.0], "yaw_deg_s": [1.0], "delta_v_kmh": [0.0]}
    ).to_csv(path, index=False)
    with pytest.raises(ValueError, match="missing column 'yaw_rate_deg_per_s'"):
        yaw_fit.read_yaw_histories(path)
