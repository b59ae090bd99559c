"""Rule `fit_yaw_scale`: yaw-rate and delta-V histories -> fitted yaw factor distribution."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

from stochbuck.pulse import yaw_fit
from stochbuck.pulse.plots import plot_yaw_scale_fit

sm = snakemake
histories = yaw_fit.read_yaw_histories(sm.input.histories)
factors = yaw_fit.per_test_factors(histories)
entry = yaw_fit.yaw_scale_entry(factors, sm.input.histories)
yaw_fit.write_fitted_yaw(entry, sm.output.fitted)
factors.rename_axis("test_id").reset_index().to_csv(sm.output.factors, index=False)
plot_yaw_scale_fit(histories, factors, sm.output.figure)
print(f"yaw_scale: mu {entry['mu']:.5f}, sigma {entry['sigma']:.5f}", file=sys.stderr)
