"""Crash-pulse shape basis: storage, pulse reconstruction, SVD fit and orientation.

A pulse is the resultant deceleration magnitude of the occupant compartment (positive = the
vehicle slows down). Its shape is described as in Iraeus 2015 (thesis, Phase 3): on a unit
time axis t_norm in [0, 1] and with unit area, a pulse is the mean shape plus a weighted sum of
global eigenvectors,

    a(t) = dV * (mean_shape(t_norm) + sum_i ev_i * eigvec_i(t_norm)) / duration,
    t_norm = t / duration,

so that the integral of a(t) over the pulse equals delta-V.

Basis convention (see resources/pulse_basis_lumped_mass.md): the shape is sampled on
``t_norm = linspace(0, 1, n_points)``; the mean shape has unit trapezoid area on that grid;
each eigenvector has unit Euclidean norm over the grid points (so eigenvalue sizes scale with
sqrt(n_points)) and, being a combination of unit-area residuals, zero trapezoid area.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .edr import DEFAULT_N_POINTS, KMH_TO_MPS, MS_TO_S, process_edr_records


@dataclass(frozen=True)
class PulseBasis:
    """Mean pulse shape and eigenvectors on a common normalised time grid.

    t_norm: (n,) grid on [0, 1]; mean_shape: (n,) unit-area shape; eigvecs: (k, n);
    source: free text naming where the basis came from.
    """

    t_norm: np.ndarray
    mean_shape: np.ndarray
    eigvecs: np.ndarray
    source: str

    def __post_init__(self) -> None:
        t_norm = np.asarray(self.t_norm, dtype=float)
        mean_shape = np.asarray(self.mean_shape, dtype=float)
        eigvecs = np.atleast_2d(np.asarray(self.eigvecs, dtype=float))
        n_points = t_norm.size
        if t_norm.ndim != 1 or n_points < 2:
            raise ValueError("PulseBasis.t_norm must be a 1-D grid of at least 2 points")
        if np.any(np.diff(t_norm) <= 0.0):
            raise ValueError("PulseBasis.t_norm must be strictly increasing")
        if not (np.isclose(t_norm[0], 0.0) and np.isclose(t_norm[-1], 1.0)):
            raise ValueError("PulseBasis.t_norm must run from 0 to 1")
        if mean_shape.shape != (n_points,):
            raise ValueError(
                f"PulseBasis.mean_shape has shape {mean_shape.shape}, expected ({n_points},)"
            )
        if eigvecs.shape[1] != n_points:
            raise ValueError(
                f"PulseBasis.eigvecs has shape {eigvecs.shape}, expected (k, {n_points})"
            )
        # Frozen dataclass: store the validated float arrays via object.__setattr__.
        object.__setattr__(self, "t_norm", t_norm)
        object.__setattr__(self, "mean_shape", mean_shape)
        object.__setattr__(self, "eigvecs", eigvecs)

    @property
    def n_eigvecs(self) -> int:
        return int(self.eigvecs.shape[0])

    def shape(self, ev) -> np.ndarray:
        """Normalised shape mean + sum ev_i * eigvec_i on t_norm (missing EVs are 0)."""
        ev = np.atleast_1d(np.asarray(ev, dtype=float))
        if ev.ndim != 1 or ev.size > self.n_eigvecs:
            raise ValueError(
                f"got {ev.size} eigenvalues but the basis '{self.source}' has only "
                f"{self.n_eigvecs} eigenvectors"
            )
        return self.mean_shape + ev @ self.eigvecs[: ev.size]


def _eigvec_columns(columns) -> list[str]:
    """eigvec_1 .. eigvec_k in order; gaps or stray eigvec_* names are an error."""
    names = {str(c) for c in columns if str(c).startswith("eigvec_")}
    expected = [f"eigvec_{i}" for i in range(1, len(names) + 1)]
    if names != set(expected):
        raise ValueError(f"eigenvector columns must be eigvec_1..eigvec_k, got {sorted(names)}")
    return expected


def load_pulse_basis(path) -> PulseBasis:
    """Read a basis CSV with columns t_norm, mean_shape, eigvec_1 .. eigvec_k.

    Comment lines starting with '#' are skipped; a '# source: ...' line sets the source text
    (otherwise the file path is the source).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"pulse basis file not found: {path}")
    source = str(path)
    with path.open() as handle:
        for line in handle:
            if line.startswith("# source:"):
                source = line[len("# source:") :].strip()
                break
    table = pd.read_csv(path, comment="#")
    for column in ("t_norm", "mean_shape"):
        if column not in table.columns:
            raise ValueError(f"pulse basis file {path} lacks column '{column}'")
    try:
        eig_columns = _eigvec_columns(table.columns)
    except ValueError as err:
        raise ValueError(f"pulse basis file {path}: {err}") from err
    if not eig_columns:
        raise ValueError(f"pulse basis file {path} has no eigvec_1.. columns")
    for column in ["t_norm", "mean_shape", *eig_columns]:
        values = pd.to_numeric(table[column], errors="coerce")
        if values.isna().any():
            raise ValueError(f"pulse basis file {path}: column '{column}' has non-numeric cells")
    try:
        return PulseBasis(
            t_norm=table["t_norm"].to_numpy(float),
            mean_shape=table["mean_shape"].to_numpy(float),
            eigvecs=table[eig_columns].to_numpy(float).T,
            source=source,
        )
    except ValueError as err:
        raise ValueError(f"pulse basis file {path}: {err}") from err


def save_pulse_basis(basis: PulseBasis, path) -> None:
    """Write the basis as CSV (a '# source:' comment line, then the columns)."""
    path = Path(path)
    table = pd.DataFrame({"t_norm": basis.t_norm, "mean_shape": basis.mean_shape})
    for i, vector in enumerate(basis.eigvecs, start=1):
        table[f"eigvec_{i}"] = vector
    with path.open("w") as handle:
        handle.write(f"# source: {' '.join(basis.source.split())}\n")
        table.to_csv(handle, index=False, float_format="%.10g")


def acceleration_pulse(
    basis: PulseBasis,
    delta_v_kmh: float,
    duration_ms: float,
    ev,
    dt_s: float,
    clip_negative: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """Deceleration history (m/s^2, positive = slowing) sampled every dt_s from t = 0.

    The samples cover [0, duration] (the last sample is the first one at or after the end;
    beyond the end the deceleration is 0). Missing EVs count as 0.

    Negative lobes: extreme EVs can push the rebuilt shape below zero, i.e. a forward push on
    the compartment, which a single frontal impact does not produce. With clip_negative
    (default) such lobes are set to zero and the renormalisation below scales the rest down so
    that delta-V stays exact (with the published EVs 6 % of draws have an interior lobe, and
    the area change is below 1.4 % in 99 %; see resources/pulse_basis_lumped_mass.md).

    Renormalisation: the trapezoid integral of the samples differs from delta-V by the
    quadrature error of resampling the basis at dt_s (< 0.03 % for dt_s <= 1 ms, < 1 % at 5 ms); the
    history is scaled so that the trapezoid integral equals delta-V exactly.
    """
    if delta_v_kmh <= 0.0:
        raise ValueError(f"delta_v_kmh must be positive, got {delta_v_kmh}")
    if duration_ms <= 0.0:
        raise ValueError(f"duration_ms must be positive, got {duration_ms}")
    if dt_s <= 0.0:
        raise ValueError(f"dt_s must be positive, got {dt_s}")
    delta_v_mps = delta_v_kmh * KMH_TO_MPS
    duration_s = duration_ms * MS_TO_S
    shape = basis.shape(ev)
    if clip_negative:
        shape = np.clip(shape, 0.0, None)
    if np.trapezoid(shape, basis.t_norm) <= 0.0:
        raise ValueError(f"EVs {ev} give a pulse shape without positive area")
    n_steps = int(np.ceil(duration_s / dt_s - 1e-9))
    t_s = np.arange(n_steps + 1) * dt_s
    shape_at_t = np.interp(t_s / duration_s, basis.t_norm, shape, right=0.0)
    decel_mps2 = delta_v_mps * shape_at_t / duration_s
    area_mps = np.trapezoid(decel_mps2, t_s)
    if area_mps <= 0.0:
        raise ValueError(f"dt_s={dt_s} is too coarse for a {duration_ms} ms pulse")
    return t_s, decel_mps2 * (delta_v_mps / area_mps)


def delta_v_history(t_s, decel_mps2) -> np.ndarray:
    """Cumulative velocity change (m/s) from t_s[0], trapezoid rule."""
    t_s = np.asarray(t_s, dtype=float)
    decel_mps2 = np.asarray(decel_mps2, dtype=float)
    if t_s.shape != decel_mps2.shape or t_s.ndim != 1:
        raise ValueError("t_s and decel_mps2 must be 1-D arrays of the same length")
    increments = 0.5 * (decel_mps2[1:] + decel_mps2[:-1]) * np.diff(t_s)
    return np.concatenate([[0.0], np.cumsum(increments)])


def fit_shape_basis(shapes, t_norm, n_eigvecs: int = 10, source: str = "") -> tuple:
    """Mean shape and SVD of residuals -> (PulseBasis, eigenvalues (m, n_eigvecs)).

    shapes: (m, n) unit-area shapes on t_norm. Eigenvectors are the right singular vectors
    (unit Euclidean norm over the grid points); eigenvalues are the residuals projected on
    them. Signs are fixed so that each eigenvector's largest-magnitude element is positive
    (deterministic; callers may flip a vector together with its eigenvalue column).
    """
    shapes = np.asarray(shapes, dtype=float)
    if shapes.ndim != 2 or shapes.shape[0] < 2:
        raise ValueError("shapes must be an (m, n) array with m >= 2 pulses")
    mean_shape = shapes.mean(axis=0)
    residuals = shapes - mean_shape
    _, _, vt = np.linalg.svd(residuals, full_matrices=False)
    n_eigvecs = min(n_eigvecs, vt.shape[0])
    eigvecs = vt[:n_eigvecs]
    flip = np.sign(eigvecs[np.arange(n_eigvecs), np.abs(eigvecs).argmax(axis=1)])
    eigvecs = eigvecs * flip[:, None]
    basis = PulseBasis(t_norm=t_norm, mean_shape=mean_shape, eigvecs=eigvecs, source=source)
    return basis, residuals @ eigvecs.T


def project_shapes(basis: PulseBasis, shapes) -> np.ndarray:
    """Eigenvalues of shapes (m, n) in the basis: (shape - mean) . eigvec_i."""
    return (np.atleast_2d(np.asarray(shapes, dtype=float)) - basis.mean_shape) @ basis.eigvecs.T


def flip_eigvecs(basis: PulseBasis, eigenvalues, signs) -> tuple:
    """Flip eigenvector i (and its eigenvalue column) where signs[i] < 0."""
    signs = np.where(np.asarray(signs, dtype=float) < 0.0, -1.0, 1.0)
    flipped = PulseBasis(
        t_norm=basis.t_norm,
        mean_shape=basis.mean_shape,
        eigvecs=basis.eigvecs * signs[:, None],
        source=basis.source,
    )
    return flipped, np.asarray(eigenvalues, dtype=float) * signs


def reconstruction_error(basis: PulseBasis, shapes, n_eigvecs_list=(1, 3, 5, 10)) -> pd.DataFrame:
    """Relative L2 error ||shape - rebuilt|| / ||shape|| per pulse for each eigenvector count.

    Columns: n_eigvecs, median, p90, max.
    """
    shapes = np.atleast_2d(np.asarray(shapes, dtype=float))
    eigenvalues = project_shapes(basis, shapes)
    rows = []
    for n_eigvecs in n_eigvecs_list:
        if n_eigvecs > basis.n_eigvecs:
            raise ValueError(f"basis has {basis.n_eigvecs} eigenvectors, asked for {n_eigvecs}")
        rebuilt = basis.mean_shape + eigenvalues[:, :n_eigvecs] @ basis.eigvecs[:n_eigvecs]
        error = np.linalg.norm(shapes - rebuilt, axis=1) / np.linalg.norm(shapes, axis=1)
        rows.append(
            {
                "n_eigvecs": n_eigvecs,
                "median": float(np.median(error)),
                "p90": float(np.quantile(error, 0.9)),
                "max": float(error.max()),
            }
        )
    return pd.DataFrame(rows)


def orient_by_shape(basis: PulseBasis, eigenvalues) -> tuple:
    """Fix the arbitrary SVD signs of eigenvectors 1-3 by their effect on the pulse shape.

    Thesis meanings (Phase 3): negative EV2 = pointier pulse; EV3 rising with delta-V = earlier
    peak; EV1 moves the peak (direction not printed; it also rises with delta-V in Table 8,
    so it is oriented like EV3). Measures, to first order in the EV:
      EV1, EV3: the shape centroid moves earlier when EV > 0 (integral t * e < 0);
      EV2: the temporal spread about the centroid grows when EV > 0, i.e. negative EV2 makes
      the pulse more concentrated (integral (t - t_mean)^2 * e > 0).
    Eigenvectors beyond the third keep the sign from fit_shape_basis.
    """
    t = basis.t_norm
    t_mean = np.trapezoid(t * basis.mean_shape, t)
    measures = {
        0: -np.trapezoid(t * basis.eigvecs[0], t),
        1: np.trapezoid((t - t_mean) ** 2 * basis.eigvecs[1], t) if basis.n_eigvecs > 1 else 1,
        2: -np.trapezoid(t * basis.eigvecs[2], t) if basis.n_eigvecs > 2 else 1,
    }
    signs = np.ones(basis.n_eigvecs)
    for i in range(min(3, basis.n_eigvecs)):
        if measures[i] < 0.0:
            signs[i] = -1.0
    return flip_eigvecs(basis, eigenvalues, signs)


def basis_from_records(records, n_points: int = DEFAULT_N_POINTS, n_eigvecs: int = 10, source=""):
    """EDR records -> (oriented PulseBasis, eigenvalues of kept pulses, per-record table)."""
    table = process_edr_records(records, n_points)
    kept = table[table["kept"]]
    if len(kept) < n_eigvecs + 1:
        raise ValueError(f"only {len(kept)} records kept; need more than {n_eigvecs}")
    shapes = np.vstack(kept["shape"].to_list())
    t_norm = np.linspace(0.0, 1.0, n_points)
    basis, eigenvalues = fit_shape_basis(shapes, t_norm, n_eigvecs, source)
    basis, eigenvalues = orient_by_shape(basis, eigenvalues)
    return basis, eigenvalues, table
