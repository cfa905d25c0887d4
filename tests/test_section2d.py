"""2-D Hess-Smith section solver (rotorcore.aero.section2d) against the exact Karman-Trefftz aerofoil, and the 3-D panel
method's midspan pressure on a high-aspect-ratio wing against it (the 3-D leading-edge resolution)."""

import numpy as np
import pytest

from rotorcore.aero import bem, loads, section2d
from rotorcore.aero.geometry import rectangular_wing
from rotorcore.aero.wake import flat_wake


def karman_trefftz(epsilon, alpha, theta, te_angle_deg=10.0):
    """Exact surface points (chord 0..1) and Cp of the symmetric Karman-Trefftz aerofoil (trailing-edge angle
    te_angle_deg), mapped from the circle of radius 1 + epsilon centred at -epsilon, at circle angle theta
    (theta = 0 the trailing edge); the last value is the exact lift coefficient."""
    k = 2.0 - np.deg2rad(te_angle_deg) / np.pi
    a = 1.0 + epsilon

    def mapping(q):
        p, m = (q + 1) ** k, (q - 1) ** k
        return k * (p + m) / (p - m), 4 * k**2 * (q - 1) ** (k - 1) * (q + 1) ** (k - 1) / (p - m) ** 2

    zeta = -epsilon + a * np.exp(1j * theta)
    z, dz = mapping(zeta)
    gamma = 4 * np.pi * a * np.sin(alpha)                             # Kutta: stagnation at theta = 0 on the circle
    dw = (np.exp(-1j * alpha) - a**2 * np.exp(1j * alpha) / (zeta + epsilon) ** 2
          + 1j * gamma / (2 * np.pi * (zeta + epsilon)))
    z_le = mapping(np.complex128(-epsilon - a))[0].real
    chord = k - z_le
    with np.errstate(divide="ignore", invalid="ignore"):              # dz = 0 at the trailing-edge node itself
        cp = 1 - np.abs(dw / dz) ** 2
    return (z.real - z_le) / chord, z.imag / chord, cp, 2 * gamma / chord


@pytest.mark.parametrize("alpha_deg", [0.0, 4.0])
def test_hess_smith_matches_the_exact_karman_trefftz_aerofoil(alpha_deg):
    """15 % thick, 10 deg trailing edge.  Measured at 4 deg: max |dCp| 0.0048 at 320 panels, 0.0024 at 640; lift
    -0.53 % and -0.26 % (both first order, the Kutta condition sits at the trailing-edge panel midpoints)."""
    alpha, eps = np.deg2rad(alpha_deg), 0.1
    errors = []
    for n in (320, 640):
        theta = np.linspace(2 * np.pi, 0.0, n + 1)                   # lower TE -> LE -> upper TE
        xn, yn, *_ = karman_trefftz(eps, alpha, theta)
        xn[[0, -1]], yn[[0, -1]] = 1.0, 0.0                           # close the contour exactly at the TE
        sol = section2d.solve_section(xn, yn, alpha)
        _, _, cp_exact, cl_exact = karman_trefftz(eps, alpha, 0.5 * (theta[1:] + theta[:-1]))
        errors.append(np.max(np.abs(sol.cp - cp_exact)[sol.x < 0.98]))
        if alpha_deg:
            assert sol.lift == pytest.approx(cl_exact, rel=1e-2)
        else:
            assert abs(sol.lift) < 1e-10
    assert errors[0] < 0.01 and errors[1] < 0.6 * errors[0]


def test_morino_lift_converges_to_the_exact_karman_trefftz_lift_at_first_order():
    """The 2-D source + doublet (Morino) solver, the 2-D analogue of the 3-D method.  Karman-Trefftz, 15 % thick,
    10 deg trailing edge, 4 deg, uniform circle-angle spacing: measured lift error -0.30 / -0.14 / -0.067 % at
    320 / 640 / 1280 panels (Hess-Smith on the same contour -0.53 / -0.26 / -0.12 %)."""
    alpha, eps = np.deg2rad(4.0), 0.1
    cl_exact = karman_trefftz(eps, alpha, np.array([1.0]))[3]
    errors = []
    for n in (320, 640, 1280):
        theta = np.linspace(2 * np.pi, 0.0, n + 1)
        xn, yn, *_ = karman_trefftz(eps, alpha, theta)
        xn[[0, -1]], yn[[0, -1]] = 1.0, 0.0
        errors.append(section2d.morino_lift(xn, yn, alpha) / cl_exact - 1.0)
    assert abs(errors[0]) < 4e-3
    assert 0.4 < errors[1] / errors[0] < 0.6 and 0.4 < errors[2] / errors[1] < 0.6     # first order
    assert abs(section2d.morino_lift(xn, yn, 0.0)) < 1e-9 * abs(cl_exact)       # symmetric: round-off only


def test_morino_lift_on_the_3d_code_section_is_first_order_and_far_from_converged_at_28_panels():
    """NACA 0012 on the 3-D code's cosine stations (panels around the section = its n_chord): the Morino lift
    rises +2.5 / +1.2 / +0.55 % for 28 -> 56 -> 112 -> 224 (measured) towards the Hess-Smith value, and sits
    4.5 % below it at the paper's 28: the slow chordwise convergence of the 3-D C_T is the discretisation's."""
    alpha = np.deg2rad(5.0)
    morino = [section2d.morino_lift(*section2d.naca00_contour(n), alpha) for n in (28, 56, 112, 224)]
    steps = np.diff(morino)
    assert np.all(steps > 0) and np.all((0.35 < steps[1:] / steps[:-1]) & (steps[1:] / steps[:-1] < 0.6))
    reference = section2d.solve_section(*section2d.naca00_contour(896), alpha).lift
    assert 0.04 < 1.0 - morino[0] / reference < 0.05
    assert abs(morino[-1] / reference - 1.0) < 0.006


def test_morino_panels_are_second_order_about_a_circle():
    """Without a trailing edge the same constant source + doublet panels converge at second order: the surface
    potential about a unit circle (exact cos(theta)) has max error 2.0e-3 / 5.2e-4 / 1.3e-4 at 28 / 56 / 112
    panels (measured), so the first order of the lift comes from the trailing edge."""
    errors = []
    for n in (28, 56, 112):
        theta = np.linspace(0.0, -2.0 * np.pi, n + 1)           # clockwise, as the section contours
        xn, yn = np.cos(theta), np.sin(theta)
        phi = section2d.morino_surface_potential(xn, yn, 0.0)
        mid = np.arctan2(0.5 * (yn[1:] + yn[:-1]), 0.5 * (xn[1:] + xn[:-1]))
        errors.append(np.max(np.abs(phi - np.cos(mid))))
    assert errors[0] < 3e-3
    assert all(0.2 < b / a < 0.3 for a, b in zip(errors, errors[1:]))


def test_morino_kutta_variants_reach_the_hess_smith_lift_but_none_is_second_order():
    """Kutta conditions at the trailing edge of the NACA 0012 (3-D code's stations, 5 deg): the paper's
    centroid difference, the same extrapolated to the edge, and equal trailing-edge speeds.  Measured errors
    against Hess-Smith at 1600 panels, 28 / 56 / 112 / 224 panels: -4.6 / -2.2 / -1.0 / -0.48 %,
    -3.7 / -1.9 / -0.87 / -0.41 %, -4.0 / -1.6 / -0.64 / -0.26 %: all converge to it, none faster than
    order 1.3, so none would put the 3-D C_T's chordwise doubling 28 -> 56 under 1 %."""
    alpha = np.deg2rad(5.0)
    reference = section2d.solve_section(*section2d.naca00_contour(1600), alpha).lift
    for kutta in section2d.MORINO_KUTTA:
        err = np.array([section2d.morino_lift(*section2d.naca00_contour(n), alpha, kutta) / reference - 1.0
                        for n in (28, 56, 112, 224)])
        assert np.all(err < 0) and abs(err[-1]) < 0.006, (kutta, err)
        ratios = err[1:] / err[:-1]
        assert np.all((0.35 < ratios) & (ratios < 0.45)) if kutta == "velocity" else \
            np.all((0.4 < ratios) & (ratios < 0.55)), (kutta, ratios)
        assert 0.015 < err[1] - err[0] < 0.03, kutta                 # the 28 -> 56 step: 1.5-3 %
    with pytest.raises(ValueError, match="kutta"):
        section2d.morino_lift(*section2d.naca00_contour(28), alpha, "pressure")


def test_hess_smith_converges_under_refinement_and_is_odd_in_alpha():
    alpha = np.deg2rad(3.0)
    cl = [section2d.naca00_section(alpha, n_panels=n).lift for n in (100, 200, 400)]
    assert abs(cl[2] - cl[1]) < 0.5 * abs(cl[1] - cl[0])
    assert 2 * np.pi * alpha < cl[2] < 1.15 * 2 * np.pi * alpha        # thickness raises the slope ~ 1 + 0.77 t/c
    neg = section2d.naca00_section(-alpha, n_panels=200)
    pos = section2d.naca00_section(alpha, n_panels=200)
    assert neg.lift == pytest.approx(-pos.lift, rel=1e-9)
    assert np.allclose(neg.cp_at([0.1, 0.5], upper=True), pos.cp_at([0.1, 0.5], upper=False), atol=1e-9)


def test_section_at_normal_force_and_bad_input():
    sol = section2d.naca00_section_at_normal_force(0.3, n_panels=200)
    assert sol.normal_force == pytest.approx(0.3, abs=1e-9)
    with pytest.raises(ValueError, match="normal_force"):
        section2d.naca00_section_at_normal_force(float("nan"))
    with pytest.raises(ValueError, match="n_panels"):
        section2d.naca00_contour(7)


def _midspan_cp_error(n_chord, alpha_deg):
    """3-D panels on an aspect-ratio-40 NACA 0012 wing: midspan Cp minus the 2-D solution at the same c_n."""
    s = rectangular_wing(aspect_ratio=40.0, alpha=np.deg2rad(alpha_deg), n_chord=n_chord, n_span=12)
    w = flat_wake(s.te_points, direction=np.array([0.0, -1.0, 0.0]), row_length=60.0, n_rows=1)
    m = bem.assemble_panel_system(s, w)
    vb = np.tile([0.0, 1.0, 0.0], (s.n_panels, 1))
    sol = bem.solve_steady(m, bem.source_strength(m.panels, vb))
    p = loads.surface_pressure(s, m.panels.centroids, m.panels.normals, sol.mu_body, vb)
    j = s.n_span // 2
    cn = loads.section_loads(s, m.panels.centroids, m.panels.areas, m.panels.normals, p, 1.0).normal_force[0, j]
    ref = section2d.naca00_section_at_normal_force(cn, n_panels=400)
    idx = s.surface_index(0)[j]
    upper = np.arange(n_chord) >= n_chord // 2
    x = s.chord_fraction[idx]
    cp_ref = np.where(upper, ref.cp_at(x, True), ref.cp_at(x, False))
    return x, 2 * p[idx] - cp_ref


def test_3d_midspan_pressure_approaches_2d_with_a_first_order_leading_edge_panel_error():
    """Measured at alpha = 0: first (leading-edge) panel +0.250 at 28 chordwise, +0.125 at 56; elsewhere, away from
    the trailing edge, within 0.03.  This is the resolution limit of the default 28 panels at the leading-edge
    pressure taps of the Caradonna-Tung comparison (test_rotor_bem)."""
    err = {}
    for n in (28, 56):
        x, e = _midspan_cp_error(n, 0.0)
        le = np.argsort(x)[:2]                                        # the two leading-edge panels
        inner = (x > x[le].max() + 1e-12) & (x < 0.9)
        assert np.max(np.abs(e[inner])) < 0.03
        err[n] = np.abs(e[le]).max()
    assert 0.15 < err[28] < 0.35
    assert err[56] == pytest.approx(0.5 * err[28], rel=0.1)          # first order in the panel size
