"""The component-check table (ribcage/component_checks.py): each check against its PMHS range."""

from __future__ import annotations

import pytest

from stochbuck.ribcage import component_checks as cc


def test_each_check_is_judged_against_its_own_pmhs_range(monkeypatch):
    values = {name: low for name, (_, low, _, _) in cc.TARGETS.items()}
    values["hub_ramp_0.8mps"] = 14.95  # below Kent et al. 2004's 17-44 N/mm
    values["cavanaugh_hub"] = 10.0  # Cavanaugh's upper edge: inside
    monkeypatch.setattr(cc, "_model_values", lambda cage: values)
    table = cc.component_checks(cage=None).set_index("check")
    assert set(table.index) == set(cc.TARGETS)
    assert not table.loc["hub_ramp_0.8mps", "inside"]
    assert table.loc["cavanaugh_hub", "inside"]
    assert table.loc["belt_50pct_risk_age30", "inside"] is None  # a point target, not a range
    assert table.loc["hub_ramp_0.8mps", "unit"] == "N/mm"


def test_an_unlisted_check_names_itself(monkeypatch):
    monkeypatch.setattr(cc, "_model_values", lambda cage: {"rib_twist": 1.0})
    with pytest.raises(KeyError, match="rib_twist"):
        cc.component_checks(cage=None)
