"""Phase 1, the design: parameter families (exact truncated marginals), the Latin hypercube over
the catalogue plus the population age, and the design figures (marginals, thesis Figure 2)."""

from .distributions import Marginal, check_support
from .lhs import AGE_COLUMN, latin_hypercube, lhs_columns, sample_design

__all__ = [
    "AGE_COLUMN",
    "Marginal",
    "check_support",
    "latin_hypercube",
    "lhs_columns",
    "sample_design",
]
