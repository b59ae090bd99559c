"""Benchmark: a 150 ms rib-cage event at the buck time step (0.1 ms) with belt, airbag and door loads,
and the replay of recorded buck load histories (what every population sample costs).

Prints the build time, the median wall time of a full event over a few repeats, the cost per step
split into the integrator alone and the load evaluation, and the peak outputs (so a change that
speeds things up by breaking them shows). Then runs the buck on an LHS design (--replay-samples,
default 12; 0 skips it) and times `replay_history` on each run's thorax load history, all sources
and the frontal subset stochbuck.mechanisms replays; each history is replayed --repeats times and
the best taken (the machine is shared), the line quoted is the median over the samples:
replay median_s_per_sample=<x>. Not a test.

    python benchmarks/bench_ribcage.py [--replay-samples 12] [--repeats 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "workflow" / "scripts"))

from stochbuck.ribcage import AirbagLoad, BeltLoad, RibCage, SidePlane  # noqa: E402
from stochbuck.ribcage.loads import BeltState  # noqa: E402
from stochbuck.ribcage.replay import replay_history  # noqa: E402

DT_S = 1.0e-4
EVENT_S = 0.150
REPEATS = 3

# Shoulder belt in the thorax frame: D-ring side behind and above the outboard shoulder, over the
# outboard clavicle, across the sternum, over the inboard lower ribs to the buckle side.
BELT_PATH_M = np.array(
    [
        [-0.03, 0.34, 0.21],
        [0.07, 0.09, 0.095],
        [0.11, -0.02, -0.03],
        [0.09, -0.095, -0.08],
        [-0.13, -0.20, -0.56],
    ]
)


def loads_at(t_s: float, belt_state: BeltState | None = None) -> list:
    """A crash-like load history: belt to 4 kN by 40 ms, bag 30-110 ms, door contact after 70 ms."""
    ramp = np.clip(t_s / 0.04, 0.0, 1.0)
    bag = np.clip((t_s - 0.03) / 0.02, 0.0, 1.0) * np.clip((0.11 - t_s) / 0.04, 0.0, 1.0)
    door_y = 0.20 - 0.4 * max(t_s - 0.07, 0.0)
    return [
        BeltLoad(BELT_PATH_M, 4000.0 * ramp, state=belt_state),
        AirbagLoad(np.array([0.38, 0.0, -0.02]), 0.30, 4.0e4 * bag),
        SidePlane(np.array([0.0, door_y, 0.0]), np.array([0.0, -1.0, 0.0]), 2.0e6, 2.0e3),
    ]


def run_event(cage: RibCage, with_loads: bool = True, dt_s: float = DT_S) -> float:
    cage.reset()
    n = int(round(EVENT_S / dt_s))
    belt_state = BeltState()  # the buck keeps one per belt across the steps of a run
    start = time.perf_counter()
    for k in range(n):
        cage.step(dt_s, loads_at(k * dt_s, belt_state) if with_loads else None)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--replay-samples", type=int, default=12)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=2015)
    args = parser.parse_args()
    event_benchmark()
    if args.replay_samples > 0:
        replay_benchmark(args.replay_samples, args.seed, args.repeats)


def event_benchmark() -> None:
    start = time.perf_counter()
    cage = RibCage.from_config()
    cage.network.step_solver(DT_S)
    build = time.perf_counter() - start
    n_steps = int(round(EVENT_S / DT_S))
    print(
        f"rib cage: {cage.geometry.n_nodes} nodes, {cage.network.n_free} free DOFs, "
        f"built and factorised in {build * 1e3:.0f} ms"
    )
    bare = np.median([run_event(cage, with_loads=False) for _ in range(REPEATS)])
    full = np.median([run_event(cage) for _ in range(REPEATS)])
    print(f"150 ms event at {DT_S * 1e3:.1f} ms ({n_steps} steps), median of {REPEATS}:")
    print(f"  integrator + strain tracking only: {bare:.3f} s ({bare / n_steps * 1e6:.0f} us/step)")
    print(f"  with belt + airbag + door loads:   {full:.3f} s ({full / n_steps * 1e6:.0f} us/step)")
    report(cage)
    coarse = np.median([run_event(cage, dt_s=2 * DT_S) for _ in range(REPEATS)])
    print(f"same event at {2 * DT_S * 1e3:.1f} ms ({n_steps // 2} steps): {coarse:.3f} s")
    report(cage)


FRONTAL_SOURCES = ("belt", "airbag", "steering_rim")  # stochbuck.mechanisms.FRONTAL_SOURCES


def buck_histories(n_samples: int, seed: int) -> tuple[list, list]:
    """Thorax load histories of the buck runs of an LHS design (pybullet), and their PDOFs."""
    from stochbuck.buck import load_buck_config, run_sample
    from stochbuck.buck.run import settled_state
    from stochbuck.buck.world import new_client
    from stochbuck.config.catalogue import load_parameter_catalogue
    from stochbuck.design import sample_design
    from stochbuck.pulse import load_pulse_basis

    cfg = load_buck_config(REPO / "config" / "buck.yaml")
    study = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    basis = load_pulse_basis(REPO / study["pulse"]["basis_file"])
    catalogue = load_parameter_catalogue(REPO / "config" / "parameters.yaml")
    design = sample_design(catalogue, n_samples, seed)
    client = new_client()
    settled_state(client, cfg)
    histories, pdof = [], []
    for row in design.to_dict("records"):
        result = run_sample(row, cfg, basis, client=client)
        if result.status == "ok":
            histories.append(result.thorax)
            pdof.append(row["pdof_deg"])
    client.disconnect()
    return histories, pdof


def replay_benchmark(n_samples: int, seed: int, repeats: int) -> None:
    histories, pdof = buck_histories(n_samples, seed)
    cage = RibCage.from_config(REPO / "config" / "ribcage.yaml")
    replay_history(cage, histories[0])  # factorise the step matrix outside the timings

    def best_time(history, **kwargs) -> float:
        times = []
        for _ in range(max(repeats, 1)):
            start = time.perf_counter()
            replay_history(cage, history, **kwargs)
            times.append(time.perf_counter() - start)
        return min(times)

    full = [best_time(h) for h in histories]
    frontal = [best_time(h, sources=FRONTAL_SOURCES) for h in histories]
    peaks = [max(replay_history(cage, h).peak_rib_strains.values()) for h in histories]
    n_records = int(np.median([len(h.t_s) for h in histories]))
    n_oblique = sum(p < -30.0 for p in pdof)
    print(
        f"replay of {len(histories)} buck load histories (seed {seed}, {n_oblique} with "
        f"PDOF < -30 deg, median {n_records} records x 4 substeps), best of {repeats}:"
    )
    print(f"  frontal sources only: median {np.median(frontal):.4f} s per sample")
    print(f"  median max peak rib strain {np.median(peaks) * 100:.3f} %, status {cage.status}")
    print(
        f"replay median_s_per_sample={np.median(full):.4f} min={min(full):.4f} max={max(full):.4f}"
    )


def report(cage: RibCage) -> None:
    print(
        f"  peak chest deflection {cage.chest_deflection_mm():.1f} mm, "
        f"max peak rib strain {max(cage.peak_rib_strains().values()) * 100:.2f} %, "
        f"status {cage.status}"
    )


if __name__ == "__main__":
    main()
