"""Bounded calibration search (issue 4 item 5): search space, design, resumable runs, summary."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from stochbuck import calibration_search as cs
from stochbuck.settings import load_yaml

REPO = Path(__file__).resolve().parents[1]
SPACE = REPO / "config" / "calibration_search.yaml"


@pytest.fixture(scope="module")
def configs():
    return load_yaml(REPO / "config" / "buck.yaml"), load_yaml(REPO / "config" / "ribcage.yaml")


@pytest.fixture(scope="module")
def space(configs):
    return cs.load_search_space(SPACE, *configs)


def _write_space(tmp_path, parameters, constraints=None) -> Path:
    path = tmp_path / "space.yaml"
    path.write_text(yaml.safe_dump({"parameters": parameters, "constraints": constraints or {}}))
    return path


def test_repo_search_space_resolves_against_the_configs(space):
    params, constraints = space
    names = {p.name for p in params}
    assert {"arm_rest_protrusion_mm", "spine_twist_range_rad", "cortical_thickness_scale"} <= names
    twist = next(p for p in params if p.name == "spine_twist_range_rad")
    # one number for both spine joints' axial twist (3rd entry of `range`)
    assert [t.key for t in twist.targets] == [
        ("occupant", "joints", "lumbar", "range", 2),
        ("occupant", "joints", "thoracic", "range", 2),
    ]
    assert [c.parameter for c in constraints] == ["cortical_thickness_scale"]


def test_bad_search_space_names_the_offending_entry(tmp_path, configs):
    bad_key = {"x": {"bounds": [1, 2], "targets": [{"file": "buck", "key": "interior.nope"}]}}
    with pytest.raises(ValueError, match=r"parameters\.x.*'interior\.nope' not found"):
        cs.load_search_space(_write_space(tmp_path, bad_key), *configs)
    wide = {
        "c": {
            "bounds": [0.1, 1.0],
            "targets": [
                {"file": "ribcage", "key": "free_parameters.cortical_thickness_scale.nominal"}
            ],
        }
    }
    with pytest.raises(ValueError, match="documented bounds.*cortical_thickness_scale"):
        cs.load_search_space(_write_space(tmp_path, wide), *configs)
    flipped = {"y": {"bounds": [2, 1], "targets": [{"file": "buck", "key": "solver.time_step_s"}]}}
    with pytest.raises(ValueError, match=r"parameters\.y\.bounds"):
        cs.load_search_space(_write_space(tmp_path, flipped), *configs)
    ok = {"y": {"bounds": [1, 2], "targets": [{"file": "buck", "key": "solver.time_step_s"}]}}
    with pytest.raises(ValueError, match="constraints.k.parameter 'z'"):
        cs.load_search_space(
            _write_space(tmp_path, ok, {"k": {"parameter": "z", "range": [1, 2]}}), *configs
        )


def test_design_is_a_seeded_latin_hypercube_inside_the_bounds(space):
    params, _ = space
    a, b = cs.design(params, 20, seed=3), cs.design(params, 20, seed=3)
    pd.testing.assert_frame_equal(a, b)
    assert not a.equals(cs.design(params, 20, seed=4))
    for p in params:
        col = a[p.name]
        assert col.between(p.low, p.high).all()
        # Latin hypercube: exactly one point in each of the 20 equal strata of every parameter
        strata = np.floor((col - p.low) / (p.high - p.low) * 20).astype(int)
        assert sorted(strata) == list(range(20))


def test_apply_writes_every_target_with_its_offset_and_keeps_the_inputs(space, configs):
    params, _ = space
    buck, cage = configs
    point = {p.name: p.low for p in params} | {
        "arm_rest_top_mm": 333.0,
        "spine_twist_range_rad": 0.2,
    }
    before = copy.deepcopy((buck, cage))
    new_buck, new_cage = cs.apply(params, point, buck, cage)
    assert new_buck["interior"]["arm_rest"]["z_range_mm"] == [253.0, 333.0]
    assert new_buck["occupant"]["joints"]["lumbar"]["range"][2] == 0.2
    assert new_buck["occupant"]["joints"]["thoracic"]["range"][2] == 0.2
    cortical = next(p for p in params if p.name == "cortical_thickness_scale")
    assert new_cage["free_parameters"]["cortical_thickness_scale"]["nominal"] == cortical.low
    assert (buck, cage) == before  # inputs untouched


def test_run_search_resumes_keeps_failures_and_refuses_another_design(tmp_path, space, configs):
    params, constraints = space
    points = cs.design(params, 6, seed=1)
    # only point 0 inside the constraint's 0.95-1.05; point 1 (the failing one) is outside
    points["cortical_thickness_scale"] = [0.988, 0.721, 1.065, 0.797, 1.129, 0.883]
    calls = []

    def objective(buck, cage):
        x = buck["interior"]["arm_rest"]["protrusion_mm"]
        calls.append(x)
        if len(calls) == 2:
            raise RuntimeError("cage unstable")
        scale = cage["free_parameters"]["cortical_thickness_scale"]["nominal"]
        return {"rmse": abs(x - 80.0) / 100.0 + abs(scale - 1.0), "n_failed": 0}

    out = tmp_path / "search.csv"
    first = cs.run_search(params, points.iloc[:4], objective, out, *configs)
    assert len(first) == 4 and len(calls) == 4
    assert first["status"].iloc[1] == "error: RuntimeError: cage unstable"
    assert np.isnan(first["rmse"].iloc[1])
    # rerun with the whole design: the four done points are not evaluated again
    full = cs.run_search(params, points, objective, out, *configs)
    assert len(full) == 6 and len(calls) == 6
    np.testing.assert_allclose(full[[p.name for p in params]].to_numpy(), points.to_numpy())
    with pytest.raises(ValueError, match="points differ from this design"):
        cs.run_search(params, cs.design(params, 6, seed=1), objective, out, *configs)

    summary = cs.summarise(full, params, constraints)
    ok = full[np.isfinite(full["rmse"])]
    assert summary["n_points"] == 6 and summary["n_evaluated"] == 5
    assert summary["best"]["rmse"] == ok["rmse"].min()
    inside = ok[ok["cortical_thickness_scale"].between(0.95, 1.05)]
    assert list(inside.index) == [0]
    assert summary["constrained"]["cortical_thickness_near_nominal"].name == 0
    assert set(summary["spearman"]) == {p.name for p in params}


def test_script_scores_real_doe_points(tmp_path):
    """Two points on the 2 x 2 sub-grid through buck, rib cage and risk."""
    out = tmp_path / "search.csv"
    env = dict(os.environ, PYTHONPATH=str(REPO / "workflow" / "scripts"))
    cmd = [sys.executable, "workflow/scripts/calibration_search.py", "--quick", "--points", "2"]
    subprocess.run(cmd + ["--out", str(out)], cwd=REPO, check=True, env=env, capture_output=True)
    rows = pd.read_csv(out, index_col="point")
    assert list(rows.index) == [0, 1]
    assert (rows["status"] == "ok").all() and (rows["n_cells"] == 4).all()
    cells = rows[["p_ais3_-15_40", "p_ais3_-15_60", "p_ais3_-45_40", "p_ais3_-45_60"]]
    # a failed run leaves its cell empty and the point's RMSE NaN, never a smaller error
    assert (rows["n_failed"] == cells.isna().sum(axis=1)).all()
    assert (np.isnan(rows["rmse"]) == (rows["n_failed"] > 0)).all()
    values = cells.to_numpy().ravel()
    values = values[np.isfinite(values)]
    assert values.size and ((values >= 0) & (values <= 1)).all()
    assert rows["rmse"].notna().any()
    # risk rises with delta-V at -15 deg (the DOE's monotonic trend)
    frontal = rows[["p_ais3_-15_40", "p_ais3_-15_60"]].dropna()
    assert len(frontal) and (frontal["p_ais3_-15_60"] >= frontal["p_ais3_-15_40"]).all()


def test_one_writer_per_results_file_and_duplicates_read_once(tmp_path, space, configs):
    params, _ = space
    points = cs.design(params, 2, seed=1)
    out = tmp_path / "search.csv"
    lock = tmp_path / "search.csv.lock"
    lock.write_text(str(os.getppid()))  # a live process holds the file
    with pytest.raises(RuntimeError, match="still writing this results file"):
        cs.run_search(params, points, lambda b, c: {"rmse": 0.3}, out, *configs)
    lock.write_text("999999999")  # left by a process that is gone: taken over
    cs.run_search(params, points, lambda b, c: {"rmse": 0.3}, out, *configs)
    assert not lock.exists()
    with out.open("a") as f:  # a point written twice (two writers before the lock existed)
        f.write(out.read_text().splitlines()[1].replace(",0.3", ",0.9") + "\n")
    again = cs.read_results(out)
    assert list(again.index) == [0, 1] and (again["rmse"] == 0.3).all()


def test_max_risk_drop_finds_the_largest_fall_along_delta_v():
    table = pd.DataFrame(
        [[np.nan, 0.1, 0.3, 0.25], [0.0, 0.6, 0.5, 0.9]],
        index=[-15.0, -25.0],
        columns=[30.0, 40.0, 50.0, 60.0],
    )
    assert cs.max_risk_drop(table) == pytest.approx(0.1)
    assert cs.max_risk_drop(table.iloc[:, :2]) == 0.0


def test_set_values_changes_a_copy_and_names_a_bad_key(configs):
    buck, cage = configs
    new_buck, new_cage = cs.set_values(
        buck,
        cage,
        [
            "buck:belt.shoulder_points.1.link=abdomen",
            "buck:belt.shoulder_points.1.point_mm=[88.5, -95.0, 153.0]",
            "ribcage:soft_tissue.abdominal_bottoming_n_per_m3=2.0e7",
        ],
    )
    assert new_buck["belt"]["shoulder_points"][1] == {
        "link": "abdomen",
        "point_mm": [88.5, -95.0, 153.0],
    }
    assert new_cage["soft_tissue"]["abdominal_bottoming_n_per_m3"] == 2.0e7
    assert buck["belt"]["shoulder_points"][1]["link"] == "thorax"  # inputs untouched
    with pytest.raises(ValueError, match="'belt.shoulder_pointz' not found"):
        cs.set_values(buck, cage, ["buck:belt.shoulder_pointz.1.link=abdomen"])
    with pytest.raises(ValueError, match="expected file:dotted.key=value"):
        cs.set_values(buck, cage, ["belt.shoulder_points.1.link=abdomen"])


def test_abdomen_search_space_resolves_and_varies_the_bottoming(configs):
    params, _ = cs.load_search_space(REPO / "config" / "calibration_search_abdomen.yaml", *configs)
    names = [p.name for p in params]
    assert names[-2:] == ["abdominal_bottoming_n_per_m3", "abdominal_bottoming_onset_mm"]
    cortical = next(p for p in params if p.name == "cortical_thickness_scale")
    assert (cortical.low, cortical.high) == (0.9, 1.2)


def test_door_offsets_score_the_mean_table(monkeypatch, configs):
    """With door offsets the objective runs one DOE per lateral door shift and scores the mean
    table; the worst single DOE is reported beside it."""
    sys.path.insert(0, str(REPO / "workflow" / "scripts"))
    import calibration_search as script

    from stochbuck import mechanisms as mech

    grid = mech.doe_grid((40.0, 60.0), (-15.0, -45.0))
    seen = []

    def fake_doe(grid_, jobs, buck, cage):
        # risk 0.2 at the nominal door, 0.0 and 0.4 one millimetre either side
        y = buck["interior"]["door"]["y_trim_mm"]
        seen.append(y)
        p = 0.2 + 0.2 * (y - configs[0]["interior"]["door"]["y_trim_mm"])
        rows = [
            {"delta_v_kmh": r.delta_v_kmh, "pdof_deg": r.pdof_deg, "age_years": 30.0,
             "p_ais2": p, "p_ais3": p, "expected_nfr": 1.0, "mechanism": "I"}
            for r in grid_.itertuples()
        ]  # fmt: skip
        peaks = pd.DataFrame({"status": ["ok"] * len(rows)})
        return peaks, pd.DataFrame(rows)

    monkeypatch.setattr(script, "_run_doe", fake_doe)
    buck, cage = configs
    nominal = script.make_objective(grid, 1)(buck, cage)
    jittered = script.make_objective(grid, 1, (-1.0, 0.0, 1.0))(buck, cage)
    y0 = buck["interior"]["door"]["y_trim_mm"]
    assert seen == [y0, y0 - 1.0, y0, y0 + 1.0]
    assert buck["interior"]["door"]["y_trim_mm"] == y0  # the point's config is not changed
    # the mean table equals the nominal one here, the spread shows in the worst single DOE
    assert jittered["rmse"] == pytest.approx(nominal["rmse"])
    for col in ("p_ais3_-15_40", "p_ais3_-45_60"):
        assert jittered[col] == pytest.approx(0.2)

    def rmse_at(p):
        table = pd.DataFrame(
            [{"delta_v_kmh": r.delta_v_kmh, "pdof_deg": r.pdof_deg, "age_years": 30.0,
              "p_ais3": p} for r in grid.itertuples()]
        )  # fmt: skip
        return mech.rmse_covered(mech.published_comparison(table, 30.0))

    worst = max(rmse_at(p) for p in (0.0, 0.2, 0.4))
    assert jittered["rmse_max_over_offsets"] == pytest.approx(worst)
    assert worst > nominal["rmse"]
