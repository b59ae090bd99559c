"""Eigenvalue regressions on delta-V (thesis Table 8 form)."""

from __future__ import annotations

import numpy as np
import pandas as pd


def ev_regressions(eigenvalues, delta_v_kmh, n_evs: int = 3) -> pd.DataFrame:
    """Table 8 form: per EV an OLS ev_i = intercept + slope * delta_v_kmh + N(0, sigma).

    Columns: ev (1-based), intercept, slope, sigma (residual SD), p_value (of the slope),
    mean, sd (marginal).
    """
    import statsmodels.api as sm

    eigenvalues = np.atleast_2d(np.asarray(eigenvalues, dtype=float))
    delta_v_kmh = np.asarray(delta_v_kmh, dtype=float)
    if eigenvalues.shape[0] != delta_v_kmh.size:
        raise ValueError(
            f"{eigenvalues.shape[0]} eigenvalue rows but {delta_v_kmh.size} delta-V values"
        )
    design = sm.add_constant(delta_v_kmh)
    rows = []
    for i in range(min(n_evs, eigenvalues.shape[1])):
        fit = sm.OLS(eigenvalues[:, i], design).fit()
        rows.append(
            {
                "ev": i + 1,
                "intercept": float(fit.params[0]),
                "slope": float(fit.params[1]),
                "sigma": float(np.sqrt(fit.scale)),
                "p_value": float(fit.pvalues[1]),
                "mean": float(eigenvalues[:, i].mean()),
                "sd": float(eigenvalues[:, i].std(ddof=1)),
            }
        )
    return pd.DataFrame(rows)


def ev_regressions_from_parameters(parameters: dict, n_evs: int = 3) -> pd.DataFrame:
    """Table 8 regressions from the `parameters` mapping of config/parameters.yaml.

    Reads ev1..ev<n_evs> (conditional_normal on delta_v_kmh); returns columns ev, intercept,
    slope, sigma as ev_regressions does.
    """
    rows = []
    for i in range(1, n_evs + 1):
        key = f"ev{i}"
        if key not in parameters:
            raise KeyError(f"parameters lack '{key}'")
        entry = parameters[key]
        if entry.get("family") != "conditional_normal" or entry.get("covariate") != "delta_v_kmh":
            raise ValueError(f"parameter '{key}' must be conditional_normal on delta_v_kmh")
        for field in ("intercept", "slope", "sigma"):
            if field not in entry:
                raise KeyError(f"parameter '{key}' lacks '{field}'")
        rows.append(
            {
                "ev": i,
                "intercept": float(entry["intercept"]),
                "slope": float(entry["slope"]),
                "sigma": float(entry["sigma"]),
            }
        )
    return pd.DataFrame(rows)
