"""Phase-5 calibration check: the near-side oblique DOE at nominal parameters vs the thesis.

Run from the repo root:

    python workflow/scripts/calibrate_ribcage.py [--quick] [--jobs 2] [--no-write]

Runs the study.md Phase 5 design (delta-V 30-80 km/h x PDOF -15..-45 deg, the thesis' blank
cells left out) through the buck, the rib cage and the risk chain with every parameter at its
nominal value, prints the model's 30-year-old AIS3+ table next to the published one, the RMSE
over the published cells and where mechanism II starts, and writes docs/calibration.md (the
tables, the mechanism table, delta-V at 50 % risk, and the calibrated parameters with their
allowed ranges and the values found in config/buck.yaml and config/ribcage.yaml).

--quick runs a 2 x 2 sub-grid (fast smoke run; does not write the document unless --write).
The calibration itself (which values the configs hold) was done by hand with this script as the
objective; the parameter table below records what was tuned, in which range and why.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))

from stochbuck import mechanisms as mech  # noqa: E402
from stochbuck.buck import load_buck_config  # noqa: E402
from stochbuck.parameters import load_parameter_catalogue  # noqa: E402
from stochbuck.pulse import load_pulse_basis  # noqa: E402
from stochbuck.ribcage import RibCage  # noqa: E402
from stochbuck.settings import load_yaml  # noqa: E402

BUCK_CONFIG = Path("config/buck.yaml")
RIBCAGE_CONFIG = Path("config/ribcage.yaml")
PARAMETERS = Path("config/parameters.yaml")
DOC = Path("docs/calibration.md")
AGES = (30.0, 70.0)

# What was calibrated: (config file, key path, allowed range, unit, why this range). The values
# are read from the configs when the document is written, so the record cannot drift from them.
CALIBRATED = [
    (
        BUCK_CONFIG,
        ("buck_motion", "yaw_axis_mm"),
        "x 0-250 at y 0 (searched; was [-200, 0], the resting thorax; y -375 tried)",
        "mm from the H-point, [x, y]",
        "the buck turns around the occupant: on the driver's centreline, ahead of the H-point "
        "over the thighs and behind the steering hub (x 280 mm), so that nose-left yaw carries "
        "the airbag outboard with the occupant (study.md) and swings the door beside the chest "
        "into the occupant; on the vehicle centreline (y -375) the hub also moved rearward and "
        "removing yaw lowered the near-frontal risk, against the thesis",
    ),
    (
        BUCK_CONFIG,
        ("interior", "arm_rest", "protrusion_mm"),
        "50-100 (tried 60, 75, 80, 90, then searched; was 60, then 90)",
        "mm proud of the door trim",
        "production door arm rests stand ~5-10 cm proud of the trim; the gap sets the delta-V "
        "and PDOF at which the torso reaches the arm rest (mechanism II onset)",
    ),
    (
        BUCK_CONFIG,
        ("interior", "arm_rest", "z_range_mm"),
        "top 300-360, 80 mm tall (tried 200-280, 240-320, 250-330, 260-340, then searched)",
        "mm above the H-point",
        "spans the surrogate's lateral ribs 9-11 where the torso meets it (the thesis: arm-rest "
        "impacts bend ribs 9-11); with the penalty contact 200-280 met the abdomen below the "
        "cage and 240-320 / 250-330 loaded floating rib 12 until the cage failed (> 150 mm) at "
        "-45 deg; on the crushable pad, whose force holds at its plateau, every cell runs",
    ),
    (
        BUCK_CONFIG,
        ("interior", "arm_rest", "stiffness_kn_per_m"),
        "100-400 (searched; was 200 as a penalty contact)",
        "kN/m",
        "elastic rise of the arm-rest foam before its crush plateau (as a penalty contact: 60 "
        "let the trunk sink in, 100 and 200 gave the same RMSE)",
    ),
    (
        BUCK_CONFIG,
        ("interior", "door", "y_trim_mm"),
        "360-420 (searched; was 390)",
        "mm from the driver centreline",
        "W3/2 - W20 is 390 mm in a medium car and 350 mm in a medium SUV (Macey & Wardle); "
        "+-30 mm around 390 covers the car sizes",
    ),
    (
        BUCK_CONFIG,
        ("interior", "door", "crush"),
        "plateau 2-8 kN, stroke 15-60 mm (searched; was no crush, penalty contact)",
        "kN, mm, kN/m, kNs/m^2",
        "padded trim over the inner door panel: the foam holds its crush force until the stroke "
        "is used up, then the panel (buck/padding.py)",
    ),
    (
        BUCK_CONFIG,
        ("interior", "arm_rest", "crush"),
        "plateau 1-6 kN, stroke 10-60 mm, panel 300-2000 kN/m, damping 0-20 kNs/m^2 (searched)",
        "kN, mm, kN/m, kNs/m^2",
        "arm-rest foam over its substrate; the plateau acts per contact patch (abdomen, thorax)",
    ),
    (
        BUCK_CONFIG,
        ("interior", "arm_to_chest_share"),
        "0-1 (searched; was 0, then 0.438)",
        "-",
        "share of a door load on the upper arm that presses the arm onto the lateral chest "
        "(the rest goes through the shoulder); near 1 the arm is a spacer between trim and ribs",
    ),
    (
        BUCK_CONFIG,
        ("occupant", "joints", "lumbar", "range"),
        "axial twist (3rd value) 0.05-0.3 rad (tried 0.05, 0.1, 0.3, then searched; was 0.3, then 0.1)",
        "rad, [flexion, lateral bending, axial twist]",
        "passive axial range of L1-S1, ~2 deg per level (White & Panjabi); 0.3 rad let the "
        "thorax turn 75-90 deg inboard in a -15 deg crash, so the door met the back of the chest",
    ),
    (
        BUCK_CONFIG,
        ("occupant", "joints", "thoracic", "range"),
        "axial twist 0.05-0.3 rad (same value as the lumbar joint)",
        "rad",
        "the joint stands for the lower thoracic levels (~2 deg each); the upper thoracic twist "
        "lies inside the rigid thorax segment",
    ),
    (
        BUCK_CONFIG,
        ("occupant", "joints", "lumbar", "stiffness"),
        "axial 80-300 Nm/rad (tried 80, 300; was 80, thoracic 100)",
        "Nm/rad",
        "passive torsional stiffness inside the range (same value for the thoracic joint); a "
        "bounded random search over door/arm-rest crush pads, damping and arm-rest geometry "
        "(16 DOEs) found nothing better than this twist change alone",
    ),
]


def _get(cfg: dict, path: tuple[str, ...]):
    for key in path:
        cfg = cfg[key]
    return cfg


def _run_cells(args):
    """One worker: its share of the grid (own pybullet client, own cage)."""
    grid, buck_path, cage_path = args
    catalogue = load_parameter_catalogue(PARAMETERS)
    cfg = load_buck_config(buck_path)
    basis = load_pulse_basis(Path(cfg["pulse_basis_file"]))
    cage = RibCage.from_config(cage_path)
    peaks, _ = mech.run_doe(grid, catalogue, cfg, basis, cage, ages=AGES)
    return peaks


def run(
    grid: pd.DataFrame, jobs: int, buck_path=BUCK_CONFIG, cage_path=RIBCAGE_CONFIG
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Peaks and doe table for the grid; cells split over `jobs` processes (results identical
    to a serial run: every sample starts from the same settled state)."""
    grid = grid.reset_index(drop=True)
    parts = [grid.iloc[i::jobs] for i in range(jobs)] if jobs > 1 else [grid]
    if jobs > 1:
        with ProcessPoolExecutor(jobs) as pool:
            peaks_parts = list(pool.map(_run_cells, [(p, buck_path, cage_path) for p in parts]))
    else:
        peaks_parts = [_run_cells((grid, buck_path, cage_path))]
    peaks = pd.concat(peaks_parts, ignore_index=True)
    peaks = peaks.sort_values(["pdof_deg", "delta_v_kmh"], ascending=[False, True])
    peaks = peaks.reset_index(drop=True)
    peaks["sample"] = np.arange(len(peaks))
    from stochbuck import risk

    table = risk.risk_table(peaks, AGES, risk.fit_weibull())
    cells = peaks[["sample", "delta_v_kmh", "pdof_deg", "mechanism"]]
    doe = table.merge(cells, on="sample")[mech.DOE_COLUMNS]
    doe = doe.sort_values(["age_years", "pdof_deg", "delta_v_kmh"], ascending=[True, False, True])
    return peaks, doe.reset_index(drop=True)


def strain_table(peaks: pd.DataFrame) -> str:
    cols = ["delta_v_kmh", "pdof_deg", "mechanism", "side_share_ii", "side_structure_force_kn",
            "side_structure_contact_ms", "thorax_yaw_at_side_contact_deg", "chest_deflection_mm",
            "shoulder_belt_force_kn"]  # fmt: skip
    head = "| dV | PDOF | mech. | side share | side kN | side contact ms | thorax yaw there (deg) "
    head += "| defl. mm | belt kN | inboard 1-12 (%) | outboard 1-12 (%) |\n"
    head += "|---" * 11 + "|\n"
    lines = []
    for _, r in peaks.iterrows():
        cells = [f"{r[c]:g}" if isinstance(r[c], float) else str(r[c]) for c in cols[:3]]
        cells += [f"{r[c]:.2f}" for c in cols[3:4]] + [f"{r[c]:.1f}" for c in cols[4:]]
        for side in ("in", "out"):
            cells.append(" ".join(f"{100 * r[f'rib_strain_{side}_{k}']:.1f}" for k in range(1, 13)))
        lines.append("| " + " | ".join(cells) + " |")
    return head + "\n".join(lines) + "\n"


def document(peaks: pd.DataFrame, doe: pd.DataFrame) -> str:
    model = mech.layout_table(doe, "p_ais3", 30.0)
    published = mech.published_table()
    rmse = mech.rmse_vs_published(doe)
    diff = model - published
    dv50 = mech.dv50_by_pdof(doe, 30.0)
    onset = mech.mechanism_onset(doe)
    buck, cage = load_yaml(BUCK_CONFIG), load_yaml(RIBCAGE_CONFIG)
    out = ["# Phase-5 calibration: near-side oblique DOE vs the thesis\n\n",
           "Written by `python workflow/scripts/calibrate_ribcage.py` (do not edit by hand). "
           "Nominal parameters in every cell (`stochbuck.parameters.nominal_sample`), buck "
           "`config/buck.yaml`, rib cage `config/ribcage.yaml`, risk `stochbuck.risk` "
           "(Weibull MLE fit). Mechanism classification: `stochbuck.mechanisms` (side-structure "
           f"force >= {mech.SIDE_FORCE_THRESHOLD_KN:g} kN and a side-structure share of the "
           f"expected fractured ribs >= {mech.SHARE_SIGNIFICANT:.0%} for I+II, > "
           f"{1 - mech.SHARE_SIGNIFICANT:.0%} for II; the share comes from replaying the cage "
           "with belt + airbag + rim loads only).\n\n",
           "## AIS3+ risk, 30-year-old\n\n", "Model:\n\n", mech.markdown_table(model),
           "\nPublished (study.md, Iraeus 2015):\n\n", mech.markdown_table(published),
           "\nModel minus published:\n\n", mech.markdown_table(diff),
           f"\n**RMSE over the {len(mech.PUBLISHED_AIS3_AGE30)} published cells: {rmse:.3f}** "
           "(target <= 0.15).\n\n",
           "## AIS3+ risk, 70-year-old (model)\n\n", mech.markdown_table(
               mech.layout_table(doe, "p_ais3", 70.0)),
           "\n## Expected number of fractured ribs, 30-year-old (model)\n\n",
           mech.markdown_table(mech.layout_table(doe, "expected_nfr", 30.0)),
           "\n## Mechanism per cell\n\n", mech.markdown_table(mech.layout_table(doe, "mechanism")),
           "\nSide-structure share of the expected fractured ribs:\n\n",
           mech.markdown_table(peaks.pivot(index="pdof_deg", columns="delta_v_kmh",
                                           values="side_share_ii").sort_index(ascending=False)),
           "\nMechanism II (or I+II) from PDOF (smallest |PDOF| per delta-V among the cells with "
           f"at least {mech.ONSET_MIN_EXPECTED_NFR:g} expected fractured rib at age 30; published: "
           "between -25 and -35 deg, at smaller angles for higher delta-V):\n\n",
           "| dV (km/h) | " + " | ".join(f"{v:g}" for v in onset.index) + " |\n",
           "|---" * (len(onset) + 1) + "|\n",
           "| from PDOF | " + " | ".join("none in the cells run" if not np.isfinite(v) else f"{v:g}"
                                         for v in onset) + " |\n",
           "\nAs published (`mechanisms.onset_matches_published`): "
           f"**{'yes' if mech.onset_matches_published(onset) else 'no'}**.\n",
           "\n## Delta-V at 50 % AIS3+ risk, 30-year-old\n\n",
           "| PDOF | model (km/h) | published (km/h) |\n|---|---|---|\n"]  # fmt: skip
    for pdof, v in dv50.items():
        lo, hi = mech.PUBLISHED_DV50_KMH[pdof]
        lowest = model.loc[pdof].dropna()
        if np.isfinite(v):
            model_v = f"{v:.1f}"
        elif len(lowest) and lowest.iloc[0] >= 0.5:
            model_v = f"< {lowest.index[0]:g} ({lowest.iloc[0]:.2f} at {lowest.index[0]:g})"
        else:
            model_v = "not reached in the grid"
        out.append(f"| {pdof:g} | {model_v} | {lo:g}-{hi:g} |\n")
    out.append("\n## Calibrated parameters\n\n| parameter | allowed range | final value | why |\n"
               "|---|---|---|---|\n")  # fmt: skip
    for path, keys, rng, unit, why in CALIBRATED:
        value = _get(buck if path == BUCK_CONFIG else cage, keys)
        if isinstance(value, dict):  # a block such as `crush`: key value, ...
            value = ", ".join(f"{k} {v}" for k, v in value.items())
        out.append(f"| `{path.name}: {'.'.join(keys)}` ({unit}) | {rng} | {value} | {why} |\n")
    for name, spec in cage["free_parameters"].items():
        lo, hi = spec["bounds"]
        out.append(f"| `ribcage.yaml: free_parameters.{name}` | {lo}-{hi} | {spec['nominal']} | "
                   "rib cage free parameter (docs/ribcage.md) |\n")  # fmt: skip
    out.append("\n## Per-run strains and loads\n\n" + strain_table(peaks))
    out.append(NOTES)
    return "".join(out)


NOTES = """
## The calibration (yaw axis ahead of the H-point, pad footprints on the cage)

Two changes to the model came before this calibration; with both, every point of the last three
searches runs every cell (no unstable cage), and mechanism II starts at a smaller angle for higher
delta-V.

* Pad footprints on the cage (`ribcage.loads.FULL_FOOTPRINT_COVERAGE`, docs/ribcage.md): a door
  or arm-rest load whose footprint reaches past the cage's edge loads the ribs only with the
  part of it on the skin; the rest goes to the thorax directly (the abdomen). Before, the whole
  force went onto the few edge nodes the footprint found. With the previous calibration's configs
  this alone moves the RMSE from 0.146 to 0.349 (-35 deg / 40 km/h 0.56 -> 0.02, -45 deg / 50
  km/h 1.00 -> 0.36): its mechanism II came from loads concentrated on the cage's edges (the
  upper arm at the shoulder onto ribs 2-3, the arm rest onto the tip of floating rib 12). With
  the present configs and the old spreading, 2 of the 20 runs (-45 deg at 50 and 60 km/h) end with the
  tip of outboard rib 12 past the 150 mm failure limit, and the -35 and -45 deg rows saturate at
  1.00 from 30 km/h.
* The yaw axis (`buck_motion.yaw_axis_mm`, docs/buck.md): on the driver's centreline ahead of the
  H-point (over the seated occupant's thighs, behind the steering hub) instead of at the resting
  thorax [-200, 0]. A nose-left yaw then swings the driver's door into the occupant, more at
  higher delta-V (the yaw rate is the yaw factor x delta-V(t)). With the present configs and the
  axis back at [-200, 0]: RMSE 0.211, the -25 deg row 0.25 / 0.52 / 0.82 at 60-80 km/h
  (0.54 / 0.78 / 0.94 with the axis ahead) and the onset not as published (-35 deg at 50-70 km/h
  between -25 deg at 40 and 80 km/h).
* An axis on the vehicle centreline (y -375 mm, where the centre of gravity sits) was searched
  first (config/calibration_search_coverage.yaml: 120 points, seed 31, best 0.187;
  config/calibration_search_coverage_local.yaml: 60 points, seed 32, best 0.131;
  config/calibration_search_coverage_fine.yaml: 40 points, seed 33, scored over door shifts of
  -2 / 0 / +2 mm, best 0.121; every one with `--set buck:buck_motion.yaw_axis_mm.1=-375`). It was
  dropped because it also moves the hub rearward by ~0.375 m x yaw: in the `ablation` target
  removing yaw then lowered the expected number of fractured ribs by 8.1 % [4.8, 11.7] at PDOF
  -10..10 deg (-0.8 % over all 200 samples), where the thesis found removing yaw raises rib risk.
  The same pads with the axis on the driver's centreline gave +3.3 % [0.7, 5.8] there.
* Search of the driver-centreline axis (config/calibration_search_driver_axis.yaml,
  docs/calibration_search_driver_axis.md: +-8 % of each screening range around the fine
  search's point 7, 50 points, seed 34, one door placement): all 50 run every cell, 41 with the
  onset as published, best 0.143 (point 7), median 0.204; the arm rest's top has rho +0.68 with
  the RMSE.
* The configs hold point 7 at 4 significant digits: yaw axis [91.13, 0] mm, door trim 371.4 mm
  with 6.92 kN foam over 19.1 mm, arm rest 57.2 mm proud at 247.8-327.8 mm with 4.80 kN foam over
  21.1 mm, pad damping 10.54 kNs/m^2, arm-to-chest share 0.981, cortical thickness x1.022 (near
  the nominal cortex again). RMSE 0.141; with the door trim moved by -2 / -1 / 0 / +1 / +2 mm
  0.156 / 0.159 / 0.141 / 0.139 / 0.149, and the mean of those five tables 0.139.
* Onset (cells with at least one expected fractured rib, age 30; `mechanisms.mechanism_onset`):
  -35 deg at 30 km/h, -25 deg from 40 km/h up. The -25 deg / 30 km/h cell counts as I+II but
  carries 0.36 expected fractured ribs (risk 0.00) and is left out of the onset. At -25 deg
  mechanism II is the upper arm pressed between the door and the chest: its door force is 2.9 /
  8.6 / 6.2 / 6.8 / 9.7 / 12.5 kN at 30-80 km/h, so the 19 mm door foam bottoms at 40 km/h but
  not at 50-60 (side share 0.79 at 40 km/h, 0.35-0.39 at 50-80).
* Where the strain goes: the peak outboard strain is on ribs 2-3 in most cells (the arm beside
  the upper chest for mechanism II, the belt for mechanism I). The arm rest now bends ribs 9-11:
  3.5 / 5.1 / 6.0 % at -45 deg / 40 / 50 / 60 km/h and 0.9-1.5 % at -35 deg from 50 km/h (the
  previous calibration: at most 1.6 %); floating rib 12 reaches 2.4-7.3 % at -35 and -45 deg from
  50 km/h.
* Left: -25 deg / 40 km/h is 0.17 against 0.00 (the arm bottoming the door foam, above); -35 deg
  / 40 km/h 0.19 against 0.59 and -45 deg / 40 km/h 0.97 against 0.70, so at -35 deg the jump
  comes 10 km/h late; -15 deg / 70 km/h 0.45 against 0.68 and -25 deg / 70 km/h 0.78 against
  0.95. Delta-V at 50 % risk: 70.9 / 58.8 / 45.0 / 34.5 km/h at -15 / -25 / -35 / -45 deg
  against the published 62-65 (-15, -25) and 37-38 (-35, -45).
* Cost in the phase-4 validation (`snakemake -c2 validate`, default config, field data from the
  shared NASS/CDS copy): simulated AIS3+ dV50 on WinSMASH delta-V 57.7 km/h at age 30
  and 43.1 at age 70 (previous calibration 56.0 / 42.1; field MAIS3+ 62.8 / 53.2, corrected for
  50 % under-reporting 53.7 / 44.4); 2 of 1000 runs flagged (1 deep penetration, 1 unstable
  cage; was 9 with 7 unstable); full-regression PDOF coefficient -0.080 per deg (was -0.087).
  `snakemake -c2 ablation`: removing yaw raises the expected number of fractured ribs by 3.3 %
  [1.4, 5.3] over the 200 samples (3.8 % [0.8, 6.3] at PDOF -10..10 deg), as the thesis found;
  a constant pulse angle +1.1 %, no IP intrusion 0.0 %.

## Previous calibration (crushable side structure, axis at the resting thorax, RMSE 0.146)

The numbers in this section are from that model (before the two changes above).

* Physics: the door trim and the arm rest are crushable foam pads (`buck/padding.py`,
  `interior.<part>.crush` in config/buck.yaml): the elastic rise up to the crush plateau, the
  plateau over the stroke, then the inner panel; unloading along a steep line (permanent set);
  Hunt-Crossley damping (zero at first touch) and regularised Coulomb friction at
  `door_friction`. They act on the pelvis, abdomen, thorax and upper arms with explicit forces;
  the plateau acts per contact patch. Why: pybullet's penalty contact gives k x + c v, so its
  force at first touch is the damping times the approach speed (5.1 kN at 0.5 mm on the thorax
  in the -45 deg / 30 km/h run, 2 kNs/m) and then rises with crush: the side force at -45 deg was
  12.7 / 10.6 / 20.3 / 23.2 kN at 30-60 km/h, and lowering the damping to 0.2 kNs/m left it at
  11-19 kN (the energy comes back through the stiffness). On the calibrated crush pads it is
  6.6 / 7.6 / 10.6 / 12.0 kN, rising with delta-V as the foam bottoms (-35 deg: 4.9-9.4 kN).
* `interior.arm_to_chest_share`: the upper arm meets the door before the trunk does (a 5.8-8 kN
  arm-door contact at -45 deg that the penalty model sent only through the shoulder joint); a
  share of it now loads the lateral chest beside the arm (outboard ribs 2-4; replayed on the
  cage like the trunk's own side contact). At -45 deg / 40 km/h with 3 kN pads, share 1 vs 0:
  outboard rib 2-3 strain 0.11 -> 2.78 % and 0.05 -> 2.59 %, ribs 9-11 within 3 %, first side
  contact at 48.8 instead of 61.2 ms.
* Search (config/calibration_search.yaml, docs/calibration_search.md: 80 points, seed 12): 60 of
  80 run every cell, 43 with rising rows; one point below 0.2, point 14 at 0.137 (rising rows),
  the next 0.262. Its values (4 significant digits) are the configs' above: door trim 372.3 mm,
  door foam 5.23 kN over 22.1 mm, arm rest 54.5 mm proud at 232.6-312.6 mm, 350.6 kN/m up to
  2.84 kN over 35.9 mm, panels 1764 kN/m, damping 7.49 kNs/m^2, arm-to-chest share 0.438, spine
  twist range 0.0742 rad, cortical thickness x0.915. Rounding to 4 digits moves the RMSE to
  0.146: cells on a steep part of the risk curve move with small changes.
* How robust: the configured point with the door trim moved by -2 / -1 / 0 / +1 / +2 mm gives
  RMSE 0.149 / 0.140 / 0.146 / 0.166 / 0.185 (mean 0.157); the mean of those five tables is at
  0.144. A local search (config/calibration_search_local.yaml, docs/calibration_search_local.md,
  +-10 % of each range around point 14, 40 points scored on the mean table over -2 / 0 / +2 mm)
  found nothing better (best 0.146, rows not all rising; the configs score 0.145 there). Around
  point 14 without the shift averaging (40 points, seed 13) the RMSE spread from 0.167 to 0.31
  (median 0.25); with cortical thickness held at 0.95-1.05 and the door stroke at 18-40 mm (40
  points, seed 14) the best was 0.183. The cells that move most are the threshold cells: -45
  deg / 30 km/h (0.14-1.00 over that neighbourhood) and -35 deg / 40 km/h (0.03-0.89).
* Cost of the thinner cortex (x0.915, i.e. 1.28 mm on the 1.4 mm mean, inside the 0.9-2.6 mm
  population range): `snakemake -c2 validate` on the default config (fresh clone) gives a
  simulated AIS3+ dV50 on WinSMASH delta-V of 56.0 km/h at age 30 and 42.1 at age 70 (the
  penalty-contact model: 59.6 / 45.8; field MAIS3+ 62.8 / 53.2), 9 flagged runs of 1000 (was
  12: 7 with the cage unstable, 2 deep penetrations) and a full-regression PDOF coefficient of
  -0.087 per deg (was -0.081).
* Left: the -25 deg row stays low at 70-80 km/h (0.49 and 0.77 against 0.95 and 0.99):
  the chest still meets the arm rest with its posterolateral side there, so mechanism II does
  not take over at -25 deg for the highest delta-V as published (the onset is -35 deg from 40
  km/h up; -25 deg / 30 km/h counts as I+II at a risk of 0.01, where the side structure's share
  of a tiny expected number of fractures passes 25 %). The -15 deg row is low at 70 km/h (0.46
  against 0.68) and the -15 and -25 deg dV50 are ~70 km/h against the published 62-65.
* Where the strain goes: mechanism II acts mainly through the upper arm pressed onto outboard
  ribs 2-4 (ribs 2 / 3 at 4.4 / 6.9 % at -45 deg / 30 km/h: the door waist line's route to the
  chest) and, from 50 km/h at -35 and -45 deg, through the arm rest on floating rib 12 (5.7-9.8
  %), not on ribs 9-11 (at most 1.6 %) as the thesis reports for arm-rest impacts: the
  calibrated rest (232.6-312.6 mm) sits below the ribs 9-11 band that the penalty model's rest
  (260-340 mm) met. Holding the rest's top at 330-360 mm (60 points, seed 17, the side-structure
  parameters over their global ranges, the rest local): 39 run every cell, best 0.161 (top 345
  mm), and its peak outboard strain is again on ribs 2-3 (7.1-10.0 % at -45 deg), from an
  arm-to-chest share of 0.67.
* Why not both: a shorter door stroke makes the trunk bottom the door trim at -25 deg / 80 km/h
  (mechanism II there, -25 deg row up to 0.89 / 0.97 at 70 / 80 km/h) but also at -45 deg / 30
  km/h. A local search with the door stroke at 15-22 mm and its plateau at 4.5-6.5 kN
  (config/calibration_search_local.yaml with those two bounds, 40 points, seed 16, no door
  shifts): 32 points run every cell, 10 of them put mechanism II at -25 deg / 80 km/h, and all
  10 have -45 deg / 30 km/h at 0.69-1.00 (published 0.01); their best RMSE is 0.19, the best
  overall 0.176.

## Earlier experiments (penalty-contact side structure)

## Physics changed for this calibration

* `buck/run.py` records the torso's side-structure contact per part (door, arm rest), each with
  its own centre of pressure; one door-plus-arm-rest centre of pressure put the load between the
  parts, where neither touches the chest.
* `ribcage/replay.py` spreads side-structure forces as pad footprints along their line of action
  (`ribcage.loads.PointLoads(footprint=True)`): the buck's contact point lies on its rigid trunk
  ellipsoids (often the abdomen link), not on the cage's skin, and a 60 mm sphere around it
  missed the ribs the pad presses on. `replay_history(..., sources=...)` replays a subset of the
  sources (used for the mechanism attribution).
* `buck/run.py` records the steering-rim contact as a line load (five points 200 mm along the
  rim's lateral axis) instead of one point: the -15 deg / 80 km/h run put ~10 kN of rim load on
  one 60 mm patch and failed with the cage unstable (> 150 mm node displacement).
* The spine's axial twist (lumbar and thoracic joints, table above): the thorax had turned 75-90
  deg inboard by the time a -15 deg run reached the door and 33-59 deg at -25 deg; now 22-33 deg
  at -25 deg and 14-21 deg at -35 deg.
* Not calibration, but it moves the table: the crash force now stays fixed in the ground frame
  while the vehicle yaws (docs/buck.md), so the vehicle-frame pulse angle turns towards frontal
  by the yaw angle; the buck steps at 0.2 ms (converged against 0.1 ms).
* The rib cage's free parameters were not changed: the errors below come from where and when
  the side structure loads the chest, not from the cage's stiffness, and the frontal row
  (-15 deg) already sits close to the published values.
* Tried and dropped: crushable door trim and arm rest (a pad on a prismatic joint with a
  force-capped motor, crush 2-8 kN over 20-60 mm, then bottoming out), with door damping 0.5-2
  kNs/m and the arm-rest geometry in its ranges, in a bounded random search of 16 DOEs: best
  RMSE 0.32; the -45 deg / 30 km/h cell stayed at 0.77-0.93 while the -35 deg row dropped.
* Bounded search (`workflow/scripts/calibration_search.py`, docs/calibration_search.md): a
  seeded Latin hypercube over the physical bounds of the door and arm-rest pads (stiffness,
  damping, protrusion, height), the door trim's lateral position, the D-ring height, the spine's
  axial twist and the rib cage's free parameters (200 points, seed 1; 134 with every cell run,
  123 of them with rows rising with delta-V) did not find a better defensible point than the
  configs' 0.283. All 7 points below it need a thinner cortex (cortical_thickness_scale 0.73-
  0.83; best 0.241 at 0.73), which raises risk in every crash, while the phase-4 validation
  already has the simulated AIS3+ dV50 below the field's; with cortical thickness >= 0.9 the
  best is 0.302. Cortical thickness has the strongest rank correlation with the RMSE (+0.62).
* Lower shoulder-belt routing point on the abdomen link (same place at rest, thorax frame
  [90, -95, -80] mm -> abdomen frame [88.5, -95, 153] mm; `belt.shoulder_points` now accepts
  link `abdomen`): in a PDOF 0 / 60 km/h crash the chest no longer turns inboard (thorax yaw at
  80 ms -21.8 -> -1.1 deg; the pelvis still turns about -20 deg, a separate cause). With the
  configs' other values the -25 deg row rises where it should (0.61 / 0.89 / 1.00 at 60-80
  km/h) but -15 deg / 40 km/h goes to 0.30 (published 0.00) and 8 of 20 runs end with the cage
  unstable under the arm-rest load, which now lands ~25 mm higher on the chest. A search of 120
  points over the same space (arm-rest top 280-360 mm, cortical thickness 0.85-1.2, seed 2): 76
  points with at least one failed run; best 0.211 with non-monotonic rows (-25 deg: 0.42, 0.44,
  0.56, 0.55 at 40-70 km/h). A local search (60 points, +-10 % of each range around that
  point, seed 3): 35 with failed runs; best 0.168, again non-monotonic (-35 deg: 0.90, 0.66 at
  40-50 km/h); the best with rows falling by no more than 0.05 is 0.189 (-15: -, 0.22, 0.35,
  0.30, 0.87, 1.00; -25: 0.01, 0.36, 0.61, 0.78, 0.81, 0.93; -35: 0.12, 0.56, 0.84, 0.84,
  0.95; -45: 0.03, 0.79, 0.79, 0.99) at door trim 400 mm, D-ring 662 mm, arm rest 83 mm proud
  at 230-310 mm, 121 kN/m, 0.85 kNs/m, door 150 kN/m, 1.5 kNs/m, twist range 0.141 rad at
  212 Nm/rad, cortical x1.03, intercostal x2.54, cartilage x0.88, costovertebral x0.64; on 60
  LHS population samples (seed 2015) it leaves 2 runs (3.3 %) with the cage unstable. Not
  taken: the neighbourhood of that point fails in more than half the DOEs (the cage is not
  robust to where the arm rest lands), its frontal row is too high at 40-50 km/h, where most
  field crashes lie, and the rib-cage free parameters it needs have not been checked against
  the PMHS cases of docs/ribcage.md. Reproduce: set `belt.shoulder_points[1]` to `{link:
  abdomen, point_mm: [88.5, -95.0, 153.0]}` in a copy of config/buck.yaml and run
  `calibration_search.py --buck-config <copy> --space <space> --out <csv> --doc <md>`.
* Where the cage fails in that model: every failed DOE run of the abdomen-point variant (8 of
  20 with the configs' other values, -35 and -45 deg, 6-20 kN side load) ends at the anterior
  tip of outboard rib 11, a floating rib. At -35 deg / 50 km/h the side structure alone moves
  that tip 72 mm (the cage stays stable); with belt, airbag and rim loads on top it goes 132 mm
  inboard and 66 mm up, past the body's midline. The cage's only resistance there is the linear
  abdominal support (2e5 N/m^3 per tributary area, ~0.1 N/mm per node), so nothing stands for
  the incompressible liver, stomach and spleen that a real costal arch bottoms out on.
  `ribcage.yaml: soft_tissue.abdominal_bottoming_*` adds that as a one-sided support beyond an
  inward depth (off in the default model). With the abdomen-point variant, onset 40 mm: 5e6
  N/m^3 leaves 7 of the 8 failures; 2e7 N/m^3 leaves 1 (-45 deg / 60 km/h, 19.8 kN), but the
  -35 and -45 deg rows then saturate (0.82 at -45 deg / 30 km/h, 1.00 from 40 km/h; -35 deg:
  0.35, 0.79, 0.97, 1.00): the rib-11 tip now bends against the support instead of escaping,
  and the force-controlled side load is still far too high at low delta-V.

## Where the penalty-contact model stood (RMSE 0.283)

* -15 deg (mechanism I, belt + airbag) follows the published row within about 0.15.
* -35 and -45 deg: mechanism II (arm rest on the lower outboard ribs 9-11) gives the jump in
  risk between -25 and -35 deg. The onset with delta-V is too gradual at -35 deg (-0.29 at
  40 km/h) and far too early at -45 deg: at 30 km/h the torso meets the arm rest at ~5 m/s with
  8-12 kN and the model gives 0.85 against the published 0.01, the largest single error. The
  one-way replay is force controlled, so the whole rigid-trunk contact force goes into the cage,
  where the arm, the flesh and the pelvis of a real occupant would share it.
* -25 deg is the largest block of error (-0.27, -0.64, -0.34 at 60-80 km/h): mechanism II
  should take over there at high delta-V. With the stiffer twist it now does at 80 km/h (I+II),
  so the onset moves to a smaller angle for the highest delta-V as published, but too weakly:
  the torso still meets the arm rest with its posterolateral side (thorax heading -22 to -33
  deg), where the ribs hardly strain. The cause is the belt, not a parameter: even in a pure
  frontal (PDOF 0, 60 km/h) the pelvis turns -34 deg and the chest -24 deg to face inboard,
  because the lower shoulder-belt routing point (inboard lower ribs) takes 4-6.6 kN towards the
  buckle while the clavicle point takes 1-3 kN, a net inboard twisting moment of ~190 Nm on the
  chest; a belted driver's chest turns the other way (the inboard shoulder comes forward).
  Extra routing points (mid-sternum; top of the shoulder) and a lower inboard point left it
  (RMSE 0.32, 0.30, NaN with failed runs); so did stiffer hips, no seat friction, no grip, no
  airbag and no belt friction.
* Other bounded changes tried on this model (one DOE each): arm-rest protrusion 60 / 75 / 82 mm
  (RMSE 0.39 / 0.39 / 0.35: -45 deg / 30 km/h falls to 0.03-0.71 but the -35 deg row collapses);
  seat-cushion side bolsters (0.43); intercostal stiffness x4 (0.32); cortical thickness x0.8
  (0.255, but the frontal row rises to 0.49 at -15 deg / 60 km/h against 0.28 published, so it
  was not taken).
* A third thorax routing point on the mid-sternum (clavicle, sternum, lower inboard ribs) gives
  PMHS-like mid-sternal deflection (40-53 mm over the DOE instead of 4-14 mm) with every run ok,
  but RMSE 0.319 and a non-monotonic -25 deg row (0.13, 0.04, 0.85 at 60-80 km/h); with
  cortical thickness x0.9 / x0.8 on top the -15 deg / 80 km/h cage fails. Not taken.
* Belt routing with its lower end on the pelvis (four chest points from the clavicle to the
  lower inboard ribs on the thorax surface, then one at the inboard hip): the twist is gone
  (thorax heading -3 to +4 deg at side contact), but the frontal row drops (0.01 at -15 deg /
  60 km/h: the lower-rib routing point no longer concentrates the belt load there) and 10-12 of
  the oblique runs end with the cage unstable (node displacement 150-160 mm) under the
  force-controlled side loads. Softer, less damped side contacts (40 kN/m, 0.4 kNs/m: the pad in
  series with the chest) bring -45 deg / 30 km/h to 0.03 but take the -35 deg row to 0.01-0.25.
  So the belt routing, the chest's share of the side load and the cage's lateral limit have to
  be redesigned together; no combination was taken. Worth keeping for that redesign: with the
  belt spread over four chest points the mid-sternal deflection under the belt becomes PMHS-like
  (25 mm from the belt alone, 34 mm with the airbag, -35 deg / 50 km/h) instead of the current
  ~7 mm, and the runs that fail do so only under belt + airbag + side loads together (each
  source alone replays fine). A grid over cortical thickness 0.7-1.0 x side stiffness 40-150
  kN/m x damping 0.5-2 kNs/m left 4-12 of 20 runs failed in every combination.
* Belt on the abdomen with the abdominal bottoming on, and softer side pads allowed
  (docs/calibration_search_abdomen.md, 120 points, seed 4, command in
  config/calibration_search_abdomen.yaml): 101 points run every cell (the bottoming removes
  most cage failures) and 47 have rising rows. Best 0.156 with rising rows (point 39: -15 deg
  0.15, 0.17, 0.32, 0.57, 0.94; -25: 0.03, 0.07, 0.24, 0.48, 0.81, 0.99; -35: 0.03, 0.24,
  0.88, 0.90, 1.00; -45: 0.44, 1.00, 1.00, 1.00), but its rib cage (intercostal x3.33,
  cartilage x0.25 at the edge of its range, cortical x0.93) fails two of the rib-cage tests:
  mechanism I's pattern under a static shoulder belt + airbag (inboard ribs 3-6 no longer above
  the lower ribs) and the replay-vs-static check. The best whose cage passes every rib-cage test
  is 0.185 (point 119: intercostal x0.99, cartilage x0.75, cortical x1.11, costovertebral
  x1.12; door trim 387 mm, D-ring 608 mm, arm rest 96 mm proud at 238-318 mm, 94 kN/m, 1.78
  kNs/m, door 107 kN/m, 1.38 kNs/m, twist 0.135 rad at 277 Nm/rad, bottoming 3.5e7 N/m^3 past
  33 mm): -15 deg 0.31, 0.32, 0.46, 0.89, 0.96; -25: 0.07, 0.27, 0.41, 0.72, 0.75, 0.92; -35:
  0.16, 0.57, 0.90, 0.99, 1.00; -45: 0.35, 0.83, 0.99, 1.00. Not taken in this change: its
  frontal row is too high at 40-50 km/h (0.31 against 0.00 published), where most field
  crashes lie. `snakemake -c2 validate` on the default config with point 119's values (in a
  scratch clone) confirms it: no flagged run (12 of 1000 now), but the simulated AIS3+ dV50 on
  WinSMASH delta-V falls from 59.6 to 47.9 km/h at age 30 and from 45.8 to 29.9 at age 70
  (field MAIS3+: 62.8 / 53.2), and the full-regression PDOF coefficient from -0.081 to -0.018
  per deg. So the oblique rows improve at the cost of the population result; the frontal
  response needs fixing in the same model before it can be taken.
* Suggested next steps, in this order: take the lower shoulder-belt point onto the abdomen
  (it removes the chest's inboard twist, above); make the cage robust to where the arm rest
  lands, by replaying door and arm rest as displacement-controlled contacts
  (`ribcage.loads.SidePlane` / `ArmRest` placed from the buck geometry) instead of recorded
  rigid-trunk forces (a rigid trunk on a 200 kN/m pad gives 8-12 kN at 4-5 m/s, a real chest
  ~5 kN), so the cage shares the side load with the rest of the body, with the costal arch's
  abdominal bottoming switched on; check the rib-cage free
  parameters against the PMHS cases; then rerun calibration_search.py on that model.
"""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="2 x 2 sub-grid, no document")
    parser.add_argument("--write", action="store_true", help="write the document with --quick")
    parser.add_argument("--no-write", action="store_true", help="do not write the document")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes (cores)")
    parser.add_argument(
        "--buck-config", type=Path, default=BUCK_CONFIG, help="trial buck config (no document)"
    )
    parser.add_argument(
        "--ribcage-config", type=Path, default=RIBCAGE_CONFIG, help="trial cage config (no doc)"
    )
    args = parser.parse_args(argv)
    if args.quick:
        grid = mech.doe_grid((40.0, 60.0), (-15.0, -45.0))
    else:
        grid = mech.doe_grid()
    peaks, doe = run(grid, max(1, args.jobs), args.buck_config, args.ribcage_config)
    trial = args.buck_config != BUCK_CONFIG or args.ribcage_config != RIBCAGE_CONFIG
    model = mech.layout_table(doe, "p_ais3", 30.0)
    pd.set_option("display.width", 120)
    print("model AIS3+ (age 30):\n", model.round(2).to_string())
    print("published:\n", mech.published_table().to_string())
    print("mechanism:\n", mech.layout_table(doe, "mechanism").to_string())
    print("dV50 (age 30):\n", mech.dv50_by_pdof(doe, 30.0).round(1).to_string())
    onset = mech.mechanism_onset(doe)
    print("mechanism II from PDOF:\n", onset.to_string())
    print(
        "onset as published (-25..-35 deg, smaller angle at higher delta-V):",
        mech.onset_matches_published(onset),
    )
    if not args.quick:
        print(f"RMSE over the published cells: {mech.rmse_vs_published(doe):.3f}")
    if (not args.quick or args.write) and not args.no_write and not trial:
        DOC.write_text(document(peaks, doe))
        print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
