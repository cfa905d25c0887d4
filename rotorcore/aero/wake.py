"""Hover wake geometry in the rotating frame: Landgrebe prescribed wake and free-wake marker relaxation.

Nondimensionalisation: lengths by R, time by 1/Omega (wake age psi_w in rad), velocities by Omega R.
The wake is a lattice of markers trailed from each blade's trailing-edge stations:

    markers[k, a, j] : blade k, wake age ages[a] (a = 0 is the trailing edge), station j = 0..n_span

with ages = dpsi * (0, f, 1 + f, 2 + f, ...) (``WakeGeometry.ages``; f = ``kutta_fraction``, 1 by default:
the plain lattice, ages a * dpsi).  Panel (k, a, j) spans ages[a]..ages[a+1] and stations j..j+1.  Age
panel a = 0 is the Kutta panel of strip
(k, j); age panel a = r + 1 is wake row r of the shared contract (``rotorcore.aero.discrete.WakeLayout``:
wake index = strip * n_rows + row, strip = k * n_span + j).  The wake is steady in the rotating frame, so
its panels never move during a time march; only the strengths shift (THEORY.md §4.2).

Far wake (steady closure): ``far_markers[k, a, j]`` optionally continues each trailed line beyond the
dynamic wake, from the oldest dynamic marker (far age 0 = age n_rows + 1) on, with its own (coarser) age
step.  Its panels carry the steady Kutta strength of their strip and enter only the steady solution
(``bem.solve_steady`` through ``PanelModel.kutta_sum``); the dynamic (perturbation) wake stays the
``n_rows`` rows of the WakeLayout.  A truncated wake misses the inflow of the far wake: with 2 revolutions
the disc inflow of the Landgrebe wake is well short of momentum theory.
Corner order: the right-hand normal points to the upper-surface side (Kutta strength mu_upper - mu_lower).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WakeGeometry:
    """Wake markers (n_blades, n_rows + 2, n_span + 1, 3) in the rotating frame and the shedding step dpsi (rad).

    far_markers : None or (n_blades, n_far + 1, n_span + 1, 3), the steady far-wake continuation; its first
    age is the last dynamic marker (``markers[:, -1]``).
    kutta_fraction : f in (0, 1], the Kutta panel's age span over dpsi: the vorticity shed in the last step
    sits f dpsi behind the trailing edge and wake row r spans ages (r + f .. r + 1 + f) dpsi.  1 (default) is
    the plain lattice; Katz & Plotkin (§13.8) put the newest shed vortex 0.2-0.3 of the step behind the
    edge, which removes most of the plain lattice's phase lead of the unsteady lift at a coarse step
    (tests/test_wing.py: 6.9 -> 1.4 deg at U dt = 0.8 c, k = 0.0625).
    """

    markers: np.ndarray
    dpsi: float
    far_markers: np.ndarray | None = None
    kutta_fraction: float = 1.0

    def __post_init__(self):
        f = self.kutta_fraction
        if not (isinstance(f, (int, float)) and 0.0 < f <= 1.0):
            raise ValueError(f"WakeGeometry.kutta_fraction must lie in (0, 1], got {f!r}")

    @property
    def ages(self) -> np.ndarray:
        """(n_rows + 2,) wake age [rad] of each marker row: dpsi * (0, f, 1 + f, ...)."""
        return marker_ages(self.dpsi, self.markers.shape[1] - 2, self.kutta_fraction)

    def ring_ages(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mid ages [rad] of the Kutta panels (n_strips,), wake rows (n_strips * n_rows,) and far-wake panels
        (n_strips * n_far_rows,), in the order of ``kutta_corners``, ``wake_corners`` and ``far_corners``.
        The far wake, whose age step the geometry does not keep, is given the age of the oldest dynamic
        marker throughout (a vortex core that grows with age stops growing there)."""
        ages = self.ages
        mid = 0.5 * (ages[:-1] + ages[1:])                   # Kutta panel, then rows 0..n_rows-1
        return (np.full(self.n_strips, mid[0]), np.tile(mid[1:], self.n_strips),
                np.full(self.n_strips * self.n_far_rows, ages[-1]))

    @property
    def n_far_rows(self) -> int:
        """Far-wake panels per strip (0 without a far wake)."""
        return 0 if self.far_markers is None else self.far_markers.shape[1] - 1

    def with_markers(self, markers: np.ndarray, far_markers: np.ndarray | None = None) -> "WakeGeometry":
        """Same step, new dynamic markers; the far wake (given or kept) is moved rigidly, station by station,
        with the displacement of the oldest dynamic marker so that it stays attached."""
        if far_markers is None and self.far_markers is not None:
            far_markers = self.far_markers + (markers[:, -1] - self.markers[:, -1])[:, None]
        return WakeGeometry(markers=markers, dpsi=self.dpsi, far_markers=far_markers,
                            kutta_fraction=self.kutta_fraction)

    @property
    def n_blades(self) -> int:
        return self.markers.shape[0]

    @property
    def n_rows(self) -> int:
        return self.markers.shape[1] - 2

    @property
    def n_span(self) -> int:
        return self.markers.shape[2] - 1

    @property
    def n_strips(self) -> int:
        return self.n_blades * self.n_span

    def _panels(self, ages: slice) -> np.ndarray:
        m = self.markers[:, ages]
        a, b = m[:, :-1, :-1], m[:, 1:, :-1]
        c, d = m[:, 1:, 1:], m[:, :-1, 1:]
        quad = np.stack([a, b, c, d], axis=-2)              # (nb, n_age_panels, ns, 4, 3)
        return np.swapaxes(quad, 1, 2)                        # (nb, ns, n_age_panels, 4, 3)

    def kutta_corners(self) -> np.ndarray:
        """(n_strips, 4, 3) corners of the Kutta panels (age 0..f dpsi), strip = blade * n_span + j."""
        return self._panels(slice(0, 2)).reshape(-1, 4, 3)

    def wake_corners(self) -> np.ndarray:
        """(n_strips * n_rows, 4, 3) corners of the free-wake rows in WakeLayout order (strip-major, then row)."""
        return self._panels(slice(1, None)).reshape(-1, 4, 3)

    def far_corners(self) -> np.ndarray:
        """(n_strips * n_far_rows, 4, 3) corners of the far-wake panels, strip-major (empty without one)."""
        if self.far_markers is None or self.n_far_rows == 0:
            return np.zeros((0, 4, 3))
        m = self.far_markers
        quad = np.stack([m[:, :-1, :-1], m[:, 1:, :-1], m[:, 1:, 1:], m[:, :-1, 1:]], axis=-2)
        return np.swapaxes(quad, 1, 2).reshape(-1, 4, 3)

    def all_corners(self) -> np.ndarray:
        """(n_strips * (n_rows + 1), 4, 3): Kutta panel followed by its rows, strip-major."""
        return self._panels(slice(None)).reshape(-1, 4, 3)


def marker_ages(dpsi: float, n_rows: int, kutta_fraction: float = 1.0) -> np.ndarray:
    """(n_rows + 2,) marker ages [rad] dpsi * (0, f, 1 + f, ..., n_rows + f) of a wake with n_rows rows."""
    return dpsi * np.r_[0.0, kutta_fraction + np.arange(n_rows + 1)]


@dataclass(frozen=True)
class LandgrebeConstants:
    """Landgrebe (1972) generalised hover wake, as recalled in THEORY.md §4.3 (not checked against the report).

    Tip vortex:  r/R = A + (1 - A) exp(-Lambda psi_w),  Lambda = lambda0 + lambda_ct C_T
                 z/R = k1 psi_w (psi_w <= 2 pi / N_b),  k1 2 pi/N_b + k2 (psi_w - 2 pi/N_b) afterwards,
                 k1 = -k1_ct (C_T / sigma + k1_tw theta_tw[deg]),  k2 = -(1 + k2_tw theta_tw[deg]) sqrt(C_T).
    Inboard sheet (recall, unverified): z/R = psi_w sqrt(C_T / 2) [sheet_root + (sheet_tip - sheet_root) eta],
                 eta = r/R of the trailing station; its contraction is the tip-vortex ratio applied to r.
    """

    contraction_limit: float = 0.78
    lambda0: float = 0.145
    lambda_ct: float = 27.0
    k1_ct: float = 0.25
    k1_tw: float = 0.001
    k2_tw: float = 0.01
    sheet_root: float = -2.7
    sheet_tip: float = -2.2


def landgrebe_descent(wake_age: np.ndarray, eta: np.ndarray, *, thrust_coefficient: float, solidity: float,
                      n_blades: int, twist_deg: float = 0.0,
                      constants: LandgrebeConstants = LandgrebeConstants()) -> tuple[np.ndarray, np.ndarray]:
    """Tip-vortex and inboard-sheet positions of Landgrebe's wake.

    wake_age : (n,) rad.  eta : scalar r/R of the trailing station.
    Returns (contraction ratio r_w / r_0 (n,), descent z/R (n,), negative = down) for the tip vortex when
    eta >= 1, for the inboard sheet otherwise.
    """
    cst = constants
    age = np.asarray(wake_age, dtype=float)
    ct = max(float(thrust_coefficient), 0.0)
    lam = cst.lambda0 + cst.lambda_ct * ct
    radius = cst.contraction_limit + (1.0 - cst.contraction_limit) * np.exp(-lam * age)
    if eta >= 1.0 - 1e-12:
        k1 = -cst.k1_ct * (ct / solidity + cst.k1_tw * twist_deg)
        k2 = -(1.0 + cst.k2_tw * twist_deg) * np.sqrt(ct)
        passage = 2.0 * np.pi / n_blades
        z = np.where(age <= passage, k1 * age, k1 * passage + k2 * (age - passage))
    else:
        rate = np.sqrt(ct / 2.0) * (cst.sheet_root + (cst.sheet_tip - cst.sheet_root) * eta)
        z = rate * age
    return radius, z


def landgrebe_hover_wake(te_points: np.ndarray, *, thrust_coefficient: float, solidity: float, dpsi: float,
                         n_revolutions: float = 2.0, twist_deg: float = 0.0,
                         constants: LandgrebeConstants = LandgrebeConstants(),
                         first_tip_station: float | None = None, far_revolutions: float = 0.0,
                         far_dpsi: float | None = None, rollup_age: float | None = None,
                         blend: bool = False, kutta_fraction: float = 1.0) -> WakeGeometry:
    """Prescribed hover wake trailed from the trailing-edge stations te_points (n_blades, n_span + 1, 3).

    The blades turn towards +y (about +z), so in the rotating frame a marker of age psi_w sits at the azimuth of
    its trailing-edge point minus psi_w.  Stations j >= first_tip_station (default: only the outermost one)
    follow the tip-vortex descent law, the others the inboard-sheet law; contraction is applied to each
    station's radius.  blend=True (fractional first_tip_station): the lines next to it are blended between
    the two laws (``tip_law_weights``).  n_rows = round(2 pi n_rev / dpsi).
    rollup_age (rad, default None = off): the tip-law lines converge onto the tip vortex, their radial offset
    from it decaying as exp(-psi_w / rollup_age) (down to 1e-3 of the initial offset, numerically one line),
    i.e. the trailed vorticity outboard of first_tip_station rolls up into one tip vortex (Betz); without it
    each tip-law line keeps its own contracted radius.
    far_revolutions > 0 adds the steady far wake: the same laws continued for that many further revolutions
    with the age step far_dpsi (rad, default max(dpsi, 10 deg)).
    kutta_fraction : the Kutta panel's span over dpsi (``WakeGeometry``): markers at the ages
    ``marker_ages(dpsi, n_rows, kutta_fraction)``.
    """
    te = np.asarray(te_points, dtype=float)
    n_rows = int(round(2.0 * np.pi * n_revolutions / dpsi))
    ages = marker_ages(dpsi, n_rows, kutta_fraction)
    kw = dict(thrust_coefficient=thrust_coefficient, solidity=solidity, twist_deg=twist_deg, constants=constants,
              first_tip_station=first_tip_station, rollup_age=rollup_age, blend=blend)
    markers = _landgrebe_markers(te, ages, **kw)
    far = None
    if far_revolutions > 0.0:
        step = max(dpsi, np.deg2rad(10.0)) if far_dpsi is None else float(far_dpsi)
        n_far = max(1, int(round(2.0 * np.pi * far_revolutions / step)))
        far = _landgrebe_markers(te, ages[-1] + step * np.arange(n_far + 1), **kw)
    return WakeGeometry(markers=markers, dpsi=float(dpsi), far_markers=far, kutta_fraction=float(kutta_fraction))


def _landgrebe_markers(te: np.ndarray, ages: np.ndarray, *, thrust_coefficient, solidity, twist_deg, constants,
                       first_tip_station, rollup_age=None, blend=False) -> np.ndarray:
    """(n_blades, ages.size, n_span + 1, 3) Landgrebe markers of the given wake ages (rad)."""
    n_blades = te.shape[0]
    radius0 = np.hypot(te[..., 0], te[..., 1])
    azimuth0 = np.arctan2(te[..., 1], te[..., 0])
    tip_radius = radius0.max()
    markers = np.empty((n_blades, ages.size, te.shape[1], 3))
    weights = tip_law_weights(te.shape[1], first_tip_station, blend=blend)
    for j in range(te.shape[1]):
        eta = radius0[0, j] / tip_radius
        laws = []                                          # (share, on the tip law?)
        if weights[j] < 1.0:
            laws.append((1.0 - weights[j], False))
        if weights[j] > 0.0:
            laws.append((weights[j], True))
        rad = np.zeros((n_blades, ages.size))
        z = np.zeros(ages.size)
        for weight, tip_law in laws:
            ratio, descent = landgrebe_descent(ages, 1.0 if tip_law else min(eta, 1.0 - 1e-9),
                                               thrust_coefficient=thrust_coefficient, solidity=solidity,
                                               n_blades=n_blades, twist_deg=twist_deg, constants=constants)
            for k in range(n_blades):
                r0 = radius0[k, j]
                if tip_law and rollup_age is not None:
                    offset = np.maximum(np.exp(-ages / rollup_age), 1e-3)
                    rad[k] += weight * ratio * (tip_radius - (tip_radius - r0) * offset)
                else:
                    rad[k] += weight * ratio * r0
            z += weight * descent
        for k in range(n_blades):
            phi = azimuth0[k, j] - ages
            markers[k, :, j, 0] = rad[k] * np.cos(phi)
            markers[k, :, j, 1] = rad[k] * np.sin(phi)
            markers[k, :, j, 2] = te[k, j, 2] + z
    return markers


def tip_law_weights(n_stations: int, first_tip_station: float | None, blend: bool = False) -> np.ndarray:
    """(n_stations,) share of each trailed line in the tip-vortex group of the roll-up wake.

    blend=False: whole lines, w_j = 1 for j >= first_tip_station (an integer), 0 inboard.
    blend=True: first_tip_station s is fractional (1-based station index, as ``bem.circulation_peak_station``
    gives it).  Whole lines make the wake jump when s crosses an integer; the linear ramp
    w_j = clip(j - s + 1, 0, 1) is continuous but leaves a slope kink there (Table-1 rotor: C_T per degree
    0.00059 -> 0.00064 between 8 and 9 deg, where s crosses 8).  So the ramp is averaged over one station
    spacing: w_j = B(j - s + 1) with B(t) = 0 (t <= -1/2), (t + 1/2)^2 / 2 (t <= 1/2), 1 - (3/2 - t)^2 / 2
    (t <= 3/2), 1 beyond, continuously differentiable in s.  Two lines are blended, e.g. s = 8: lines 7 / 8 /
    9 get 1/8, 7/8, 1.
    The outermost line is always wholly on the tip law; None: that line only (no roll-up)."""
    w = np.zeros(n_stations)
    w[-1] = 1.0
    if first_tip_station is None:
        return w
    s = float(first_tip_station)
    if not (np.isfinite(s) and 0.0 <= s <= n_stations - 1):
        raise ValueError(f"first_tip_station must lie in [0, {n_stations - 1}], got {first_tip_station!r}")
    if not blend:
        if s != round(s):
            raise ValueError(f"first_tip_station {first_tip_station!r} is fractional: only blend=True blends lines")
        w[int(round(s)):] = 1.0
        return w
    t = np.arange(n_stations) - s + 1.0
    ramp = np.where(t <= -0.5, 0.0, np.where(t <= 0.5, 0.5 * (t + 0.5) ** 2,
                                             np.where(t <= 1.5, 1.0 - 0.5 * (1.5 - t) ** 2, 1.0)))
    return np.maximum(ramp, w)


def _rotate_z(vectors: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    out = vectors.copy()
    out[..., 0] = c * vectors[..., 0] - s * vectors[..., 1]
    out[..., 1] = s * vectors[..., 0] + c * vectors[..., 1]
    return out


def convect_markers(wake: WakeGeometry, marker_velocity: np.ndarray, *, relaxation: float = 0.5,
                    free_ages: int | None = None) -> WakeGeometry:
    """One relaxation sweep of the steady rotating-frame wake: dP/dpsi_w = V_ind(P) - z x P.

    marker_velocity : (n_blades, n_rows + 2, n_span + 1, 3) induced (inertial-frame) velocity at the current
    markers, per Omega R, in rotating-frame components.  Each trailed line is re-integrated from its
    trailing-edge point along the wake age with a trapezoidal induced displacement and the exact frame rotation
    -z x P, then blended with the old line: P <- P_old + relaxation (P_new - P_old).
    Markers older than ``free_ages`` keep the velocity of the last free age (a rigid far-wake continuation,
    avoiding the roll-up of the truncated wake end).  Returns the new WakeGeometry.
    """
    m_old = wake.markers
    vel = np.array(marker_velocity, dtype=float)
    n_age = m_old.shape[1]
    if free_ages is not None and free_ages < n_age:
        for a in range(free_ages, n_age):
            span = (a - free_ages + 1) * wake.dpsi           # age from the last free marker to marker a
            if free_ages == 1:
                span -= (1.0 - wake.kutta_fraction) * wake.dpsi
            vel[:, a] = _rotate_z(vel[:, free_ages - 1], -span)
    new = np.empty_like(m_old)
    new[:, 0] = m_old[:, 0]
    for a in range(n_age - 1):
        h = wake.kutta_fraction * wake.dpsi if a == 0 else wake.dpsi      # age step of this marker interval
        step = 0.5 * h * (vel[:, a] + _rotate_z(vel[:, a + 1], h))
        new[:, a + 1] = _rotate_z(new[:, a] + step, -h)
    return wake.with_markers(m_old + relaxation * (new - m_old))


def roll_up_lines(wake: WakeGeometry, trailed_strength: np.ndarray, first_line: float,
                  rollup_age: float, blend: bool = False) -> WakeGeometry:
    """Betz roll-up of a free wake: the trailed lines j >= first_line converge onto their vorticity centroid.

    trailed_strength : (n_span + 1,) circulation trailed by each line (the jump of the Kutta strength mu_K
    across the station, identical blades); the centroid C(a) = sum_j |g_j| P_j(a) / sum_j |g_j| of the lines
    j >= first_line is taken per blade and wake age (outboard of the circulation peak the g_j share one sign;
    |g| keeps the centroid inside the group if they do not), and each line is put at C + w(a) (P_j - C) with
    w = max(exp(-age / rollup_age), 1e-3), the offset law of the roll-up Landgrebe wake.  Lines inboard of
    first_line, and the far wake (moved rigidly with the last dynamic marker), are left alone.  blend=True
    (fractional first_line): each line belongs to the group with the share ``tip_law_weights`` gives it, its
    strength weighted by that share in the centroid and its move scaled by it, so the result is continuously
    differentiable in first_line.
    The lines outboard of the circulation peak then act as one tip vortex; left separate, filaments 0.01 R
    apart with a 0.05 c core orbit each other several times per radian of wake age, faster than the age step
    resolves, and the relaxation does not settle (Table-1 rotor at 8 deg: C_T 0.0023-0.0037 between sweeps).
    """
    strength = np.abs(np.asarray(trailed_strength, dtype=float))
    share = tip_law_weights(strength.size, first_line, blend=blend)
    first = int(np.flatnonzero(share > 0.0)[0])
    g = (share * strength)[first:]
    total = g.sum()
    if (share > 0.0).sum() < 2 or not total > 0.0:
        return wake
    m = wake.markers.copy()
    group = m[:, :, first:]
    centre = np.einsum("kajx,j->kax", group, g) / total
    weight = np.maximum(np.exp(-wake.ages / rollup_age), 1e-3)[None, :, None, None]
    rolled = centre[:, :, None] + weight * (group - centre[:, :, None])
    part = share[first:][None, None, :, None]
    m[:, :, first:] = np.where(part == 1.0, rolled, group + part * (rolled - group))
    return wake.with_markers(m)


def follow_trailing_edge(wake: WakeGeometry, te_points: np.ndarray, *, blend_age: float = np.deg2rad(30.0)) -> WakeGeometry:
    """Near wake that follows a moved trailing edge (THEORY §7 item 9): markers shift by the trailing-edge
    displacement, blended linearly from 1 at age 0 to 0 at ``blend_age`` (rad); the far wake is unchanged.

    te_points : (n_blades, n_span + 1, 3) new trailing-edge points.
    """
    shift = np.asarray(te_points, dtype=float) - wake.markers[:, 0]
    weight = np.clip(1.0 - wake.ages / blend_age, 0.0, 1.0)
    return wake.with_markers(wake.markers + weight[None, :, None, None] * shift[:, None])


def flat_wake(te_points: np.ndarray, *, direction: np.ndarray, row_length: float, n_rows: int,
              kutta_fraction: float = 1.0) -> WakeGeometry:
    """Planar wake for a translating wing: markers at te + age * direction with ages 0, f, 1 + f, 2 + f, ...
    (times row_length), i.e. a Kutta panel of length f U dt followed by rows of length U dt.

    te_points : (n_blades, n_span + 1, 3); direction : (3,) unit vector (downstream); row_length = U dt.
    kutta_fraction f: Katz & Plotkin (§13) put the newest shed vortex 0.2-0.3 U dt behind the trailing edge;
    f = 1 is the plain lattice.  ``dpsi`` of the result is the row length (time step with U = 1).
    """
    te = np.asarray(te_points, dtype=float)
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    ages = row_length * np.r_[0.0, kutta_fraction + np.arange(n_rows + 1)]
    markers = te[:, None, :, :] + ages[None, :, None, None] * d
    return WakeGeometry(markers=markers, dpsi=float(row_length), kutta_fraction=float(kutta_fraction))


def keep_clear_of_blades(wake: WakeGeometry, surface, clearance: float,
                         previous: WakeGeometry | None = None, margin: float | None = None,
                         own_age: float = np.pi) -> WakeGeometry:
    """Numerical safeguard of the free-wake relaxation: markers (from the third of each line on) inside a
    blade's planform (widened by ``clearance`` beyond the tip; not inboard of the root station) that come within
    ``clearance`` of its chord surface, or that crossed it since ``previous``, are put back at that distance on
    the side they came from (the side in ``previous`` when given).  The planform is widened chordwise by
    ``margin`` (default: half a chord) so that a panel between a marker ahead of the leading edge and one under
    the blade cannot cut through it.

    A blade's own markers younger than ``own_age`` (wake age in rad of azimuth, default half a revolution) are
    not checked against that blade: they are its near wake, leaving the trailing edge, and a marker can meet
    its own blade again only a revolution later.  (Before 2026-12-24 the rule was the marker index alone, so at
    fine steps, where the third marker lies within half a chord behind the trailing edge, the safeguard lifted
    each blade's own near wake 0.15 c off its chord plane.)  Markers of the other blades are checked at every
    age from the third marker on: blade k's wake reaches the following blade at age 2 pi / n_blades.

    Far-wake markers (if any) are not checked: they move rigidly with the last dynamic marker of their line.
    (Checking them too was tried: at zero thrust the undescended far-wake revolutions coincide, and pushing
    them all 0.15 c above the blades gave C_T = 0.088 on the C-T rotor at 0 deg.)  A wake panel crossing a
    body collocation point flips the potential there by its strength and ruins the
    solution; in potential flow the wake cannot pass through the blade, which a relaxation sweep does not
    guarantee.  surface : geometry.LiftingSurface (strip quarter-chord points, section frames, span axes).
    """
    m = wake.markers.copy()
    n_blades, n_ages, n_lines = m.shape[:3]
    pts = m[:, 2:].reshape(-1, 3)
    old = pts if previous is None else previous.markers[:, 2:].reshape(-1, 3)
    margin = 0.5 * surface.chord if margin is None else margin
    owner = np.repeat(np.arange(n_blades), (n_ages - 2) * n_lines)
    young = np.tile(np.repeat(wake.ages[2:] < own_age, n_lines), n_blades)
    for k in range(surface.n_blades):
        axis = surface.span_axis[k]
        span = pts @ axis
        j = np.clip(np.searchsorted(surface.stations, span) - 1, 0, surface.n_span - 1)
        inside_span = (span >= surface.stations[0]) & (span <= surface.stations[-1] + clearance)
        qc, chordwise, normal = surface.quarter_chord[k, j], surface.section_chordwise[k, j], surface.section_normal[k, j]
        xi = np.einsum("ij,ij->i", pts - qc, chordwise)
        eta = np.einsum("ij,ij->i", pts - qc, normal)
        eta_old = np.einsum("ij,ij->i", old - qc, normal)
        side = np.where(eta_old >= 0.0, 1.0, -1.0)
        in_planform = inside_span & (xi > -0.25 * surface.chord - margin) & (xi < 0.75 * surface.chord + margin)
        bad = in_planform & ((np.abs(eta) < clearance) | (np.sign(eta) != side)) & ~((owner == k) & young)
        if np.any(bad):
            pts[bad] += ((side[bad] * clearance - eta[bad])[:, None]) * normal[bad]
    m[:, 2:] = pts.reshape(m[:, 2:].shape)
    return wake.with_markers(m)
