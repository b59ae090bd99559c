"""The `stochbuck` console command: `info`, `check-config`, `risk` and `run-case`."""

from .main import main

__all__ = ["main"]
