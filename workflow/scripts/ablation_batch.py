"""Rule `ablation_batch`: one batch of one variant's sample table through the buck."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import ablation
from stochbuck.buck.run import PEAK_COLUMNS, run_batch
from stochbuck.buck.world import load_buck_config
from stochbuck.pulse import load_pulse_basis
from stochbuck.ribcage import RibCage

sm = snakemake
ablation.check_variant(sm.wildcards.variant)
table = pd.read_parquet(sm.input.samples)
samples = ablation.batch_rows(table, int(sm.wildcards.batch), sm.params.batch_size)
if samples.empty:
    # fewer ok complete runs than the requested subset: this batch has nothing to run
    peaks = pd.DataFrame(columns=PEAK_COLUMNS)
    print(f"{sm.wildcards.variant} batch {sm.wildcards.batch}: empty", file=sys.stderr)
else:
    config = load_buck_config(sm.input.buck)
    basis = load_pulse_basis(sm.input.basis)
    peaks = run_batch(samples, config, basis, rib_cage=RibCage.from_config(sm.input.ribcage))
peaks.to_parquet(sm.output.peaks, index=False)
for row in peaks.itertuples():
    print(f"sample {row.sample}: {row.status} ({row.runtime_s:.2f} s)", file=sys.stderr)
