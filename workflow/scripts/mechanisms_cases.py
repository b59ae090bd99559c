"""Rule `mechanisms_cases`: one mechanism-I and one mechanism-II run of the phase-5 DOE -> rib-
by-rib peak strains, all loads vs frontal loads only (Figures 35-36 analog), and TinyRenderer
snapshots at peak chest load."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import mechanisms as mech
from stochbuck import risk
from stochbuck.buck.world import load_buck_config
from stochbuck.config.catalogue import load_parameter_catalogue
from stochbuck.mechanisms import plots
from stochbuck.pulse import load_pulse_basis

sm = snakemake
peaks = pd.read_parquet(sm.input.peaks)
fit = risk.read_weibull_fit(sm.input.fit)
catalogue = load_parameter_catalogue(sm.input.parameters, list(sm.input.fitted))
config = load_buck_config(sm.input.buck)
basis = load_pulse_basis(sm.input.basis)
cases = mech.pick_cases(peaks, fit)

outputs = {
    "I": (sm.output.strains_i, sm.output.snapshot_i),
    "II": (sm.output.strains_ii, sm.output.snapshot_ii),
}
chosen, strain_rows = [], []
for label, (strain_path, snapshot_path) in outputs.items():
    case = cases[label]
    plots.plot_case_rib_strains(case, label, strain_path, fit)
    if case is None:
        message = plots.missing_case_message(label)
        plots.plot_message(snapshot_path, message, plots.MECHANISM_NAMES[label])
        print(f"mechanism {label}: {message}", file=sys.stderr)
        chosen.append({"mechanism": label, "found": False})
        continue
    t_s = mech.snapshot_case(case, catalogue, config, basis, snapshot_path)
    plots.label_snapshot(snapshot_path, case, label, t_s)
    chosen.append({"mechanism": label, "found": True, "sample": int(case["sample"]),
                   "delta_v_kmh": case["delta_v_kmh"], "pdof_deg": case["pdof_deg"],
                   "expected_nfr_age30": case["expected_nfr_age30"],
                   "side_share_ii": case["side_share_ii"],
                   "side_structure_force_kn": case["side_structure_force_kn"],
                   "peak_chest_load_ms": case["peak_chest_load_ms"]})  # fmt: skip
    for side, values in plots.case_rib_strains(case).items():
        for k, (e_all, e_front) in enumerate(zip(values["all"], values["frontal"]), start=1):
            strain_rows.append({"mechanism": label, "side": plots.SIDE_NAMES[side], "rib": k,
                                "strain_all_pct": e_all, "strain_frontal_pct": e_front})  # fmt: skip
    print(
        f"mechanism {label}: delta-V {case['delta_v_kmh']:g} km/h, PDOF {case['pdof_deg']:g} "
        f"deg, expected NFR {case['expected_nfr_age30']:.2f}, snapshot at "
        f"{'end' if t_s is None else f'{t_s * 1e3:.1f} ms'}",
        file=sys.stderr,
    )
pd.DataFrame(chosen).to_csv(sm.output.cases, index=False, float_format="%.4f")
strain_columns = ["mechanism", "side", "rib", "strain_all_pct", "strain_frontal_pct"]
pd.DataFrame(strain_rows, columns=strain_columns).to_csv(
    sm.output.strain_table, index=False, float_format="%.4f"
)
