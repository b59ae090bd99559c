"""Scale-out through an executor plugin: the tiny config on snakemake-executor-plugin-cluster-generic
with profiles/cluster-generic, whose submit command starts every job as a separate background
process (as a cluster would), gives the same numbers as the local run."""

from __future__ import annotations

import re

import pandas as pd
import pytest
from conftest import REPO, make_workdir, run_snakemake

pytestmark = pytest.mark.slow

PROFILE = REPO / "profiles" / "cluster-generic"
# the design, every simulation batch, the risk table
TARGET = "results/risk/risk.parquet"
BATCHES = ("0000", "0001", "0002")


def test_cluster_generic_matches_local_run(finished_workdir, tmp_path):
    workdir = make_workdir(tmp_path / "cluster")
    # the profile bundles 4 simulation batches per submission; 2 here, so the tiny config's 3
    # batches run as one group job of 2 batches and one of 1
    result = run_snakemake(
        workdir, "--profile", str(PROFILE), TARGET, "--group-components", "simulation=2"
    )
    log = result.stdout + result.stderr
    # every job was submitted, none ran in this process
    submitted = re.findall(r"Submitted (group job|job) \S+ with external jobid '(\d+)'", log)
    assert sorted(kind for kind, _ in submitted) == ["group job"] * 2 + ["job"] * 4, log
    assert set(re.findall(r"^rule (\w+):", log, re.MULTILINE)) == {
        "sample_design",
        "weibull_fit",
        "gather_peaks",
        "risk",
    }
    assert not re.search(r"^localrule ", log, re.MULTILINE), "a job ran in the main process"
    # each job id is a process of its own, which ran to completion with exit status 0
    jobids = [jobid for _, jobid in submitted]
    assert len(set(jobids)) == len(jobids)
    jobdir = workdir / ".snakemake" / "local-cluster"
    assert sorted(path.stem for path in jobdir.glob("*.rc")) == sorted(jobids)
    assert all((jobdir / f"{jobid}.rc").read_text().strip() == "0" for jobid in jobids)

    # the same numbers as the local run: the design and the risk table byte for byte, every
    # simulated column but the wall time
    for path in ("results/design/samples.parquet", TARGET):
        assert (workdir / path).read_bytes() == (finished_workdir / path).read_bytes(), path
    for path in [f"results/simulation/batch_{batch}.parquet" for batch in BATCHES] + [
        "results/simulation/peaks.parquet"
    ]:
        cluster = pd.read_parquet(workdir / path).drop(columns="runtime_s")
        local = pd.read_parquet(finished_workdir / path).drop(columns="runtime_s")
        pd.testing.assert_frame_equal(cluster, local)
    # a batch inside a group job still writes its benchmark
    for batch in BATCHES:
        bench = pd.read_csv(workdir / f"results/benchmarks/simulate/batch_{batch}.tsv", sep="\t")
        assert len(bench) == 1 and bench.loc[0, "s"] > 0
