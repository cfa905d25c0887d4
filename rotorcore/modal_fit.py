"""Damped-exponential fit of a sampled time history (matrix pencil, Hua & Sarkar 1990).

Used to check a time response against the eigenvalues of the same linear system: a linear discrete-time
system with multipliers z_k gives samples x[n] = sum_k a_k z_k^n exactly, so the multipliers fitted to the
history must be its eigenvalues.  s = ln z / dpsi converts them to per-rev roots (dpsi in rad of azimuth).

Multi-channel: every channel (column of ``samples``) shares the same z_k; the channels are stacked in a
block Hankel matrix, whose rank truncation (``order``) removes the weak components.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la


@dataclass(frozen=True)
class ExponentialFit:
    """Fitted components of a history, strongest first.

    z : (m,) complex multipliers per sample;  s : (m,) per-rev roots ln z / dpsi (Im s >= 0 kept once for a
    conjugate pair);  amplitude : (m,) norm of each component's channel amplitudes at the first sample;
    residual : relative RMS misfit of the reconstruction over all samples.
    """

    z: np.ndarray
    s: np.ndarray
    amplitude: np.ndarray
    residual: float

    def nearest(self, s_target: complex) -> int:
        """Index of the fitted root closest to ``s_target`` (per rev)."""
        return int(np.argmin(np.abs(self.s - s_target)))


def _amplitudes(z: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, float]:
    """Channel amplitudes (m, n_ch) of x[n] = sum_k a_k z_k^n by least squares on the Vandermonde basis, and
    the relative RMS misfit.  Each column is scaled to unit peak first: a weak spurious component of an
    over-sized order may have |z| > 1 (|z| = 1.3 over 650 samples is 1e76), which would otherwise push every
    true component below the solver's cut-off and make the amplitudes, and the residual, meaningless.
    The scaled columns z^n / max(1, |z|)^(N-1) are formed in logarithms, so that no power overflows (|z| = 5
    over 650 samples is 1e454); the amplitude of such a component then underflows to 0."""
    n = np.arange(x.shape[0])[:, None]
    z = np.asarray(z, dtype=complex)
    log_scale = (x.shape[0] - 1) * np.log(np.maximum(1.0, np.abs(z)))
    with np.errstate(divide="ignore", invalid="ignore"):  # z = 0: log 0 = -inf gives the column [1, 0, 0, ...]
        log_z = np.log(z)
        scaled = np.exp(np.where(n == 0, 0.0, n * log_z[None, :]) - log_scale[None, :])
    amp_scaled, *_ = np.linalg.lstsq(scaled, x.astype(complex), rcond=None)
    recon = (scaled @ amp_scaled).real
    with np.errstate(over="ignore", under="ignore"):
        amp = amp_scaled * np.exp(-log_scale)[:, None]
    return amp, float(np.linalg.norm(recon - x) / max(np.linalg.norm(x), 1e-300))


def fit_exponentials(samples: np.ndarray, dpsi: float, order: int, pencil: int | None = None) -> ExponentialFit:
    """Fit ``order`` damped complex exponentials to ``samples`` (n_samples,) or (n_samples, n_channels).

    pencil : pencil parameter L (rows of the Hankel matrix per channel), default n_samples // 3.
    Raises ValueError if the history is too short for the requested order.
    """
    x = np.asarray(samples, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    n, n_ch = x.shape
    if not (dpsi > 0 and np.isfinite(dpsi)):
        raise ValueError(f"dpsi must be a positive time step [rad], got {dpsi!r}")
    pencil = n // 3 if pencil is None else int(pencil)
    if order < 1 or pencil < order or n - pencil < order + 1:
        raise ValueError(f"{n} samples cannot resolve order {order} with pencil parameter {pencil}")
    cols = n - pencil
    # block Hankel: rows (lag j, channel c), columns n; H0 uses samples 0..n-2, H1 samples 1..n-1
    hankel = np.concatenate([x[j:j + cols + 1].T for j in range(pencil)], axis=0)   # (pencil*n_ch, cols+1)
    h0, h1 = hankel[:, :-1], hankel[:, 1:]
    u, sv, vh = la.svd(h0, full_matrices=False)
    u, sv, vh = u[:, :order], sv[:order], vh[:order]
    # reduced pencil: z are the eigenvalues of S^-1 U^H H1 V
    z = la.eigvals((u.conj().T @ h1 @ vh.conj().T) / sv[:, None])
    amp, residual = _amplitudes(z, x)
    strength = np.linalg.norm(amp, axis=1)
    s = np.log(z.astype(complex)) / dpsi
    keep = s.imag >= -1e-12
    order_idx = np.argsort(-strength[keep])
    return ExponentialFit(z=z[keep][order_idx], s=s[keep][order_idx], amplitude=strength[keep][order_idx],
                          residual=residual)
