"""EDR-matched regressions: Table 6 and Figure 25 (field.edr)."""

from __future__ import annotations

import numpy as np
import pytest
from field_cases import (
    edr_table,
)

from stochbuck import field

# ---- EDR-matched regressions (Table 6, Figure 25) -------------------------------------------------------


def test_winsmash_regression_recovers_table6():
    table = edr_table(np.random.default_rng(13))
    fit = field.fit_winsmash_vs_edr(table)
    for term, value in field.PUBLISHED["winsmash_vs_edr"].items():
        se = fit["standard_errors"][term]
        assert se < 0.02
        assert fit["coefficients"][term] == pytest.approx(value, abs=4 * se), term
    assert fit["residual_sd_kmh"] == pytest.approx(4.0, rel=0.1)
    slope = field.fit_pdof_vs_pulse_angle(table)
    assert slope["slope_se"] < 0.02
    assert slope["slope"] == pytest.approx(0.65, abs=4 * slope["slope_se"])


def test_edr_tables_name_missing_and_bad_columns():
    table = edr_table(np.random.default_rng(14), n=20)
    with pytest.raises(ValueError, match="edr.csv: column 'small_overlap' is missing"):
        field.fit_winsmash_vs_edr(table.drop(columns="small_overlap"), source="edr.csv")
    with pytest.raises(ValueError, match="column 'examiner_comment'"):
        field.fit_winsmash_vs_edr(table.assign(examiner_comment=2))
    with pytest.raises(ValueError, match="column 'pdof_deg'"):
        field.fit_pdof_vs_pulse_angle(table.drop(columns="pdof_deg"))
