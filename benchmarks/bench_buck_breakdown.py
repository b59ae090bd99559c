"""Benchmark: where a buck sample's time goes, split into what a faster step could remove.

The same LHS samples as bench_buck.py (rib cage in the loop), each step's time split into
  * the compiled kernels (numba): every call from Python into a @njit function, timed at the
    call (a kernel calling another kernel is not counted twice);
  * pybullet's stepSimulation;
  * pybullet's other calls (state queries, applied forces, closest points, interior poses);
  * the rest: the Python and numpy code between them.
The first two groups are the floor that no rewrite of the Python glue into compiled code can
go below; the last two lines print it per sample. Timing a kernel replaces numba's compiled
dispatch with a Python-level one, which types every argument on every call, so the timed run
is slower than bench_buck.py's (2.0 against 1.1 s per sample on 8 samples, 2026-12-25) and the
kernels' times include that dispatch: read the groups' shares as a guide, not the absolute
times. The first sample is run once untimed (numba's kernels load then). Last line:
glue_share=<rest / total> compiled_floor_s_per_sample=<(kernels + pybullet) / samples>
"""

from __future__ import annotations

import argparse
import functools
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
from numba import _dispatcher
from numba.core.registry import CPUDispatcher

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "workflow" / "scripts"))

from bench_buck import study_inputs  # noqa: E402

from stochbuck.buck import run_sample, world  # noqa: E402
from stochbuck.buck.run import Simulation  # noqa: E402


class Timers:
    """Seconds and calls per label while a step loop runs (`active`); nested timed calls count
    in the outermost one only."""

    def __init__(self):
        self.seconds, self.calls, self._depth, self.active = Counter(), Counter(), 0, False

    def call(self, label, fn, *args, **kwargs):
        if self._depth or not self.active:
            return fn(*args, **kwargs)
        self._depth += 1
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            self.seconds[label] += time.perf_counter() - start
            self.calls[label] += 1
            self._depth -= 1

    def clear(self):
        self.seconds.clear()
        self.calls.clear()

    def total(self, prefix: str) -> float:
        return sum(v for k, v in self.seconds.items() if k.startswith(prefix))


def instrument(timers: Timers) -> None:
    """Time every Python call into a numba kernel and every pybullet call of the buck."""
    c_call = _dispatcher.Dispatcher.__call__

    def kernel_call(self, *args, **kwargs):
        return timers.call("kernel:" + self.py_func.__name__, c_call, self, *args, **kwargs)

    CPUDispatcher.__call__ = kernel_call  # compiled kernel-to-kernel calls do not pass here
    client_cls = world.Client

    class TimedClient:
        def __init__(self, *args, **kwargs):
            self._client = client_cls(*args, **kwargs)

        def __getattr__(self, name):
            value = getattr(self._client, name)
            if not callable(value):
                return value
            group = "step:" if name == "stepSimulation" else "pybullet:"
            timed = functools.partial(timers.call, group + name, value)
            setattr(self, name, timed)
            return timed

    world.Client = TimedClient
    run = Simulation.run

    def timed_run(self):
        timers.active = True
        start = time.perf_counter()
        try:
            return run(self)
        finally:
            timers.seconds["loop"] += time.perf_counter() - start
            timers.active = False

    Simulation.run = timed_run


def _print_top(timers: Timers, prefix: str, n: int) -> None:
    rows = [(k, v) for k, v in timers.seconds.items() if k.startswith(prefix)]
    for label, seconds in sorted(rows, key=lambda kv: -kv[1])[:n]:
        calls = timers.calls[label]
        print(f"  {label:44s} {seconds:7.3f} s {calls:8d} calls {seconds / calls * 1e6:8.1f} us")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n-samples", type=int, default=8)
    parser.add_argument("--seed", type=int, default=2015)
    parser.add_argument("--top", type=int, default=10, help="kernels and pybullet calls listed")
    args = parser.parse_args()
    timers = Timers()
    instrument(timers)
    cfg, basis, rows, client, cage = study_inputs(args.n_samples, args.seed)  # timed client
    timers.clear()
    times = []
    for row in rows:
        start = time.perf_counter()
        run_sample(row, cfg, basis, client=client, rib_cage=cage)
        times.append(time.perf_counter() - start)
    client.disconnect()
    n, loop = len(times), timers.seconds["loop"]
    steps = timers.calls["step:stepSimulation"]
    parts = {
        "compiled kernels": timers.total("kernel:"),
        "stepSimulation": timers.total("step:"),
        "other pybullet calls": timers.total("pybullet:"),
    }
    parts["Python and numpy glue"] = loop - sum(parts.values())
    print(f"samples={n} steps={steps} median_s_per_sample={np.median(times):.3f} "
          f"mean={np.mean(times):.3f} step loop {loop / n:.3f} s per sample")  # fmt: skip
    for name, seconds in parts.items():
        print(f"{name:24s} {seconds / n:6.3f} s per sample {seconds / steps * 1e6:7.1f} us per "
              f"step {100 * seconds / loop:5.1f} %")  # fmt: skip
    _print_top(timers, "kernel:", args.top)
    _print_top(timers, "pybullet:", args.top)
    floor = (loop - parts["Python and numpy glue"]) / n
    print(f"glue_share={parts['Python and numpy glue'] / loop:.3f} "
          f"compiled_floor_s_per_sample={floor:.3f}")  # fmt: skip


if __name__ == "__main__":
    main()
