"""Rule `bolt_figure`: thesis Figure 2 and its summary CSV."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

from stochbuck.design.bolt import bolt_monte_carlo  # noqa: E402
from stochbuck.design.plots import plot_bolt_monte_carlo  # noqa: E402

sm = snakemake  # noqa: F821
stress_mpa, summary = bolt_monte_carlo(**sm.params.bolt)
summary.to_csv(sm.output.summary, index=False)
plot_bolt_monte_carlo(stress_mpa, summary, sm.output.figure)
print(summary.to_string(index=False), file=sys.stderr)
