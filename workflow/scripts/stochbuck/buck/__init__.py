"""pybullet vehicle buck with a restrained 50th-percentile male occupant (see docs/buck.md)."""

from .run import PEAK_COLUMNS, SampleResult, run_batch, run_sample
from .world import load_buck_config

__all__ = ["PEAK_COLUMNS", "SampleResult", "load_buck_config", "run_batch", "run_sample"]
