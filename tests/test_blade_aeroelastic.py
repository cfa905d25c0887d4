"""Hodges-Dowell beam + 2-D quasi-steady strip theory: in-vacuo checks, Jacobians, rigid-blade limits,
mode-count convergence and the three paper configurations (THEORY.md §2-3, §6 items 3-4)."""

import math

import numpy as np
import pytest

from rotorcore.aero.strip import StripTheory, momentum_inflow
from rotorcore.aero.vacuum import InVacuo
from rotorcore.derivatives import central_difference_jacobian
from rotorcore.equilibrium import EquilibriumError, solve_equilibrium, static_jacobian, static_residual
from rotorcore.linear import dynamic_residual, linearize
from rotorcore.params import RotorParameters
from rotorcore.response import crank_nicolson_matrices, time_response
from rotorcore.stability import eigenanalysis, flutter_onset, root_locus
from rotorcore.structure.beam import BladeModel

CONFIGS = {"soft_inplane": (0.7, 1.15, 5.0), "stiff_inplane": (1.5, 1.15, 5.0), "flutter": (1.2, 1.15, 2.5)}


def make(config="soft_inplane", **kw):
    ov, ow, op = CONFIGS[config]
    counts = {k: kw.pop(k) for k in ("n_lag", "n_flap", "n_torsion") if k in kw}
    p = RotorParameters(omega_v=ov, omega_w=ow, omega_phi=op, **kw)
    return BladeModel(p, **counts), StripTheory(p)


@pytest.fixture(scope="module")
def soft():
    return make("soft_inplane")


#: relative accuracy of a calibrated frequency coming back from the blade's own eigenanalysis: 4e-15
#: observed (the Ritz solve through the stiffness Cholesky factor, modes._pencil; 1.2e-9 through the mass one)
RITZ_ACCURACY = 1e-13


def test_zero_pitch_in_vacuo_frequencies_equal_targets():
    for name in CONFIGS:
        blade, _ = make(name)
        lin = linearize(blade, InVacuo(), solve_equilibrium(blade, InVacuo(), 0.0))
        roots = eigenanalysis(lin, blade)
        for fam, target in zip(("lag", "flap", "torsion"), CONFIGS[name]):
            s = roots.s[roots.find(fam)]
            assert abs(s.real) < 1e-12
            assert s.imag == pytest.approx(target, rel=RITZ_ACCURACY)


def test_gyroscopic_matrix_is_skew_and_stiffness_symmetric_in_vacuo(soft):
    """About a deflected state (the 12 deg aerodynamic equilibrium) the in-vacuo C is skew, K symmetric."""
    blade, aero = soft
    eq = solve_equilibrium(blade, aero, math.radians(12))
    lin = linearize(blade, InVacuo(), eq)
    scale = np.max(np.abs(lin.C))
    assert scale > 1e-3                       # the Coriolis coupling is really there
    assert np.max(np.abs(lin.C + lin.C.T)) < 1e-13 * max(scale, 1)
    assert np.max(np.abs(lin.K - lin.K.T)) < 1e-12 * np.max(np.abs(lin.K))


def test_in_vacuo_time_march_conserves_energy(soft):
    blade, aero = soft
    eq = solve_equilibrium(blade, aero, math.radians(12))
    lin = linearize(blade, InVacuo(), eq)
    rng = np.random.default_rng(0)
    q0 = 0.01 * rng.standard_normal(blade.n_dof)
    resp = time_response(lin, eq, blade, math.radians(5), 2000, initial_q=q0)
    energy = 0.5 * np.einsum("ti,ij,tj->t", resp.q_dot, lin.M, resp.q_dot) \
        + 0.5 * np.einsum("ti,ij,tj->t", resp.q, lin.K, resp.q)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    # and the motion is not trivially zero
    assert np.max(np.abs(resp.q_dot)) > 1e-3


def test_jacobians_match_finite_differences():
    blade, aero = make("flutter")
    pitch = math.radians(10)
    eq = solve_equilibrium(blade, aero, pitch)
    jac = static_jacobian(blade, aero, pitch, eq.q)
    fd = central_difference_jacobian(lambda q: static_residual(blade, aero, pitch, q), eq.q, 1e-6)
    assert np.linalg.norm(jac - fd) < 1e-6 * np.linalg.norm(jac)
    lin = linearize(blade, aero, eq)
    z = np.zeros(blade.n_dof)
    for mat, f, x in (
        (lin.K, lambda x: dynamic_residual(blade, aero, pitch, x, z, z), eq.q),
        (lin.C, lambda x: dynamic_residual(blade, aero, pitch, eq.q, x, z), z),
        (lin.M, lambda x: dynamic_residual(blade, aero, pitch, eq.q, z, x), z),
    ):
        fd = central_difference_jacobian(f, x, 1e-6)
        assert np.linalg.norm(mat - fd) < 1e-6 * np.linalg.norm(mat)


def test_rigid_blade_limits_at_zero_pitch(soft):
    """THEORY.md §3.2 / §6.4 rigid-blade estimates, loosely; the elastic-mode-shape version tightly.

    A rigid root-hinged blade has psi = x; the cantilever's first modes are more tip-weighted, which shifts the
    damping by the ratio of int x psi^2 / int psi^2 to 3/4 (about 10%).  So: 15% against the rigid formula,
    then 1% against the same formula evaluated with the model's own mode shapes (independent quadrature).
    """
    blade, aero = soft
    p = blade.params
    roots = eigenanalysis(linearize(blade, aero, solve_equilibrium(blade, aero, 0.0)), blade)
    lag = roots.s[roots.find("lag")]
    flap = roots.s[roots.find("flap")]
    rigid_lag = -(p.lock_number / 8) * p.drag_ratio
    rigid_flap = complex(-p.lock_number / 16, math.sqrt(p.omega_w ** 2 - (p.lock_number / 16) ** 2))
    assert lag.real == pytest.approx(rigid_lag, rel=0.15)
    assert flap.real == pytest.approx(rigid_flap.real, rel=0.15)
    assert flap.imag == pytest.approx(rigid_flap.imag, rel=0.05)

    x = np.linspace(0, 1, 2001)
    def shape_ratio(modes):
        psi = np.interp(x, modes.x, modes.values[0], left=0.0, right=1.0)
        return np.trapezoid(x * psi ** 2, x) / np.trapezoid(psi ** 2, x)
    elastic_lag = -(p.lock_number / 6) * p.drag_ratio * shape_ratio(blade.lag_modes)
    elastic_flap = -(p.lock_number / 12) * shape_ratio(blade.flap_modes)
    assert lag.real == pytest.approx(elastic_lag, rel=0.01)
    assert flap.real == pytest.approx(elastic_flap, rel=0.01)


def test_strip_thrust_at_zero_deflection_equals_momentum_value():
    blade, aero = make("soft_inplane")
    for deg, lam_expected in ((4, 0.0274), (8, 0.0439), (12, 0.0570)):
        th = math.radians(deg)
        lam = momentum_inflow(th, blade.params)
        assert lam == pytest.approx(lam_expected, abs=1e-4)          # THEORY.md §3.1 table
        ct = aero.thrust_coefficient(blade, th, np.zeros(blade.n_dof))
        # momentum gives 2 lambda^2; the strip lift also carries the -(Cd0/a) u_T u_P drag component
        p = blade.params
        drag_part = (p.solidity * p.lift_slope / 2) * p.drag_ratio * lam / 2
        assert ct == pytest.approx(2 * lam ** 2 - drag_part, rel=1e-10)


@pytest.mark.parametrize("name", list(CONFIGS))
def test_mode_count_convergence(name):
    """3/3/2 against 5/5/4 modes: tip lag and flap within 1%, lag damping within 2%.

    Tip torsion converges more slowly, because it is driven by the curvature product (EI_z - EI_y) v'' w''
    and the kinematic term GJ v'' w' (two derivatives of the bending modes): 3/3/2 -> 5/5/4 changes it by
    0.5% (soft in-plane), 1.0% (omega_v = 1.2) and 3.3% (stiff in-plane, largest EI_z - EI_y) at 15 deg.
    So torsion is held to 1% only for the soft in-plane blade (the paper's Figs. 5-7 case); for all three,
    5/5/4 -> 7/7/5 must change it by less than 1% (the series converges).  Likewise the lag damping of the
    strongly coupled omega_v = 1.2, omega_phi = 2.5 blade moves 2.6% from 3/3/2 to 5/5/4 at 15 deg (through
    the same torsion), so there the 2% bound is applied from 5/5/4 to 7/7/5.
    """
    small = make(name, n_lag=3, n_flap=3, n_torsion=2)
    large = make(name, n_lag=5, n_flap=5, n_torsion=4)
    finer = make(name, n_lag=7, n_flap=7, n_torsion=5)
    for deg in (4, 10, 15):
        th = math.radians(deg)
        es, el, ef = (solve_equilibrium(b, a, th) for b, a in (small, large, finer))
        for attr in ("tip_lag", "tip_flap"):
            assert getattr(es, attr) == pytest.approx(getattr(el, attr), rel=0.01), (deg, attr)
        if name == "soft_inplane":
            assert es.tip_torsion == pytest.approx(el.tip_torsion, rel=0.01), deg
        assert el.tip_torsion == pytest.approx(ef.tip_torsion, rel=0.01), deg
        damping = [(lambda r: r.s[r.find("lag")].real)(eigenanalysis(linearize(b, a, e), b))
                   for (b, a), e in ((small, es), (large, el), (finer, ef))]
        if name != "flutter":
            assert damping[0] == pytest.approx(damping[1], rel=0.02), deg
        assert damping[1] == pytest.approx(damping[2], rel=0.02), deg


@pytest.mark.parametrize("name", list(CONFIGS))
def test_paper_configurations_sweep(name):
    """Pitch 0-15 deg: equilibrium converges with the expected trends, roots identified consistently."""
    blade, aero = make(name)
    pitches = np.radians(np.arange(0, 16, 1.0))
    eqs, roots = root_locus(blade, aero, pitches)
    flap = np.array([e.tip_flap for e in eqs])
    lag = np.array([e.tip_lag for e in eqs])
    tors = np.array([e.tip_torsion for e in eqs])
    assert all(e.residual_norm < 1e-10 for e in eqs)
    assert np.all(np.diff(flap) > 0) and flap[0] == pytest.approx(0, abs=1e-12)
    assert np.all(lag < 0) and np.all(np.diff(lag) < 0)        # lags back, more with pitch
    assert np.all(tors[1:] < 0)                                  # nose-down
    # every point has one root of each family, near its zero-pitch frequency
    for r in roots:
        for fam, target in zip(("lag", "flap", "torsion"), CONFIGS[name]):
            assert abs(r.s[r.find(fam)].imag - target) < 0.3 * target
    # rigid-blade flap estimate beta ~ (gamma/8)(theta - 4 lambda/3)/omega_w^2 at 8 deg, loosely (elastic
    # tip; it ignores elastic twist, so only where the blade is torsionally stiff)
    p = blade.params
    if p.omega_phi < 5:
        return
    th = math.radians(8)
    beta = (p.lock_number / 8) * (th - 4 * momentum_inflow(th, p) / 3) / p.omega_w ** 2
    assert flap[8] == pytest.approx(beta, rel=0.15)


def test_structural_coupling_zero_gives_flap_lag_instability():
    """With R = 0 (no elastic flap-lag coupling) the stiff in-plane blade shows the classic hover flap-lag
    instability at a few degrees of collective; with R = 1 it does not (THEORY.md §3.3)."""
    blade0, aero0 = make("stiff_inplane", structural_coupling=0.0)
    crit = flutter_onset(blade0, aero0, "lag", (0.0, math.radians(15)))
    assert crit is not None and math.radians(1) < crit < math.radians(8)
    # the root really crosses there
    eq = solve_equilibrium(blade0, aero0, crit)
    r = eigenanalysis(linearize(blade0, aero0, eq), blade0)
    assert abs(r.s[r.find("lag")].real) < 1e-6
    blade1, aero1 = make("stiff_inplane", structural_coupling=1.0)
    assert flutter_onset(blade1, aero1, "lag", (0.0, math.radians(15))) is None


def test_time_response_agrees_with_eigenvalues():
    blade, aero = make("flutter")
    eq = solve_equilibrium(blade, aero, math.radians(11))
    lin = linearize(blade, aero, eq)
    roots = eigenanalysis(lin, blade)
    s = roots.s[roots.find("lag")]
    # start on the lag eigenvector (real part), so the response is that mode alone
    a = lin.state_matrix()
    vals, vecs = np.linalg.eig(a)
    k = int(np.argmin(np.abs(vals - s)))
    x0 = np.real(vecs[:, k])
    dpsi = math.radians(1.0)
    n = 3600
    left, right = crank_nicolson_matrices(lin, dpsi)
    resp = time_response(lin, eq, blade, dpsi, n, initial_q=x0[: blade.n_dof])
    # q_dot(0) = 0 in time_response; rebuild the eigen-start march by hand for the check
    step = np.linalg.solve(left, right)
    xs = [x0]
    for _ in range(n):
        xs.append(step @ xs[-1])
    xs = np.array(xs)
    tip = xs[:, blade.lag_slice].sum(1)
    psi = dpsi * np.arange(n + 1)
    # envelope growth from the amplitude ratio over whole cycles, frequency from zero crossings
    z_cn = (1 + s * dpsi / 2) / (1 - s * dpsi / 2)
    s_cn = np.log(z_cn) / dpsi
    peaks = [i for i in range(1, n) if abs(tip[i]) >= abs(tip[i - 1]) and abs(tip[i]) >= abs(tip[i + 1])]
    i0, i1 = peaks[2], peaks[-3]
    growth = math.log(abs(tip[i1]) / abs(tip[i0])) / (psi[i1] - psi[i0])
    crossings = np.where(np.diff(np.sign(tip)) != 0)[0]
    freq = math.pi * (len(crossings) - 1) / (psi[crossings[-1]] - psi[crossings[0]])
    assert growth == pytest.approx(s.real, rel=0.01)
    assert freq == pytest.approx(s.imag, rel=0.01)
    assert s_cn.real == pytest.approx(s.real, rel=1e-3)     # O((s dpsi)^2) integrator error
    assert resp.psi[-1] == pytest.approx(dpsi * n)
    assert abs(resp.tip_lag[0] - tip[0]) < 1e-15


def test_equilibrium_failure_is_reported():
    blade, aero = make("soft_inplane")
    with pytest.raises(EquilibriumError, match=r"pitch 8 deg.*2 Newton iterations"):
        solve_equilibrium(blade, aero, math.radians(8), initial=np.full(blade.n_dof, 0.5), max_iter=2)
    with pytest.raises(ValueError, match="n_lag"):
        BladeModel(blade.params, n_lag=0)
