"""Rule `weibull_fit`: fit the age-25 ultimate-strain Weibull, write it and thesis Figure 20."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

from stochbuck import risk
from stochbuck.risk.plots import plot_weibull_fit

sm = snakemake
fits = {method: risk.fit_weibull(risk.FORMAN_AGE25_POINTS, method) for method in risk.METHODS}
risk.write_weibull_fit(fits[sm.params.method], fits, sm.output.fit)
plot_weibull_fit(risk.FORMAN_AGE25_POINTS, list(fits.values()), sm.output.figure, age_years=30.0)
for method, fit in fits.items():
    print(f"{method}: shape {fit.shape:.4f} scale {fit.scale_strain:.6f} m/m", file=sys.stderr)
