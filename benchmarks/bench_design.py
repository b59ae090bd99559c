"""Design wall time: LHS + inverse-CDF mapping of the full catalogue, N = 1000 and N = 10,000.

    python benchmarks/bench_design.py [--repeats 3] [--sizes 1000 10000]

Prints one line per N (median over repeats, with and without the random-cd optimisation)
and the ratio of the two sizes' medians.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "workflow" / "scripts"))

from stochbuck.config.catalogue import load_parameter_catalogue  # noqa: E402
from stochbuck.config.settings import load_config, population_age_marginal  # noqa: E402
from stochbuck.design import sample_design  # noqa: E402


def median_seconds(catalogue, age, n, optimization, repeats) -> float:
    times = []
    for k in range(repeats):
        start = time.perf_counter()
        sample_design(catalogue, n, seed=k, age=age, optimization=optimization)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000])
    args = parser.parse_args()
    catalogue = load_parameter_catalogue(REPO / "config" / "parameters.yaml")
    age = population_age_marginal(load_config(REPO / "config" / "config.yaml"))
    medians = {}
    for n in args.sizes:
        plain = median_seconds(catalogue, age, n, None, args.repeats)
        optimised = median_seconds(catalogue, age, n, "random-cd", args.repeats)
        medians[n] = optimised
        print(
            f"n={n} median_s_random_cd={optimised:.3f} median_s_plain_lhs={plain:.4f}", flush=True
        )
    if len(args.sizes) >= 2:
        a, b = args.sizes[0], args.sizes[-1]
        print(f"ratio_n{b}_over_n{a}={medians[b] / medians[a]:.1f}")


if __name__ == "__main__":
    main()
