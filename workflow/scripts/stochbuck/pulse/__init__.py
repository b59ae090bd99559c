"""Phase 3, crash pulses: the lumped-mass pulse library, EDR shape analysis, the SVD shape basis,
eigenvalue regressions on delta-V, the pulse angle and the vehicle yaw (fit and history).

The public names of the submodules are re-exported, so `from stochbuck import pulse` and
`pulse.load_pulse_basis(...)` work as one namespace.
"""

from .basis import (
    PulseBasis,
    acceleration_pulse,
    basis_from_records,
    delta_v_history,
    fit_shape_basis,
    flip_eigvecs,
    load_pulse_basis,
    orient_by_shape,
    project_shapes,
    reconstruction_error,
    save_pulse_basis,
)
from .edr import (
    COMPLETE_RATIO_MAX,
    DEFAULT_N_POINTS,
    KMH_TO_MPS,
    MIN_DELTA_V_KMH,
    MS_TO_S,
    NEARLY_COMPLETE_RATIO_MAX,
    classify_completeness,
    completeness_ratio,
    half_step_acceleration,
    normalised_shape,
    process_edr_records,
    pulse_end,
)
from .regressions import ev_regressions, ev_regressions_from_parameters
from .yaw import fit_yaw_scale, pulse_angle_deg, yaw_rate_history

__all__ = [
    "COMPLETE_RATIO_MAX",
    "DEFAULT_N_POINTS",
    "KMH_TO_MPS",
    "MIN_DELTA_V_KMH",
    "MS_TO_S",
    "NEARLY_COMPLETE_RATIO_MAX",
    "PulseBasis",
    "acceleration_pulse",
    "basis_from_records",
    "classify_completeness",
    "completeness_ratio",
    "delta_v_history",
    "ev_regressions",
    "ev_regressions_from_parameters",
    "fit_shape_basis",
    "fit_yaw_scale",
    "flip_eigvecs",
    "half_step_acceleration",
    "load_pulse_basis",
    "normalised_shape",
    "orient_by_shape",
    "process_edr_records",
    "project_shapes",
    "pulse_angle_deg",
    "pulse_end",
    "reconstruction_error",
    "save_pulse_basis",
    "yaw_rate_history",
]
