"""Bounded Latin-hypercube search of the phase-5 calibration parameters.

Run from the repo root:

    python workflow/scripts/calibration_search.py [--points 200] [--seed 1] [--jobs 2]

Every point of a Latin hypercube over config/calibration_search.yaml (physical bounds of the
side-structure pads, the spine's axial twist and the rib cage's free parameters) runs the
phase-5 DOE of calibrate_ribcage.py (20 cells, nominal parameters) and is scored by the RMSE of
its 30-year-old AIS3+ table against the published one. Rows go to results/calibration/search.csv
as they finish (rerunning resumes; a failed point is kept with its status). The report,
docs/calibration_search.md, gives the current configs' RMSE, the best point overall and inside
each constraint, and each parameter's rank correlation with the RMSE. The configs are not
changed: which values to take stays a modelling decision (docs/calibration.md).
"""

from __future__ import annotations

import argparse
import copy
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

import calibrate_ribcage as cal  # noqa: E402

from stochbuck import calibration_search as cs  # noqa: E402
from stochbuck import mechanisms as mech  # noqa: E402
from stochbuck.settings import load_yaml  # noqa: E402

SPACE = Path("config/calibration_search.yaml")
OUT = Path("results/calibration/search.csv")
DOC = Path("docs/calibration_search.md")


def cell_column(pdof: float, dv: float) -> str:
    return f"p_ais3_{pdof:g}_{dv:g}"


def _run_doe(grid, jobs, buck: dict, cage: dict):
    with tempfile.TemporaryDirectory() as tmp:
        buck_path, cage_path = Path(tmp, "buck.yaml"), Path(tmp, "ribcage.yaml")
        buck_path.write_text(yaml.safe_dump(buck))
        cage_path.write_text(yaml.safe_dump(cage))
        return cal.run(grid, jobs, buck_path, cage_path)


def _mean_doe(does: list[pd.DataFrame]) -> pd.DataFrame:
    """Cell-by-cell mean risk of DOE tables on the same grid (NaN where any run failed); the
    mechanism is the nominal placement's."""
    out = does[0].copy()
    for col in ("p_ais2", "p_ais3", "expected_nfr"):
        out[col] = np.mean([d[col].to_numpy() for d in does], axis=0)
    return out


def make_objective(grid: pd.DataFrame, jobs: int, door_offsets_mm=(0.0,)):
    """The DOE score of a point. With several door_offsets_mm the DOE runs once per lateral
    shift of the door trim (and the arm rest on it) and the point is scored on the mean table:
    near a risk threshold a single DOE's cells swing with millimetres of placement, and the mean
    is what a calibration can rely on (`rmse_max_over_offsets` gives the worst single DOE)."""
    offsets = [float(o) for o in door_offsets_mm]

    def objective(buck: dict, cage: dict) -> dict:
        runs = []
        for offset in offsets:
            shifted = copy.deepcopy(buck)
            shifted["interior"]["door"]["y_trim_mm"] = (
                float(buck["interior"]["door"]["y_trim_mm"]) + offset
            )
            runs.append(_run_doe(grid, jobs, shifted, cage))
        peaks = pd.concat([r[0] for r in runs], ignore_index=True)
        doe = _mean_doe([r[1] for r in runs]) if len(runs) > 1 else runs[0][1]
        # over the published cells the grid covers (all 20 in the full DOE); NaN if one failed
        comparison = mech.published_comparison(doe, 30.0)
        out = {"rmse": mech.rmse_covered(comparison), "n_cells": len(comparison)}
        out["n_failed"] = int((peaks["status"] != "ok").sum())
        if len(runs) > 1:
            single = [mech.rmse_covered(mech.published_comparison(r[1], 30.0)) for r in runs]
            out["rmse_max_over_offsets"] = float(np.max(single))
        onset = mech.mechanism_onset(doe)
        out["mechanism_ii_from_pdof_at_40_kmh"] = onset.get(40.0, np.nan)
        out["mechanism_ii_from_pdof_at_80_kmh"] = onset.get(80.0, np.nan)
        out["onset_as_published"] = mech.onset_matches_published(onset)
        out |= {cell_column(pdof, dv): np.nan for pdof, dv in mech.PUBLISHED_AIS3_AGE30}
        for r in comparison.itertuples():
            out[cell_column(r.pdof_deg, r.delta_v_kmh)] = float(r.model_p_ais3)
        return out

    return objective


def _cell_table(row: pd.Series) -> str:
    return mech.markdown_table(_layout(row))


def with_risk_drop(results: pd.DataFrame) -> pd.DataFrame:
    """results plus `max_risk_drop` (stochbuck.calibration_search.max_risk_drop) of each point's
    table, from its stored cells (so older results files get it too)."""
    out = results.copy()
    out["max_risk_drop"] = [cs.max_risk_drop(_layout(row)) for _, row in results.iterrows()]
    return out


def _layout(row: pd.Series) -> pd.DataFrame:
    model = mech.published_table() * np.nan
    for pdof, dv in mech.PUBLISHED_AIS3_AGE30:
        model.loc[pdof, dv] = row[cell_column(pdof, dv)]
    return model


def _values(row: pd.Series, params) -> str:
    return ", ".join(f"{p.name} {row[p.name]:.3g}" for p in params)


def _base_args(args) -> str:
    out = ""
    if args.buck_config != cal.BUCK_CONFIG:
        out += f" --buck-config {args.buck_config}"
    if args.ribcage_config != cal.RIBCAGE_CONFIG:
        out += f" --ribcage-config {args.ribcage_config}"
    if args.space != SPACE:
        out += f" --space {args.space}"
    out += "".join(f" --set '{a}'" for a in args.set)
    if args.door_offsets_mm != "0":
        out += f" --door-offsets-mm={args.door_offsets_mm}"
    return out


def document(results, params, constraints, current: dict, args) -> str:
    s = cs.summarise(results, params, constraints)
    out = ["# Phase-5 calibration: bounded parameter search\n\n",
           "Written by `python workflow/scripts/calibration_search.py "
           f"--points {args.points} --seed {args.seed}{_base_args(args)}` (do not edit by hand). Each point runs "
           "the 20-cell DOE of `calibrate_ribcage.py` (nominal parameters, age 30, AIS3+) and is "
           "scored by the RMSE against the published table (target <= 0.15). Search space: "
           f"`{args.space}`. The configs were not changed by the search.\n\n",
           "## Search space\n\n| parameter | bounds | written to | why |\n|---|---|---|---|\n"]  # fmt: skip
    for p in params:
        keys = "<br>".join(
            f"`{t.file}.yaml: {'.'.join(str(k) for k in t.key)}`"
            + (f" {t.offset:+g}" if t.offset else "")
            for t in p.targets
        )
        out.append(f"| {p.name} | {p.low:g}-{p.high:g} | {keys} | {p.why} |\n")
    ok = results[np.isfinite(results["rmse"])]
    out.append(
        f"\n## Result\n\n{s['n_points']} points, {s['n_evaluated']} with every published cell "
        f"run. Base configs (`{args.buck_config}`, `{args.ribcage_config}`"
        + (" with the `--set` changes" if args.set else "")
        + "): "
        + (
            f"**RMSE {current['rmse']:.3f}**.\n\n"
            if np.isfinite(current["rmse"])
            else f"not scored ({current['n_failed']} runs failed).\n\n"
        )
    )
    tol = cs.MONOTONIC_TOL
    out.append(
        f"{s['n_monotonic']} of the {s['n_evaluated']} have every PDOF row rising with delta-V "
        f"(no fall of more than {tol:g} from one delta-V to the next: `max_risk_drop`).\n\n"
    )
    for label, best in (
        ("Best point", s["best"]),
        ("Best point with rising rows", s["best_monotonic"]),
    ):
        if best is None:
            out.append(f"{label}: none.\n\n")
            continue
        out.append(
            f"{label}: **RMSE {best['rmse']:.3f}**, max_risk_drop {best['max_risk_drop']:.2f} "
            f"(point {best.name}: {_values(best, params)}).\n\n"
        )
        out.append(_cell_table(best) + "\n")
    for c in constraints:
        inside = ok[ok[c.parameter].between(c.low, c.high)]
        out.append(
            f"Inside `{c.name}` ({c.parameter} {c.low:g}-{c.high:g}; {c.why}): {len(inside)} points"
        )
        for label, best in (("best", s["constrained"][c.name]),
                            ("best with rising rows", s["constrained_monotonic"][c.name])):  # fmt: skip
            if best is not None:
                out.append(f"; {label} **RMSE {best['rmse']:.3f}** (point {best.name})")
        out.append(".\n")
    out.append("\nRank correlation (Spearman) of each parameter with the RMSE (negative: larger "
               "values fit better):\n\n| parameter | rho |\n|---|---|\n")  # fmt: skip
    for name, rho in s["spearman"].items():
        out.append(f"| {name} | {rho:+.2f} |\n")
    cols = ["rmse", "max_risk_drop", "n_failed"] + [p.name for p in params]
    out.append("\n## Ten best points\n\n| point | " + " | ".join(cols) + " |\n")
    out.append("|---" * (len(cols) + 1) + "|\n")
    for i, r in ok.sort_values("rmse").head(10).iterrows():
        out.append(f"| {i} | " + " | ".join(f"{r[c]:.3g}" for c in cols) + " |\n")
    failed = results[~np.isfinite(results["rmse"])]
    if len(failed):
        out.append(f"\n{len(failed)} points left a published cell without a result "
                   "(cage unstable or an error; kept in the CSV with their status).\n")  # fmt: skip
    return "".join(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=200, help="Latin-hypercube points")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=1, help="worker processes per DOE")
    parser.add_argument("--space", type=Path, default=SPACE)
    parser.add_argument("--out", type=Path, default=OUT, help="results CSV (resumed if present)")
    parser.add_argument("--doc", type=Path, default=DOC)
    parser.add_argument("--quick", action="store_true", help="2 x 2 sub-grid (smoke run)")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FILE:KEY=VALUE",
        help="change the base config, e.g. buck:belt.shoulder_points.1.link=abdomen (repeatable)",
    )
    parser.add_argument(
        "--door-offsets-mm",
        default="0",
        help="comma-separated lateral door-trim shifts; the DOE runs at each and the point is "
        "scored on the mean table (e.g. -2,-1,0,1,2)",
    )
    parser.add_argument(
        "--buck-config", type=Path, default=cal.BUCK_CONFIG, help="base buck config to vary"
    )
    parser.add_argument(
        "--ribcage-config", type=Path, default=cal.RIBCAGE_CONFIG, help="base rib-cage config"
    )
    args = parser.parse_args(argv)
    buck, cage = load_yaml(args.buck_config), load_yaml(args.ribcage_config)
    buck, cage = cs.set_values(buck, cage, args.set)
    params, constraints = cs.load_search_space(args.space, buck, cage)
    if args.quick:
        grid = mech.doe_grid((40.0, 60.0), (-15.0, -45.0))
    else:
        grid = mech.doe_grid()
    try:
        offsets = [float(v) for v in args.door_offsets_mm.split(",")]
    except ValueError:
        parser.error(
            f"--door-offsets-mm: not a comma-separated list of numbers: {args.door_offsets_mm!r}"
        )
    objective = make_objective(grid, max(1, args.jobs), offsets)
    current = objective(buck, cage)
    print(f"base configs: RMSE {current['rmse']:.3f}", flush=True)
    points = cs.design(params, args.points, args.seed)
    results = with_risk_drop(cs.run_search(params, points, objective, args.out, buck, cage))
    best = cs.summarise(results, params, constraints)["best"]
    if best is not None:
        print(f"best of {len(results)}: RMSE {best['rmse']:.3f} ({_values(best, params)})")
    if not args.quick:
        args.doc.write_text(document(results, params, constraints, current, args))
        print(f"wrote {args.doc}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
