"""Bounded Latin-hypercube search of the phase-5 calibration parameters.

The search space (config/calibration_search.yaml) names each parameter, its physical bounds and
the config keys it is written to. `run_search` evaluates every design point with a caller-given
objective (the DOE through buck, rib cage and risk) and appends one row per point to a CSV, so an
interrupted search resumes where it stopped and a failed evaluation is kept with its status.
`summarise` ranks the points by RMSE against the published table, also inside the constraint
sub-regions, and gives each parameter's rank correlation with the RMSE.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd
import yaml
from scipy.stats import qmc, spearmanr

from .settings import load_yaml

CONFIG_FILES = ("buck", "ribcage")
# A row whose risk falls by more than this from one delta-V to the next is not monotonic: a
# calibration that fits the table through such rows fits noise, not the injury trend.
MONOTONIC_TOL = 0.02


@dataclass(frozen=True)
class Target:
    file: str  # "buck" or "ribcage"
    key: tuple[str | int, ...]  # path into the config; ints index lists
    offset: float = 0.0


@dataclass(frozen=True)
class SearchParameter:
    name: str
    low: float
    high: float
    why: str
    targets: tuple[Target, ...]


@dataclass(frozen=True)
class Constraint:
    name: str
    parameter: str
    low: float
    high: float
    why: str


def _parse_key(dotted: str) -> tuple[str | int, ...]:
    return tuple(int(p) if p.isdigit() else p for p in dotted.split("."))


def _lookup(cfg, key: tuple, where: str):
    node = cfg
    for i, part in enumerate(key):
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            shown = ".".join(str(p) for p in key[: i + 1])
            raise ValueError(f"{where}: key '{shown}' not found in the config") from None
    return node


def load_search_space(
    path: Path, buck_cfg: dict, cage_cfg: dict
) -> tuple[list[SearchParameter], list[Constraint]]:
    """Parameters and constraints, checked against the configs they will be written to."""
    raw = load_yaml(Path(path))
    configs = {"buck": buck_cfg, "ribcage": cage_cfg}
    params = []
    for name, spec in (raw.get("parameters") or {}).items():
        where = f"{path}: parameters.{name}"
        for field in ("bounds", "targets"):
            if field not in spec:
                raise ValueError(f"{where}: missing '{field}'")
        low, high = (float(b) for b in spec["bounds"])
        if not low < high:
            raise ValueError(f"{where}.bounds: lower bound must be below the upper ({low}, {high})")
        targets = []
        for j, t in enumerate(spec["targets"]):
            if t.get("file") not in CONFIG_FILES:
                raise ValueError(f"{where}.targets[{j}].file must be one of {CONFIG_FILES}")
            key = _parse_key(str(t["key"]))
            value = _lookup(configs[t["file"]], key, f"{where}.targets[{j}]")
            if not isinstance(value, (int, float)):
                raise ValueError(f"{where}.targets[{j}]: '{t['key']}' is not a number")
            if t["file"] == "ribcage" and key[0] == "free_parameters":
                lo_doc, hi_doc = cage_cfg["free_parameters"][key[1]]["bounds"]
                if low < lo_doc or high > hi_doc:
                    raise ValueError(
                        f"{where}.bounds [{low}, {high}] leave ribcage.yaml's documented bounds "
                        f"[{lo_doc}, {hi_doc}] for {key[1]}"
                    )
            targets.append(Target(t["file"], key, float(t.get("offset", 0.0))))
        params.append(SearchParameter(name, low, high, str(spec.get("why", "")), tuple(targets)))
    if not params:
        raise ValueError(f"{path}: no parameters")
    names = {p.name for p in params}
    constraints = []
    for name, spec in (raw.get("constraints") or {}).items():
        if spec.get("parameter") not in names:
            raise ValueError(
                f"{path}: constraints.{name}.parameter '{spec.get('parameter')}' is not a "
                "search parameter"
            )
        low, high = (float(b) for b in spec["range"])
        constraints.append(Constraint(name, spec["parameter"], low, high, str(spec.get("why", ""))))
    return params, constraints


def design(params: list[SearchParameter], n_points: int, seed: int) -> pd.DataFrame:
    """n Latin-hypercube points inside the bounds (same seed, same points)."""
    unit = qmc.LatinHypercube(d=len(params), seed=seed).random(n_points)
    low = np.array([p.low for p in params])
    high = np.array([p.high for p in params])
    out = pd.DataFrame(low + unit * (high - low), columns=[p.name for p in params])
    out.index.name = "point"
    return out


def apply(params: list[SearchParameter], point: dict, buck_cfg: dict, cage_cfg: dict):
    """Copies of the two configs with the point's values written to every target."""
    configs = {"buck": copy.deepcopy(buck_cfg), "ribcage": copy.deepcopy(cage_cfg)}
    for p in params:
        for t in p.targets:
            parent = _lookup(configs[t.file], t.key[:-1], p.name)
            parent[t.key[-1]] = float(point[p.name]) + t.offset
    return configs["buck"], configs["ribcage"]


def set_values(buck_cfg: dict, cage_cfg: dict, assignments: list[str]) -> tuple[dict, dict]:
    """Copies of the configs with 'file:dotted.key=value' assignments (value read as YAML, e.g.
    'buck:belt.shoulder_points.1.link=abdomen'); the key must exist."""
    configs = {"buck": copy.deepcopy(buck_cfg), "ribcage": copy.deepcopy(cage_cfg)}
    for text in assignments:
        target, sep, value = text.partition("=")
        file, colon, dotted = target.partition(":")
        if not (sep and colon) or file not in CONFIG_FILES:
            raise ValueError(
                f"--set '{text}': expected file:dotted.key=value, file in {CONFIG_FILES}"
            )
        key = _parse_key(dotted)
        _lookup(configs[file], key, f"--set '{text}'")  # the key must exist
        try:  # YAML 1.1 reads '2.0e7' as a string
            parsed = float(value)
        except ValueError:
            parsed = yaml.safe_load(value)
        _lookup(configs[file], key[:-1], f"--set '{text}'")[key[-1]] = parsed
    return configs["buck"], configs["ribcage"]


Objective = Callable[[dict, dict], dict]


def run_search(
    params: list[SearchParameter],
    points: pd.DataFrame,
    objective: Objective,
    out_csv: Path,
    buck_cfg: dict,
    cage_cfg: dict,
) -> pd.DataFrame:
    """Evaluate every point not yet in out_csv; one appended row per point.

    objective(buck_cfg, cage_cfg) returns a dict with at least 'rmse' (NaN if cells failed) and
    any further scalar columns (failed-run count, per-cell risks). An exception is recorded as
    the row's status and the search goes on.
    """
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    with _Lock(out_csv.with_name(out_csv.name + ".lock")):
        return _run_search(params, points, objective, out_csv, buck_cfg, cage_cfg)


class _Lock:
    """One writer per results file: a second search on it would evaluate points twice."""

    def __init__(self, path: Path):
        self.path = path

    def __enter__(self):
        if self.path.exists():
            pid = int(self.path.read_text().strip() or 0)
            try:
                os.kill(pid, 0)
                alive = pid > 0
            except OSError:
                alive = False
            if alive:
                raise RuntimeError(
                    f"{self.path}: search process {pid} is still writing this results file"
                )
        self.path.write_text(str(os.getpid()))
        return self

    def __exit__(self, *exc):
        self.path.unlink(missing_ok=True)


def read_results(out_csv: Path) -> pd.DataFrame:
    """The results file, one row per point (the first, if a point was written twice)."""
    done = pd.read_csv(out_csv, index_col="point")
    return done[~done.index.duplicated()]


def _run_search(params, points, objective, out_csv, buck_cfg, cage_cfg) -> pd.DataFrame:
    names = [p.name for p in params]
    done = read_results(out_csv) if out_csv.exists() else None
    if done is not None:
        missing = [n for n in names if n not in done.columns]
        if missing:
            raise ValueError(f"{out_csv}: made with another search space (no column {missing[0]})")
        common = done.index.intersection(points.index)
        if not np.allclose(done.loc[common, names].to_numpy(), points.loc[common].to_numpy()):
            raise ValueError(
                f"{out_csv}: its points differ from this design (other seed, bounds or --points); "
                "use another --out or delete the file"
            )
    for i, row in points.iterrows():
        if done is not None and i in done.index:
            continue
        buck, cage = apply(params, row.to_dict(), buck_cfg, cage_cfg)
        try:
            result = {"status": "ok", **objective(buck, cage)}
        except Exception as err:  # keep the point and say why it failed
            result = {"status": f"error: {type(err).__name__}: {err}", "rmse": np.nan}
        line = pd.DataFrame([{**row.to_dict(), **result}], index=pd.Index([i], name="point"))
        line.to_csv(out_csv, mode="a", header=not out_csv.exists())
    return read_results(out_csv)


def max_risk_drop(table: pd.DataFrame) -> float:
    """Largest fall in risk from one delta-V to the next higher one within a PDOF row of a
    layout table (PDOF rows x delta-V columns; empty cells skipped); 0 if every row rises."""
    worst = 0.0
    for _, row in table.iterrows():
        values = row.dropna().to_numpy(float)
        if values.size > 1:
            worst = max(worst, float(np.max(values[:-1] - values[1:])))
    return worst


def _best(frame: pd.DataFrame):
    return frame.loc[frame["rmse"].idxmin()] if len(frame) else None


def summarise(
    results: pd.DataFrame, params: list[SearchParameter], constraints: list[Constraint]
) -> dict:
    """Best point overall, with monotonic rows (if results has `max_risk_drop`) and inside each
    constraint (also with monotonic rows), and each parameter's rank correlation with the RMSE."""
    ok = results[np.isfinite(results["rmse"])]
    monotonic = ok[ok["max_risk_drop"] <= MONOTONIC_TOL] if "max_risk_drop" in ok else ok.iloc[:0]
    out = {
        "n_points": len(results),
        "n_evaluated": len(ok),
        "n_monotonic": len(monotonic),
        "best": _best(ok),
        "best_monotonic": _best(monotonic),
        "constrained": {},
        "constrained_monotonic": {},
        "spearman": {},
    }
    for c in constraints:
        out["constrained"][c.name] = _best(ok[ok[c.parameter].between(c.low, c.high)])
        inside = monotonic[monotonic[c.parameter].between(c.low, c.high)]
        out["constrained_monotonic"][c.name] = _best(inside)
    for p in params:
        if len(ok) >= 3:
            out["spearman"][p.name] = float(spearmanr(ok[p.name], ok["rmse"]).statistic)
    return out
