"""Rule `design`: parameter catalogue -> results/design/samples.parquet and marginals figure."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

from stochbuck.config.catalogue import load_parameter_catalogue  # noqa: E402
from stochbuck.config.settings import population_age_marginal  # noqa: E402
from stochbuck.design import sample_design  # noqa: E402
from stochbuck.design.plots import plot_design_marginals  # noqa: E402

sm = snakemake  # noqa: F821
catalogue = load_parameter_catalogue(sm.input.parameters, list(sm.input.fitted))
# the same checked construction the Snakefile used when it loaded the config
age = population_age_marginal({"population_age": dict(sm.params.population_age)})
optimization = None if sm.params.lhs_optimization == "none" else sm.params.lhs_optimization
design = sample_design(catalogue, sm.params.n_samples, sm.params.seed, age, optimization)
design.to_parquet(sm.output.samples, index=False)
plot_design_marginals(design, {**catalogue, "age_years": age}, sm.output.marginals)
print(f"design: {len(design)} samples x {design.shape[1] - 1} columns", file=sys.stderr)
