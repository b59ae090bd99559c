"""Rule `full_regression`: AIS3+ on every sampled parameter (Table 16 form) and Figure 40."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

from stochbuck import validation
from stochbuck.validation.plots import plot_practical_significance

sm = snakemake
risk = pd.read_parquet(sm.input.risk)
samples = pd.read_parquet(sm.input.samples)
regression = validation.full_regression(risk, samples, outcome="ais3")
regression.table.to_csv(sm.output.table, index=False)
meta = {
    "status": regression.status,
    "outcome_label": regression.outcome_label,
    "rows": regression.rows,
    "n_samples": int(regression.n_samples),
    "term_status": {str(k): str(v) for k, v in regression.term_status.items()},
}
with open(sm.output.meta, "w") as handle:
    yaml.safe_dump(meta, handle, sort_keys=False)
print(plot_practical_significance(regression, sm.output.fig40), file=sys.stderr)
print(regression.table.to_string(index=False), file=sys.stderr)
