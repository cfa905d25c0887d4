"""The reduced-wake basis of the ``mrom`` stage, and of the flutter search that rebuilds it between grid pitches
(one function, so that both build the same basis).

``BASIS_BUILD_MODULES`` is its code, for the cache keys of the stages that call it.
"""

from __future__ import annotations

from ._panel import build_basis

BASIS_BUILD_MODULES = ("pipeline.stages._eigenbasis", "rotorcore.mrom_resolvent")


def stage_basis(wake, method: str, n_modes: int, n_blades: int, phasing: str | None):
    """method "auto" (the sweep's ``mrom``, the paper's eigenmodes): the n_modes leading modes by
    ``rotorcore.mrom_resolvent.resolvent_eigenbasis`` for a dense-size wake and at most a quarter of its modes
    (the same modes as the dense decomposition in about a third of its time; it falls back to it when a mode
    does not resolve), else ``rotorcore.mrom.wake_eigenbasis`` ("auto": dense, or shift-invert for a long
    wake); "balanced" and the explicit eigenbasis methods as ``_panel.build_basis``."""
    if method == "auto":
        from rotorcore.mrom import DENSE_WAKE_LIMIT

        if wake.n_wake <= DENSE_WAKE_LIMIT and 4 * int(n_modes) <= wake.n_wake:   # more: the dense one
            from rotorcore.mrom_resolvent import resolvent_eigenbasis

            return resolvent_eigenbasis(wake, int(n_modes), n_blades=int(n_blades))
    return build_basis(wake, method, n_modes, n_blades, phasing)
