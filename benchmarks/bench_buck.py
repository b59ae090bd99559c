"""Benchmark: median wall time per buck sample vs bare pybullet stepping of the same world.

Samples: an LHS design over the whole catalogue (stochbuck.design), each run with the rib cage
stepped in the loop (the population's model) and once more with a rigid thorax (no cage), so
the coupling's own cost shows. Floor: the same bodies and links (one sample's world, built once)
stepped with bare stepSimulation for the same number of steps as the median sample, in the same
process, FLOOR_REPEATS times from the settled posture (median). The first sample is run once
untimed (numba's kernels load then). The mean per sample sets the workflow's total; pad-heavy
near-side samples sit in the upper tail. Last line:
median_s_per_sample=<x> floor_s=<y> ratio=<x/y> (x: with the rib cage).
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

from stochbuck.buck import load_buck_config, run_sample  # noqa: E402
from stochbuck.buck.kinematics import end_time_s  # noqa: E402
from stochbuck.buck.sample import default_settle_sample  # noqa: E402
from stochbuck.buck.sample_world import SampleWorld, settled_state  # noqa: E402
from stochbuck.buck.world import new_client  # noqa: E402
from stochbuck.config.catalogue import load_parameter_catalogue  # noqa: E402
from stochbuck.design import sample_design  # noqa: E402
from stochbuck.pulse import load_pulse_basis  # noqa: E402
from stochbuck.ribcage import RibCage  # noqa: E402

FLOOR_REPEATS = 7  # one timing of ~0.2 s varies by up to 2x on the shared machine


def _bare_stepping_s(client, cfg: dict, n_steps: int, repeats: int) -> list[float]:
    """Seconds for n_steps of bare stepSimulation of the settling world (settle sample, no
    intrusion), each repeat from its settled posture."""
    world = SampleWorld(client, cfg, default_settle_sample(), None)
    settled = settled_state(client, cfg)
    world.occupant.set_state(settled)
    world.attach_grips()
    out = []
    for _ in range(repeats):
        world.occupant.set_state(settled)
        start = time.perf_counter()
        for _ in range(n_steps):
            client.stepSimulation()
        out.append(time.perf_counter() - start)
    return out


def study_inputs(n_samples: int, seed: int) -> tuple:
    """What the buck benchmarks run: the default config's buck, its pulse basis, the rows of an
    n_samples LHS design over the catalogue, a client with the occupant settled (outside the
    timings; cached per process) and the rib cage. The first row is run once untimed: numba
    loads its compiled kernels from the cache once per process (about 1 s)."""
    cfg = load_buck_config(REPO / "config" / "buck.yaml")
    study = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    basis = load_pulse_basis(REPO / study["pulse"]["basis_file"])
    catalogue = load_parameter_catalogue(REPO / "config" / "parameters.yaml")
    rows = sample_design(catalogue, n_samples, seed).to_dict("records")
    client = new_client()
    settled_state(client, cfg)
    cage = RibCage.from_config(REPO / "config" / "ribcage.yaml")
    run_sample(rows[0], cfg, basis, client=client, rib_cage=cage)
    return cfg, basis, rows, client, cage


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n-samples", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2015)
    args = parser.parse_args()
    cfg, basis, rows, client, cage = study_inputs(args.n_samples, args.seed)
    times, rigid_times, steps, statuses = [], [], [], []
    dt = cfg["solver"]["time_step_s"]
    for row in rows:
        start = time.perf_counter()
        result = run_sample(row, cfg, basis, client=client, rib_cage=cage)
        times.append(time.perf_counter() - start)
        steps.append(int(round(end_time_s(row["duration_ms"], cfg["solver"]) / dt)))
        statuses.append(result.status)
        start = time.perf_counter()
        run_sample(row, cfg, basis, client=client)
        rigid_times.append(time.perf_counter() - start)
    median = float(np.median(times))
    n_steps = int(np.median(steps))

    floors = _bare_stepping_s(client, cfg, n_steps, FLOOR_REPEATS)
    floor = float(np.median(floors))
    client.disconnect()
    n_ok = sum(s == "ok" for s in statuses)
    print(f"samples={len(times)} ok={n_ok} time_step_s={dt} median_steps={n_steps}")
    print(
        f"per-sample s: min={min(times):.3f} median={median:.3f} mean={np.mean(times):.3f} "
        f"max={max(times):.3f} (the mean sets the workflow's total)"
    )
    print(
        f"bare stepSimulation us/step={floor / n_steps * 1e6:.1f} (median of {len(floors)}, "
        f"{min(floors) / n_steps * 1e6:.1f}-{max(floors) / n_steps * 1e6:.1f}); "
        f"full model us/step={median / n_steps * 1e6:.1f}"
    )
    for s in sorted(set(statuses) - {"ok"}):
        print(f"status: {s}")
    print(f"rigid thorax (no rib cage) median s per sample={np.median(rigid_times):.4f}")
    print(f"median_s_per_sample={median:.4f} floor_s={floor:.4f} ratio={median / floor:.3f}")


if __name__ == "__main__":
    main()
