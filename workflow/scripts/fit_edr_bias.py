"""Rule `fit_edr_bias`: thesis Table 6 (WinSMASH vs EDR dVx) and Figure 25 (PDOF vs angle)."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import field
from stochbuck.field import plots as field_plots

sm = snakemake
if not sm.input.cases:
    raise ValueError("field_data.edr_matched_file: not configured (a CSV of EDR-matched cases)")
source = str(sm.input.cases)
table = pd.read_csv(source)
bias = field.fit_winsmash_vs_edr(table, source)
rows = [
    {
        "term": term,
        "estimate": bias["coefficients"][term],
        "std_error": bias["standard_errors"][term],
    }
    for term in bias["coefficients"]
]
published = field.PUBLISHED["winsmash_vs_edr"]
out = pd.DataFrame(rows).assign(published=lambda d: d["term"].map(published))
out.to_csv(sm.output.table6, index=False)
angle = field.fit_pdof_vs_pulse_angle(table, source)
slope_published = field.PUBLISHED["pdof_vs_pulse_angle_slope"]
pd.DataFrame([angle]).assign(published_slope=slope_published).to_csv(sm.output.angle, index=False)
print(field_plots.plot_pdof_vs_pulse_angle(table, angle, sm.output.fig25), file=sys.stderr)
print(out.to_string(index=False), file=sys.stderr)
