"""Rule `simulate_batch`: one batch of design rows through the buck -> batch peaks table."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck.buck.run import run_batch
from stochbuck.buck.world import load_buck_config
from stochbuck.pulse import load_pulse_basis
from stochbuck.ribcage import RibCage

sm = snakemake
batch = int(sm.wildcards.batch)
size = sm.params.batch_size
samples = pd.read_parquet(sm.input.samples).iloc[batch * size : (batch + 1) * size]
config = load_buck_config(sm.input.buck)
basis = load_pulse_basis(sm.input.basis)
peaks = run_batch(samples, config, basis, rib_cage=RibCage.from_config(sm.input.ribcage))
peaks.to_parquet(sm.output.peaks, index=False)
for row in peaks.itertuples():
    print(f"sample {row.sample}: {row.status} ({row.runtime_s:.2f} s)", file=sys.stderr)
