"""Panel method on rectangular NACA 0012 wings: Helmbold lift slope (THEORY §6 item 8), impulsive start and
harmonic plunge and pitch against Wagner and Theodorsen (item 9)."""

import numpy as np
import pytest

from rotorcore.aero import bem, loads
from rotorcore.aero.geometry import rectangular_wing
from rotorcore.aero.strip_unsteady import theodorsen
from rotorcore.aero.wake import flat_wake

DOWNSTREAM = np.array([0.0, -1.0, 0.0])


def helmbold_lift_slope(aspect_ratio):
    return 2 * np.pi * aspect_ratio / (2 + np.sqrt(aspect_ratio**2 + 4))


def wagner(s):
    """R.T. Jones' approximation of the Wagner function, s = 2 U t / c."""
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


def steady_wing_lift(aspect_ratio, alpha, n_chord=28, n_span=10):
    s = rectangular_wing(aspect_ratio=aspect_ratio, alpha=alpha, n_chord=n_chord, n_span=n_span)
    w = flat_wake(s.te_points, direction=DOWNSTREAM, row_length=60.0, n_rows=1)
    m = bem.assemble_panel_system(s, w)
    vb = np.tile([0.0, 1.0, 0.0], (s.n_panels, 1))        # wing flies towards +y at U = 1 in still air
    sig = bem.source_strength(m.panels, vb)
    sol = bem.solve_steady(m, sig)
    p = loads.surface_pressure(s, m.panels.centroids, m.panels.normals, sol.mu_body, vb)
    force = loads.panel_forces(m.panels.areas, m.panels.normals, p).sum(axis=0)
    return force / (0.5 * aspect_ratio), s, m, sig


def test_lift_slope_of_aspect_ratio_6_wing_matches_helmbold():
    alpha = np.deg2rad(5.0)
    coeff, *_ = steady_wing_lift(6.0, alpha)
    slope = coeff[2] / alpha
    assert slope == pytest.approx(helmbold_lift_slope(6.0), rel=0.03)
    assert slope == pytest.approx(4.5826, rel=2e-3)          # pinned regression (28 x 10, measured)


def test_lift_is_odd_in_alpha_and_zero_at_zero_incidence():
    c_pos, *_ = steady_wing_lift(6.0, np.deg2rad(4.0), n_chord=16, n_span=6)
    c_neg, *_ = steady_wing_lift(6.0, np.deg2rad(-4.0), n_chord=16, n_span=6)
    c_zero, *_ = steady_wing_lift(6.0, 0.0, n_chord=16, n_span=6)
    assert c_pos[2] > 0
    assert c_neg[2] == pytest.approx(-c_pos[2], rel=1e-9)
    assert abs(c_zero[2]) < 1e-10


def _impulsive_start(aspect_ratio=20.0, alpha=np.deg2rad(5.0), dt=0.1, n_steps=100, kutta_fraction=0.25,
                     n_chord=16, n_span=12):
    """CL(s) / CL_inf of an impulsively started wing; the newest shed vortex sits kutta_fraction U dt behind the
    trailing edge (Katz & Plotkin §13: 0.2-0.3), so at step n the starting vortex is (n + f) U dt downstream."""
    coeff_inf, s, _, sig = steady_wing_lift(aspect_ratio, alpha, n_chord=n_chord, n_span=n_span)
    w = flat_wake(s.te_points, direction=DOWNSTREAM, row_length=dt, n_rows=n_steps, kutta_fraction=kutta_fraction)
    m = bem.assemble_panel_system(s, w, last_row_factor=0.0)
    vb = np.tile([0.0, 1.0, 0.0], (s.n_panels, 1))
    hist = bem.march(m, sig, n_steps)
    ratio = np.empty(n_steps)
    for n in range(n_steps):
        previous = hist.mu_body[n - 1] if n > 0 else np.zeros(s.n_panels)
        p = loads.surface_pressure(s, m.panels.centroids, m.panels.normals, hist.mu_body[n], vb,
                                   (hist.mu_body[n] - previous) / dt)
        ratio[n] = loads.panel_forces(m.panels.areas, m.panels.normals, p).sum(axis=0)[2] / (0.5 * aspect_ratio)
    ratio /= coeff_inf[2]
    s_chords = 2 * dt * (np.arange(n_steps) + kutta_fraction)
    return s_chords, ratio


@pytest.fixture(scope="module")
def impulsive():
    return _impulsive_start()


def test_impulsive_start_rises_monotonically_to_steady_state(impulsive):
    s, ratio = impulsive
    assert ratio[0] > 2.0                                 # the added-mass impulse of the first step
    assert np.all(np.diff(ratio[1:]) > 0)                 # circulatory build-up after the start
    assert 0.95 < ratio[-1] < 1.0                         # s = 20: close to, and below, steady state


def test_impulsive_start_of_finite_wing_is_faster_than_wagner(impulsive):
    """Finite AR reaches steady state faster than the 2-D Wagner function (K&P §13)."""
    s, ratio = impulsive
    late = s >= 1.0
    assert np.all(ratio[late] > wagner(s[late]))
    assert np.all(ratio[late] < 1.0)
    assert ratio[np.argmin(np.abs(s - 10.0))] == pytest.approx(wagner(10.0), abs=0.08)


def test_impulsive_start_of_a_high_aspect_ratio_wing_follows_wagner_with_chordwise_refinement():
    """Issue 4: half the steady lift at the start, then the Wagner build-up.  The early lift converges to it
    slowly in the chordwise panels (steps 0.045, 0.028: order about 0.7), as the steady lift converges at first
    order (the constant panels' trailing edge): AR 40, CL / CL_inf at s = 0.65 is 0.643 / 0.598 / 0.570 with
    16 / 32 / 64 chordwise (Wagner 0.564), and at 64 it is within 0.01 of Wagner over s = 0.25-2 (measured
    0.522 / 0.570 / 0.606 / 0.677 against 0.526 / 0.564 / 0.598 / 0.669).  At the 16 chordwise panels of the
    other tests (AR 20) it is 0.668."""
    probe = (0.25, 0.65, 1.05, 2.05)
    runs = {n: _impulsive_start(aspect_ratio=40.0, n_steps=11, n_chord=n, n_span=24) for n in (16, 32, 64)}
    errors = {}
    for n, (s, ratio) in runs.items():
        idx = [int(np.argmin(np.abs(s - p))) for p in probe]
        assert np.allclose(s[idx], probe)
        errors[n] = ratio[idx] - wagner(s[idx])
    assert abs(errors[64][1]) < abs(errors[32][1]) < abs(errors[16][1])
    assert errors[16][1] - errors[32][1] > errors[32][1] - errors[64][1] > 0.0      # the steps shrink
    assert np.all(np.abs(errors[64]) < 0.01)
    s, ratio = runs[64]
    assert 0.45 < ratio[int(np.argmin(np.abs(s - 0.25)))] < 0.55                    # half the steady lift


@pytest.mark.xfail(strict=True, reason="plain lattice (newest shed vortex a full U dt behind the TE): "
                   "CL(s = 0.6)/CL_inf = 0.765; the lag of the shed wake overshoots the early lift (about first order "
                   "in dt: AR 40, 64 chordwise, s = 0.6-0.65: 0.709 / 0.662 / 0.636 at U dt = 0.1 / 0.05 / 0.025 c)")
def test_impulsive_start_initial_lift_ratio_plain_lattice():
    s, ratio = _impulsive_start(n_steps=10, kutta_fraction=1.0)
    assert 0.45 < ratio[np.argmin(np.abs(s - 0.6))] < 0.65


def harmonic_lift(reduced_frequencies, *, aspect_ratio=40.0, n_chord=32, n_span=24, thickness_ratio=0.02,
                  dt=0.1, wake_chords=30.0, kutta_fraction=0.25):
    """CL per unit amplitude of harmonic plunge (h / b, h up) and pitch about the quarter chord (rad, nose up),
    exp(i omega t), of the frozen-wake discrete system in the frequency domain: with every quantity x^n = x z^n,
    z = exp(i omega dt), the march's Phi_w^{n+1} = S Phi_w^n + P Phi_b^n gives Phi_w = (z I - S)^{-1} P Phi_b,
    so (A11 + A12 (z I - S)^{-1} P) Phi_b = w_b(sigma) (truncated wake: last_row_factor 0).  The wing (chord 1,
    U = 1, b = 1/2) flies towards +y at zero incidence; the motion enters as the kinematic velocity in the source
    strengths and in Bernoulli (plunge: dV_b = h_dot z; pitch: the incidence -alpha z and the rotation rate
    alpha_dot x x r), the pressure linearised about the symmetric base flow (a central difference of the
    quadratic Bernoulli is exact), d mu / dt = i omega mu."""
    s = rectangular_wing(aspect_ratio=aspect_ratio, n_chord=n_chord, n_span=n_span, thickness_ratio=thickness_ratio)
    w = flat_wake(s.te_points, direction=DOWNSTREAM, row_length=dt, n_rows=int(round(wake_chords / dt)),
                  kutta_fraction=kutta_fraction)
    m = bem.assemble_panel_system(s, w, last_row_factor=0.0)
    system, nb = m.system, m.system.n_body
    centroids, normals = m.panels.centroids, m.panels.normals
    vb0 = np.tile([0.0, 1.0, 0.0], (nb, 1))
    mu0 = bem.solve_steady(m, bem.source_strength(m.panels, vb0)).mu_body
    inject = system.layout.kutta_injection_matrix(nb).toarray()[:, nb:].astype(complex)
    out = {}
    for k in reduced_frequencies:
        omega = 2.0 * k
        z = np.exp(1j * omega * dt)
        matrix = system.A11.astype(complex)
        matrix[:, nb:] += system.A12 @ system.layout.shift_resolve(z, inject)
        motions = {"plunge": np.tile([0.0, 0.0, 0.5j * omega], (nb, 1)),          # h = b = 0.5
                   "pitch": np.stack([np.zeros(nb), -1j * omega * centroids[:, 2],
                                      -1.0 + 1j * omega * centroids[:, 1]], axis=1)}
        for name, dvb in motions.items():
            phi = np.linalg.solve(matrix, system.body_rhs(np.einsum("ij,ij->i", normals, dvb)))
            dmu = phi[:nb]
            dp = np.zeros(nb, dtype=complex)
            for part, unit in ((np.real, 1.0), (np.imag, 1j)):
                x_mu, x_v, x_rate = part(dmu), part(dvb), part(1j * omega * dmu)
                plus = loads.surface_pressure(s, centroids, normals, mu0 + x_mu, vb0 + x_v, x_rate)
                minus = loads.surface_pressure(s, centroids, normals, mu0 - x_mu, vb0 - x_v, -x_rate)
                dp += unit * 0.5 * (plus - minus)
            out[name, k] = loads.panel_forces(m.panels.areas, normals, dp).sum(axis=0)[2] / (0.5 * aspect_ratio)
    return out


def theodorsen_lift(motion, k):
    """Theodorsen's CL per unit h / b (plunge, h up) or per rad (pitch about the quarter chord, a = -1/2), U = 1,
    b = 1/2: CL = pi b (-h_ddot + alpha_dot - b a alpha_ddot) + 2 pi C(k) (-h_dot + alpha + b (1/2 - a) alpha_dot)."""
    b, omega, c = 0.5, 2.0 * k, complex(theodorsen(k))
    if motion == "plunge":
        return b * (np.pi * b * omega**2 - 2 * np.pi * c * 1j * omega)
    return np.pi * b * (1j * omega - 0.5 * b * omega**2) + 2 * np.pi * c * (1 + 1j * omega * b)


def test_harmonic_plunge_and_pitch_follow_theodorsen_with_chordwise_refinement():
    """THEORY §6 item 9: harmonic plunge and pitch of a thin (2 %), aspect-ratio-40 wing at k = 0.1-0.5
    (U dt = 0.1 c, the newest shed vortex 0.25 U dt behind the edge, 30-chord wake).  The phase of the lift
    against Theodorsen's falls with each chordwise doubling, and at 64 panels the lift is within 3 % and
    1.5 deg of Theodorsen (measured: phase +2.8 / +1.9 / +1.2 deg at k = 0.1 in plunge with 16 / 32 / 64
    chordwise, +3.7 / +2.2 / +1.2 at k = 0.5; magnitude at 64 panels -2.2 % at k = 0.1, where the finite
    span takes most (steady AR-40 slope 4.9 % below 2 pi by Helmbold), and 0.0 % at k = 0.5).  The bounds were
    set after these values were measured: they are a regression check with that margin, not a textbook tolerance."""
    ks = (0.1, 0.25, 0.5)
    runs = {n: harmonic_lift(ks, n_chord=n) for n in (16, 32, 64)}
    for key in runs[64]:
        ratio = {n: runs[n][key] / theodorsen_lift(*key) for n in runs}
        phase = {n: np.degrees(np.angle(r)) for n, r in ratio.items()}
        assert phase[16] > phase[32] > phase[64] > 0.0, (key, phase)
        assert abs(abs(ratio[64]) - 1.0) < 0.03, (key, abs(ratio[64]))
        assert phase[64] < 1.5, (key, phase)


@pytest.mark.xfail(strict=True, reason="plain lattice (the rotor's wake: the Kutta panel spans a whole step): at "
                   "U dt = 0.8 c and k = 0.0625 (about the lag mode of the flutter-case blade at 0.75 R with the 5 deg step: "
                   "U dt = 0.83 c, k = 0.063) the "
                   "lift leads Theodorsen's by 6.9 deg in plunge and 6.7 in pitch (1.4 and 1.2 with the shed vortex "
                   "0.25 U dt behind the edge), falling slowly with the step: 5.7 / 4.6 / 3.9 deg in plunge at "
                   "U dt = 0.4 / 0.2 / 0.1 c (32 chordwise)")
def test_harmonic_lift_phase_of_the_plain_lattice_at_the_rotors_step():
    key_plunge, key_pitch = ("plunge", 0.0625), ("pitch", 0.0625)
    run = harmonic_lift((0.0625,), dt=0.8, wake_chords=120.0, kutta_fraction=1.0)
    for key in (key_plunge, key_pitch):
        assert abs(np.degrees(np.angle(run[key] / theodorsen_lift(*key)))) < 2.0
