"""Surface panelling of lifting bodies: NACA 00xx rotor blades (N_b, pitch, precone, deflection) and test wings.

Nondimensionalisation: lengths by the rotor radius R (for a test wing: by whatever unit the chord is given in).
Frame: the rotating blade frame of ``rotorcore`` (x radial, y towards the leading edge, z up along Omega);
blade k of N_b is the blade-0 surface rotated by 2 pi k / N_b about +z.

Panel ordering (per blade, blades stacked blade-major):
    surface panel (strip j, chordwise i) -> j * n_chord + i, with i = 0 the lower trailing-edge panel, running
    along the lower surface to the leading edge and back along the upper surface, i = n_chord - 1 the upper
    trailing-edge panel; then (closed ends only) n_chord/2 root-cap panels and n_chord/2 tip-cap panels.
Corner order: the right-hand normal (c2 - c0) x (c3 - c1) points out of the body (into the fluid).  That is
the reverse of ``kernels.panel_set``'s order (its normal is (c3 - c1) x (c2 - c0)): build panel sets from
these corners as ``panel_set(bem.oriented(corners))``, or the normals point into the body.  The cap
panels next to the leading and trailing edges are triangles stored as quadrilaterals with one repeated corner.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

import numpy as np

Profile = Union[None, float, np.ndarray, Callable[[np.ndarray], np.ndarray]]

NACA4_CLOSED_TE = (0.2969, -0.1260, -0.3516, 0.2843, -0.1036)


def naca00_half_thickness(chord_fraction: np.ndarray, thickness_ratio: float = 0.12) -> np.ndarray:
    """Half thickness / chord of a symmetric NACA 4-digit section with the closed-trailing-edge last coefficient.

    chord_fraction : (n,) in [0, 1] (0 leading edge).  Returns (n,) z_t / c, zero at both ends.
    """
    xi = np.asarray(chord_fraction, dtype=float)
    a0, a1, a2, a3, a4 = NACA4_CLOSED_TE
    return 5.0 * thickness_ratio * (a0 * np.sqrt(xi) + a1 * xi + a2 * xi**2 + a3 * xi**3 + a4 * xi**4)


def cosine_chord_fractions(n_half: int) -> np.ndarray:
    """(n_half + 1,) cosine-clustered chord fractions from the leading edge (0) to the trailing edge (1)."""
    return 0.5 * (1.0 - np.cos(np.pi * np.arange(n_half + 1) / n_half))


def tip_clustered_stations(root: float, tip: float, n_span: int) -> np.ndarray:
    """(n_span + 1,) radial stations from root to tip, half-cosine clustered towards the tip."""
    t = np.arange(n_span + 1) / n_span
    return root + (tip - root) * np.sin(0.5 * np.pi * t)


def both_ends_clustered_stations(left: float, right: float, n_span: int) -> np.ndarray:
    """(n_span + 1,) spanwise stations, full-cosine clustered towards both ends (wing tips)."""
    t = np.arange(n_span + 1) / n_span
    return left + (right - left) * 0.5 * (1.0 - np.cos(np.pi * t))


@dataclass(frozen=True)
class LiftingSurface:
    """Panelled surface of one or more identical lifting bodies (blades), all blades stacked.

    corners        : (N, 4, 3)          panel corners, right-hand normal outward
    n_blades, n_chord, n_span : ints    n_chord panels around a section (even), n_span strips per blade
    n_cap          : int                cap panels per blade (n_chord at closed ends, 0 if open)
    stations       : (n_span + 1,)      spanwise station coordinate (radius x for a blade, undeformed)
    chord          : float              chord length
    chord_fraction : (N,)               undeformed x/c of the panel's chordwise midpoint (nan on caps)
    is_upper       : (N,) bool          panel lies on the upper (suction at positive pitch) surface
    strip          : (N,) int           strip index j within its blade (-1 on caps)
    blade          : (N,) int           blade index
    upper_te, lower_te : (n_blades, n_span) int   global indices of the trailing-edge panels per strip
    te_points      : (n_blades, n_span + 1, 3)    trailing-edge points at the stations
    quarter_chord  : (n_blades, n_span, 3)        quarter-chord (pitch axis) point at each strip midpoint
    section_normal : (n_blades, n_span, 3)        unit normal to the chord line (up at zero pitch)
    section_chordwise : (n_blades, n_span, 3)     unit vector from leading to trailing edge
    span_axis      : (n_blades, 3)                unit spanwise (radial) axis of each blade
    """

    corners: np.ndarray
    n_blades: int
    n_chord: int
    n_span: int
    n_cap: int
    stations: np.ndarray
    chord: float
    chord_fraction: np.ndarray
    is_upper: np.ndarray
    strip: np.ndarray
    blade: np.ndarray
    upper_te: np.ndarray
    lower_te: np.ndarray
    te_points: np.ndarray
    quarter_chord: np.ndarray
    section_normal: np.ndarray
    section_chordwise: np.ndarray
    span_axis: np.ndarray

    @property
    def n_panels(self) -> int:
        return self.corners.shape[0]

    @property
    def panels_per_blade(self) -> int:
        return self.n_chord * self.n_span + self.n_cap

    @property
    def strip_mid(self) -> np.ndarray:
        """(n_span,) spanwise coordinate of the strip midpoints."""
        return 0.5 * (self.stations[1:] + self.stations[:-1])

    @property
    def strip_width(self) -> np.ndarray:
        """(n_span,) strip widths."""
        return np.diff(self.stations)

    def surface_index(self, blade: int) -> np.ndarray:
        """(n_span, n_chord) global indices of one blade's surface (non-cap) panels."""
        base = blade * self.panels_per_blade
        return base + np.arange(self.n_span * self.n_chord).reshape(self.n_span, self.n_chord)

    @property
    def kutta_strip_count(self) -> int:
        return self.n_blades * self.n_span


def _profile_at(profile: Profile, stations: np.ndarray) -> np.ndarray:
    """Evaluate a deflection profile (None, scalar, array at stations, or callable of x) at the stations."""
    if profile is None:
        return np.zeros_like(stations)
    if callable(profile):
        return np.asarray(profile(stations), dtype=float) * np.ones_like(stations)
    arr = np.asarray(profile, dtype=float)
    if arr.ndim == 0:
        return np.full_like(stations, float(arr))
    if arr.shape != stations.shape:
        raise ValueError(f"deflection array must have shape {stations.shape} (one value per station), got {arr.shape}")
    return arr


def _rot_x(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(np.shape(angle) + (3, 3))
    out[..., 0, 0] = 1.0
    out[..., 1, 1], out[..., 1, 2] = c, -s
    out[..., 2, 1], out[..., 2, 2] = s, c
    return out


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _precone(beta: float) -> np.ndarray:
    """Rotation that lifts the +x axis towards +z by beta (flap-up positive)."""
    c, s = np.cos(beta), np.sin(beta)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _surface_from_sections(stations, pitch, lead, flap, chord, n_chord, thickness_ratio, closed_ends,
                           n_blades, precone, azimuth_offsets):
    """Build the stacked LiftingSurface from per-station section pitch and translation (all blades identical)."""
    if n_chord < 4 or n_chord % 2:
        raise ValueError(f"n_chord must be an even number >= 4, got {n_chord}")
    n_half = n_chord // 2
    n_span = stations.size - 1
    xi = cosine_chord_fractions(n_half)
    zt = naca00_half_thickness(xi, thickness_ratio)
    # section points: lower TE -> LE -> upper TE (n_chord + 1 points, first and last coincide)
    xi_loop = np.concatenate([xi[::-1], xi[1:]])
    z_loop = chord * np.concatenate([-zt[::-1], zt[1:]])
    y_loop = chord * (0.25 - xi_loop)
    local = np.stack([np.zeros_like(y_loop), y_loop, z_loop], axis=-1)            # (n_chord+1, 3)
    rot = _rot_x(pitch)                                                            # (ns+1, 3, 3)
    grid = np.einsum("sab,kb->ska", rot, local)
    grid[..., 0] += stations[:, None]
    grid[..., 1] += lead[:, None]
    grid[..., 2] += flap[:, None]                                                  # (ns+1, nc+1, 3)

    a, b = grid[:-1, :-1], grid[:-1, 1:]
    c, d = grid[1:, 1:], grid[1:, :-1]
    surf = np.stack([a, b, c, d], axis=2).reshape(-1, 4, 3)                        # strip-major
    blocks = [surf]
    if closed_ends:
        def cap(g):
            lower = g[: n_half + 1]                      # TE -> LE along the lower surface
            upper = g[n_chord - np.arange(n_half + 1)]   # TE -> LE along the upper surface
            return np.stack([lower[:-1], lower[1:], upper[1:], upper[:-1]], axis=1)
        tip = cap(grid[-1])
        root = cap(grid[0])[:, ::-1]
        blocks += [root, tip]
    blade0 = np.concatenate(blocks, axis=0)
    n_cap = n_chord if closed_ends else 0

    cone = _precone(precone)
    mid_frac = 0.5 * (xi_loop[:-1] + xi_loop[1:])
    n_per = blade0.shape[0]
    corners, te_pts, qc, nrm, chw, axis = [], [], [], [], [], []
    sec_n = np.einsum("sab,b->sa", _rot_x(0.5 * (pitch[1:] + pitch[:-1])), np.array([0.0, 0.0, 1.0]))
    sec_c = np.einsum("sab,b->sa", _rot_x(0.5 * (pitch[1:] + pitch[:-1])), np.array([0.0, -1.0, 0.0]))
    qc0 = np.stack([0.5 * (stations[1:] + stations[:-1]), 0.5 * (lead[1:] + lead[:-1]),
                    0.5 * (flap[1:] + flap[:-1])], axis=-1)
    for k in range(n_blades):
        rot_k = _rot_z(azimuth_offsets[k]) @ cone
        corners.append(blade0 @ rot_k.T)
        te_pts.append(grid[:, 0] @ rot_k.T)
        qc.append(qc0 @ rot_k.T)
        nrm.append(sec_n @ rot_k.T)
        chw.append(sec_c @ rot_k.T)
        axis.append(rot_k[:, 0])

    strip0 = np.concatenate([np.repeat(np.arange(n_span), n_chord), -np.ones(n_cap, dtype=int)])
    frac0 = np.concatenate([np.tile(mid_frac, n_span), np.full(n_cap, np.nan)])
    upper0 = np.concatenate([np.tile(np.arange(n_chord) >= n_half, n_span), np.zeros(n_cap, dtype=bool)])
    base = np.arange(n_blades)[:, None] * n_per
    return LiftingSurface(
        corners=np.concatenate(corners, axis=0),
        n_blades=n_blades, n_chord=n_chord, n_span=n_span, n_cap=n_cap,
        stations=stations.copy(), chord=float(chord),
        chord_fraction=np.tile(frac0, n_blades),
        is_upper=np.tile(upper0, n_blades),
        strip=np.tile(strip0, n_blades),
        blade=np.repeat(np.arange(n_blades), n_per),
        upper_te=base + np.arange(n_span)[None, :] * n_chord + n_chord - 1,
        lower_te=base + np.arange(n_span)[None, :] * n_chord,
        te_points=np.stack(te_pts), quarter_chord=np.stack(qc),
        section_normal=np.stack(nrm), section_chordwise=np.stack(chw), span_axis=np.stack(axis),
    )


def rotor_blades(*, n_blades: int = 2, chord: float = np.pi / 40, root_cutout: float = 0.1,
                 collective: float = 0.0, precone: float = 0.0, n_chord: int = 28, n_span: int = 10,
                 thickness_ratio: float = 0.12, closed_ends: bool = True,
                 lead: Profile = None, flap: Profile = None, twist: Profile = None,
                 stations: np.ndarray | None = None) -> LiftingSurface:
    """Panelled rectangular untwisted rotor blades (NACA 00xx), radius 1, pitched about the quarter chord.

    chord, root_cutout : per R.   collective, precone : rad (nose-up, flap-up positive).
    lead v(x), flap w(x) (per R) and twist phi(x) (rad, nose-up) deform every blade identically; each is None,
    a scalar, an (n_span + 1,) array at the stations, or a callable of x (per R).  The section is rotated by
    collective + phi about the quarter-chord line and then translated by (0, v, w); slope rotations of the
    section plane (v', w') are second order for the surface shape and are not applied.
    Spanwise stations are tip-clustered (``tip_clustered_stations``) unless given.
    """
    if stations is None:
        stations = tip_clustered_stations(root_cutout, 1.0, n_span)
    stations = np.asarray(stations, dtype=float)
    pitch = collective + _profile_at(twist, stations)
    return _surface_from_sections(stations, pitch, _profile_at(lead, stations), _profile_at(flap, stations),
                                  chord, n_chord, thickness_ratio, closed_ends, n_blades, precone,
                                  2.0 * np.pi * np.arange(n_blades) / n_blades)


def rectangular_wing(*, aspect_ratio: float = 6.0, alpha: float = 0.0, chord: float = 1.0, n_chord: int = 28,
                     n_span: int = 10, thickness_ratio: float = 0.12, closed_ends: bool = True) -> LiftingSurface:
    """Rectangular untwisted NACA 00xx wing, span along x in [-A c/2, A c/2], leading edge towards +y.

    The wing flies towards +y (same layout as a rotor blade); alpha (rad) is the nose-up pitch about the quarter
    chord, which is the angle of attack for a flight velocity U y-hat.  Stations are clustered to both tips.
    """
    half = 0.5 * aspect_ratio * chord
    stations = both_ends_clustered_stations(-half, half, n_span)
    pitch = np.full_like(stations, alpha)
    zero = np.zeros_like(stations)
    return _surface_from_sections(stations, pitch, zero, zero, chord, n_chord, thickness_ratio, closed_ends,
                                  1, 0.0, [0.0])
