"""Stage ``flutter``: collective pitch at which one mode family's damping crosses zero.

Strip model -- config subset: rotor, structure, aero, mode (lag | flap | torsion), pitch_bracket_deg [deg]
(the swept range), n_scan; ``rotorcore.stability.flutter_onset``.

Panel model -- config subset: rotor, structure, aero, panel settings, method, n_modes, static_correction,
mode, pitch_grid_deg, pitch_xtol_deg (and for a wake on the band-limited basis: basis = "band_balanced",
band_per_rev, band_nodes); upstream ``eigen@<pitch>`` for every grid pitch. Re s of the first
root of the family (order 1) on the grid gives the first bracket where it goes from < 0 to >= 0; Brent's
method on the pitch then evaluates the whole chain (hover wake, equilibrium, linearisation, MROM basis of
that pitch's rigid geometry, roots) inside the bracket until the pitch is known to pitch_xtol_deg.

Dataset ``critical_pitch`` [rad] is NaN when the mode stays on one side of neutral stability over the whole
bracket (``meta["found"] = False``); panel runs also store ``grid_pitch`` [rad] and ``grid_real`` [per rev],
and, once Brent has run, ``evaluated_pitch`` / ``evaluated_real``.

Panel runs say in their meta how the onset was found: ``onset_bracket_deg`` (the narrowest pitch bracket of
the sign change the search holds) and ``onset_real_per_rev`` (Re s at its ends), and ``onset_kind``:
"crossing" when Re s goes through zero continuously, "jump" when it jumps across zero inside that bracket (see
``onset_kind``): the model itself changes there, e.g. the prescribed wake's roll-up rule (its first tip-law
station) and with it the wake-only spectrum and the modes a reduced wake keeps, or the continuation lands on
another root. A jump's critical pitch is where that model turns unstable, to pitch_xtol_deg, but no root
passes through neutral stability there; ``reason`` says so.  When the root continuation loses the root at a
pitch inside the bracket, the search stops there: ``critical_pitch`` is NaN, ``search_stopped`` is True,
``reason`` names the pitch and the bracket so far (the study runs to the end, lists it, and exits with status
3 as for an unconverged equilibrium).
"""

from __future__ import annotations

import math

import numpy as np

from . import StageOutput, importable
from . import is_available
from ._models import MODEL_MODULES, blade_and_aero, deg, strip_modules
from ._chain import CHAIN_MODULES
from ._wakes import BASIS_MODULES, equilibrium_chain, roots_output, wake_space


def first_root_real(s: np.ndarray, modes, order, family: str) -> float:
    """Re s [per rev] of the lowest root (order 1, Im s >= 0 preferred) of ``family``; NaN if absent."""
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    pick = [i for i in range(s.size) if modes[i] == family and int(np.atleast_1d(order)[i]) == 1]
    if not pick:
        return math.nan
    upper = [i for i in pick if s[i].imag >= 0.0] or pick
    return float(s[upper[0]].real)


class FlutterStage:
    name = "flutter"
    version = 2
    code_modules = ("pipeline.stages.flutter", "rotorcore.stability", *MODEL_MODULES, *CHAIN_MODULES,
                    *BASIS_MODULES)
    code_modules_by_model = strip_modules("pipeline.stages.flutter", "rotorcore.stability")
    units = {"critical_pitch": "rad", "grid_pitch": "rad", "grid_real": "per rev", "evaluated_pitch": "rad",
             "evaluated_real": "per rev"}

    def available(self) -> bool:
        return importable("rotorcore.stability", "flutter_onset")

    def compute(self, config, upstream) -> StageOutput:
        if config["aero"]["model"] == "panel3d":
            return self._panel(config, upstream)
        from rotorcore.stability import flutter_onset

        blade, aero = blade_and_aero(config)
        low, high = (deg(p) for p in config["pitch_bracket_deg"])
        onset = flutter_onset(blade, aero, config["mode"], (low, high), n_scan=config["n_scan"])
        value = math.nan if onset is None else float(onset)
        return StageOutput(arrays={"critical_pitch": np.asarray(value)}, meta={"found": onset is not None})


    @staticmethod
    def _panel(config, upstream) -> StageOutput:
        from scipy.optimize import brentq

        from rotorcore.aeroelastic3d import panel_roots
        from rotorcore.equilibrium import EquilibriumError

        family = config["mode"]
        grid = [float(p) for p in config["pitch_grid_deg"]]
        values = []
        for pitch in grid:
            art = upstream[f"eigen@{pitch:g}"]
            values.append(first_root_real(art.arrays["s"], art.meta.get("mode", []), art.arrays["order"], family)
                          if is_available(art) else math.nan)
        bracket = None
        for i in range(len(grid) - 1):
            a, b = values[i], values[i + 1]
            if math.isfinite(a) and math.isfinite(b) and a < 0.0 <= b:
                bracket = (grid[i], grid[i + 1], a, b)
                break
        arrays = {"grid_pitch": np.radians(grid), "grid_real": np.asarray(values, dtype=float)}
        if bracket is None:
            return StageOutput(arrays={**arrays, "critical_pitch": np.asarray(math.nan)},
                               meta={"found": False, "reason": "no stable-to-unstable crossing on the pitch grid"})
        low, high, f_low, f_high = bracket
        if f_high == 0.0:
            return StageOutput(arrays={**arrays, "critical_pitch": np.asarray(math.radians(high))},
                               meta={"found": True, "n_evaluations": 0, "onset_kind": "crossing",
                                     "onset_bracket_deg": [high, high], "onset_real_per_rev": [0.0, 0.0]})
        evaluated: dict[float, float] = {low: f_low, high: f_high}
        n_modes = int(config["n_modes"]) if config["method"] != "direct" else None

        def real_part(pitch_deg: float) -> float:
            if pitch_deg in evaluated:
                return evaluated[pitch_deg]
            try:
                blade, lin, basis = equilibrium_chain(config, pitch_deg, basis_n_modes=n_modes,
                                                      basis_kind=config.get("basis", config["method"]))
            except EquilibriumError as exc:
                raise RuntimeError(f"flutter search: no equilibrium at {pitch_deg:.4g} deg inside the bracket "
                                   f"[{low:g}, {high:g}] deg: {exc}") from exc
            space = wake_space(lin, config["method"], config["n_modes"], config["static_correction"], basis,
                               int(config.get("rotor", {}).get("n_blades", 1)))
            # only the family's first root is needed (it is followed on its own, as in the full set)
            try:
                found_roots = panel_roots(lin, blade, space, roots=[(family, 1)])
            except RuntimeError as exc:    # the continuation in the coupling lost the root
                raise _RootLost(pitch_deg, str(exc)) from exc
            roots_arrays, meta = roots_output(found_roots)
            value = first_root_real(roots_arrays["s"], meta["mode"], roots_arrays["order"], family)
            if not math.isfinite(value):
                raise RuntimeError(f"flutter search: no {family} root at {pitch_deg:.4g} deg")
            evaluated[pitch_deg] = value
            return value

        def searched() -> dict:
            order = sorted(evaluated)
            return {"evaluated_pitch": np.radians(order),
                    "evaluated_real": np.asarray([evaluated[p] for p in order])}

        try:
            crit = brentq(real_part, low, high, xtol=float(config["pitch_xtol_deg"]))
        except _RootLost as exc:
            lo, hi = sign_change(evaluated, low, high)
            note = (f"{exc.message} at {exc.pitch_deg:.4g} deg inside the bracket; the onset lies in "
                    f"[{lo:.4g}, {hi:.4g}] deg (Re s {evaluated[lo]:+.4f} -> {evaluated[hi]:+.4f} per rev)")
            return StageOutput(arrays={**arrays, "critical_pitch": np.asarray(math.nan), **searched()},
                               meta={"found": False, "search_stopped": True, "reason": note,
                                     "n_evaluations": len(evaluated) - 2,
                                     "onset_kind": "", "onset_bracket_deg": [lo, hi],
                                     "onset_real_per_rev": [evaluated[lo], evaluated[hi]]})
        if evaluated.get(crit) == 0.0:      # Brent landed on the zero itself
            lo = hi = crit
        else:
            lo, hi = sign_change(evaluated, low, high, near=crit)
        kind = onset_kind(evaluated[lo], evaluated[hi], f_low, f_high)
        meta = {"found": True, "n_evaluations": len(evaluated) - 2, "onset_kind": kind,
                "onset_bracket_deg": [lo, hi], "onset_real_per_rev": [evaluated[lo], evaluated[hi]]}
        if kind == "jump":
            meta["reason"] = (f"Re s jumps from {evaluated[lo]:+.4f} to {evaluated[hi]:+.4f} per rev between "
                              f"{lo:.4g} and {hi:.4g} deg: the root does not cross zero continuously (the model "
                              f"changes between them, e.g. the prescribed wake's roll-up station and with it the "
                              f"modes a reduced wake keeps, or the continuation lands on another root)")
        return StageOutput(arrays={**arrays, "critical_pitch": np.asarray(math.radians(crit)), **searched()},
                           meta=meta)


class _RootLost(Exception):
    def __init__(self, pitch_deg: float, message: str):
        super().__init__(f"{message} at {pitch_deg:g} deg")
        self.pitch_deg, self.message = pitch_deg, message


#: a final bracket holding more than this share of the grid bracket's change in Re s is a jump, not a crossing
JUMP_SHARE = 0.5


def sign_change(evaluated: dict[float, float], low: float, high: float, near: float | None = None):
    """The adjacent pair (p1, p2) of evaluated pitches in [low, high] with Re s < 0 at p1 and >= 0 at p2 -- the
    narrowest bracket the search holds -- nearest ``near`` (default: the first such pair)."""
    pts = sorted(p for p in evaluated if low <= p <= high)
    pairs = [(a, b) for a, b in zip(pts, pts[1:]) if evaluated[a] < 0.0 <= evaluated[b]]
    if not pairs:
        return low, high
    if near is None:
        return pairs[0]
    return min(pairs, key=lambda ab: min(abs(ab[0] - near), abs(ab[1] - near)))


def onset_kind(f_lo: float, f_hi: float, f_low: float, f_high: float) -> str:
    """``"crossing"`` when Re s changes continuously through zero, ``"jump"`` when the final bracket (a few
    pitch_xtol_deg wide) holds more than JUMP_SHARE of the change over the grid bracket (1-2 deg wide): a
    smooth root puts a share of about the bracket's width ratio there (0.01-0.02; a square-root branch near a
    root collision 0.1-0.15), a discontinuity nearly all of it."""
    change = f_high - f_low
    return "jump" if change > 0.0 and (f_hi - f_lo) > JUMP_SHARE * change else "crossing"


STAGE = FlutterStage()
