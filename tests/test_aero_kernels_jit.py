"""The compiled (numba) influence loop against the vectorised numpy kernel it replaces (rotorcore.aero.kernels).

The numpy path is the reference the kernel tests of tests/test_aero_kernels.py were written against; the
compiled loop must give the same coefficients to round-off for every kind of pair: self (collocation) points,
points just off a panel, the far-field blend shell, point singularities beyond it, warped and triangular
panels, with and without the far-field approximation. (The kernel tests of tests/test_aero_kernels.py -- quadrature,
closed-body sums, vortex ring -- run on the default path, the compiled one where numba imports.)
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorcore.aero import kernels

pytestmark = pytest.mark.skipif(not kernels._kernels_jit.AVAILABLE, reason="numba is not importable")


@pytest.fixture
def use(monkeypatch):
    def _use(compiled: bool):
        monkeypatch.setattr(kernels, "USE_COMPILED", compiled)
    return _use


def _panels(rng, n=120):
    square = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    corners = []
    for k in range(n):
        c = square * rng.uniform(0.05, 1.5, 3) + rng.normal(size=3) * 2.0
        if k % 3 == 0:
            c[:, 2] += rng.normal(scale=0.03, size=4)          # warped
        if k % 7 == 0:
            c[3] = c[0]                                       # triangle (two equal corners)
        corners.append(c)
    return kernels.panel_set(np.array(corners))


def _points(rng, panels):
    n = panels.n_panels
    near = panels.centroids + rng.normal(scale=0.02, size=(n, 3)) * panels.diameters[:, None]
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    # distances spanning the exact zone, the blend shell (5 to 6 diameters) and the far field
    shell = panels.centroids + direction * (panels.diameters * rng.uniform(4.5, 6.5, n))[:, None]
    spread = rng.normal(size=(200, 3)) * 4.0
    points = np.concatenate([panels.centroids, near, shell, spread])
    self_panel = np.r_[np.arange(n), -np.ones(len(points) - n, dtype=int)]
    return points, self_panel


@pytest.mark.parametrize("far_field_factor", [5.0, 2.0, np.inf])
def test_compiled_source_and_doublet_equal_the_numpy_kernel(use, far_field_factor):
    rng = np.random.default_rng(7)
    panels = _panels(rng)
    points, self_panel = _points(rng, panels)
    use(False)
    s_ref, c_ref = kernels.source_doublet_influence(panels, points, self_panel=self_panel,
                                                    far_field_factor=far_field_factor)
    d_ref = kernels.doublet_potential(panels, points, self_panel=self_panel, far_field_factor=far_field_factor)
    use(True)
    s, c = kernels.source_doublet_influence(panels, points, self_panel=self_panel, far_field_factor=far_field_factor)
    d = kernels.doublet_potential(panels, points, self_panel=self_panel, far_field_factor=far_field_factor)
    assert np.all(np.isfinite(s)) and np.all(np.isfinite(c))
    np.testing.assert_allclose(s, s_ref, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c, c_ref, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(d, d_ref, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(np.diag(c[: panels.n_panels]), -0.5)


@pytest.mark.parametrize("z", [0.98 + 0.05j, 1.02 - 0.3j, 0.97, 1.5])
@pytest.mark.parametrize("shape", [(60,), (60, 1), (60, 7)])
@pytest.mark.parametrize("last_row_factor", [0.0, 1.0 - 1e-3])
def test_compiled_wake_row_recursion_equals_the_numpy_row_sweep(monkeypatch, z, shape, last_row_factor):
    from rotorcore.aero import discrete

    layout = discrete.WakeLayout(n_strips=4, n_rows=15, last_row_factor=last_row_factor)
    b = np.random.default_rng(3).normal(size=shape)
    monkeypatch.setattr(discrete, "USE_COMPILED", False)
    ref = layout.shift_resolve(z, b)
    monkeypatch.setattr(discrete, "USE_COMPILED", True)
    out = layout.shift_resolve(z, b)
    assert out.shape == ref.shape and out.dtype == ref.dtype
    np.testing.assert_allclose(out, ref, rtol=1e-13, atol=1e-15 * np.abs(ref).max())
    # and it is the resolvent: (z I - S_h) x = b
    flat = b.reshape(60, -1)
    residual = z * out.reshape(60, -1) - layout.shift_matrix() @ out.reshape(60, -1) - flat
    assert np.abs(residual).max() < 1e-12 * np.abs(flat).max()
