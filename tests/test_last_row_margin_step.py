"""The last-row decay search on fine steps (``rotorcore.mrom.stabilise_last_row``) and what its error says when a
margin cannot be met (``panel_aero.dynamic_system``).

Coarse Table-1 rotor (8 x 4 panels, 1-revolution wake, 0 deg collective, floored prescribed wake) at a 0.625 deg
step.  There the wake-only |z| falls at only 0.16-0.21 per unit of last-row decay (about 1 at the 5 deg step;
measured): |z| = 1.00119 / 0.99990 / 0.99902 / 0.99664 at decay 0.001 / 0.008 / 0.016 / 0.1.  The search that
assumed the one-for-one slope whenever the secant was shallower than -0.2 crawled and gave up after 12 steps
(|z| = 0.99957 at decay 0.0106); following the secant it meets the default 5e-4 in a few steps.
"""

import dataclasses
import math
import pickle

import numpy as np
import pytest

from rotorcore.aero.panel_aero import (DEFAULT_MARGIN, PanelSettings, dynamic_system, hover_wake, margin_at_step,
                                       step_margin_hint)
from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout
from rotorcore.mrom import LastRowMarginError, multipliers_near_one, stabilise_last_row, wake_only_system
from rotorcore.params import RotorParameters

STEP = math.radians(0.625)
SETTINGS = PanelSettings(n_chord=8, n_span=4, dpsi=STEP, n_revolutions=1.0, min_wake_thrust=2.5e-4)


@pytest.fixture(scope="module")
def fine_system():
    return hover_wake(RotorParameters(), SETTINGS, 0.0).model.system


def _radius(system, decay=None):
    if decay is not None:
        lay = system.layout
        system = DiscretePanelSystem(system.A11, system.A12, system.source_influence,
                                     WakeLayout(lay.n_strips, lay.n_rows, 1.0 - decay))
    return float(np.abs(multipliers_near_one(wake_only_system(system, dense_limit=0))).max())


def test_margin_at_step_keeps_the_rate_per_radian():
    assert PanelSettings().last_row_margin == DEFAULT_MARGIN
    assert margin_at_step(5e-4, math.radians(5.0)) == pytest.approx(5e-4, rel=1e-12)
    fine = margin_at_step(5e-4, STEP)
    assert fine == pytest.approx(5e-4 / 8, rel=1e-3)
    assert (1.0 - fine) ** 8 == pytest.approx(1.0 - 5e-4, rel=1e-12)   # eight fine steps decay as one 5 deg step
    assert step_margin_hint(5e-4, math.radians(5.0)) == "" == step_margin_hint(fine, STEP)
    assert "16 times" in step_margin_hint(5e-4, math.radians(0.3125))


def test_the_search_meets_the_default_margin_on_a_fine_step(fine_system):
    assert _radius(fine_system) > 1.001                       # unstable with the configured decay 1e-3
    out = stabilise_last_row(fine_system, margin=5e-4)
    assert out.max_abs_multiplier <= 1.0 - 5e-4
    assert _radius(out.system) == pytest.approx(out.max_abs_multiplier, abs=1e-12)
    # close to the smallest decay that does it: 90 % of the raise leaves the margin unmet
    assert _radius(fine_system, 1e-3 + 0.9 * (out.decay - 1e-3)) > 1.0 - 5e-4
    assert 0.008 < out.decay < 0.016
    # the margin scaled to the step needs less decay
    scaled = stabilise_last_row(fine_system, margin=margin_at_step(5e-4, STEP))
    assert 1e-3 < scaled.decay < out.decay


def test_a_margin_no_decay_meets_on_a_fine_step_is_reported_with_the_scaled_default(fine_system):
    """5e-3 (ten times the default) at 0.625 deg asks |z| <= 0.995; the largest decay allowed (0.05) leaves
    |z| near 0.9975, a stable wake: the error says so and names the margin that asks the default's rate."""
    with pytest.raises(LastRowMarginError) as failure:
        dynamic_system(fine_system, dataclasses.replace(SETTINGS, last_row_margin=5e-3))
    err = failure.value
    assert err.stable and err.target < err.max_abs_multiplier < 1.0 and err.decay == pytest.approx(0.05)
    text = str(err)
    assert "would exceed 0.05" in text and "stable (|z| < 1)" in text and "another reason" not in text
    assert "margin on |z| per time step" in text and "80.2 times what the default" in text
    assert "last_row_margin = 6.25e-05" in text
    # it crosses a process boundary whole (a stage's error on a dask worker)
    again = pickle.loads(pickle.dumps(err))
    assert str(again) == text and (again.max_abs_multiplier, again.decay, again.target) == (
        err.max_abs_multiplier, err.decay, err.target)
