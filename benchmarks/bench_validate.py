"""Cold `snakemake -c2 validate` wall time and peak memory for growing population sizes.

    python benchmarks/bench_validate.py [--sizes 1000 2000] [--field]

Each size runs in a fresh working directory (copies of config/ and resources/, results empty),
on the default config with only n_samples changed (field data off unless --field). Peak RSS is
the largest sum of resident memory over snakemake and all its child processes, sampled every
0.2 s. Prints one line per size, `n=<N> wall_s=<x> peak_rss_mb=<y>`, then the cost ratio of the
largest to the smallest size.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
import yaml

REPO = Path(__file__).resolve().parents[1]


def tree_rss_bytes(process: psutil.Process) -> int:
    total = 0
    for proc in [process, *process.children(recursive=True)]:
        try:
            total += proc.memory_info().rss
        except psutil.Error:
            pass
    return total


def run_cold(n_samples: int, field: bool, keep: Path | None = None) -> tuple[float, float]:
    with tempfile.TemporaryDirectory(prefix=f"bench_validate_{n_samples}_") as tmp:
        work = Path(tmp)
        shutil.copytree(REPO / "config", work / "config")
        shutil.copytree(REPO / "resources", work / "resources")
        overrides = {"n_samples": n_samples}
        if field:
            overrides["field_data"] = {"nass_dir": str((REPO / "../shared/data/nass").resolve())}
        (work / "bench.yaml").write_text(yaml.safe_dump(overrides))
        cmd = [
            sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "-d", str(work),
            "--configfile", str(work / "bench.yaml"), "-c2", "validate", "--quiet", "all",
        ]  # fmt: skip
        start = time.perf_counter()
        process = psutil.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        peak = 0
        while process.poll() is None:
            peak = max(peak, tree_rss_bytes(process))
            time.sleep(0.2)
        wall = time.perf_counter() - start
        if process.returncode != 0:
            raise SystemExit(f"n={n_samples}: snakemake failed\n{process.stderr.read().decode()}")
        if keep is not None:
            shutil.copytree(work / "results", keep / f"n{n_samples}", dirs_exist_ok=True)
    return wall, peak / 2**20


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000])
    parser.add_argument("--field", action="store_true", help="include the NASS/CDS field path")
    parser.add_argument("--keep-results", type=Path, help="copy each run's results/ here")
    args = parser.parse_args()
    walls = {}
    for n in args.sizes:
        wall, peak_mb = run_cold(n, args.field, args.keep_results)
        walls[n] = wall
        print(f"n={n} wall_s={wall:.1f} peak_rss_mb={peak_mb:.0f}", flush=True)
    if len(walls) > 1:
        lo, hi = min(walls), max(walls)
        print(f"cost_ratio_n{hi}_over_n{lo}={walls[hi] / walls[lo]:.2f}")


if __name__ == "__main__":
    main()
