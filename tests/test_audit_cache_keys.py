"""Audit tests of pipeline.cache: the code fingerprint is part of a key, floats keep their shortest round-trip
form (so two different numbers never share a key), and booleans stay JSON booleans (module docstring)."""

from __future__ import annotations

import json

import numpy as np

from pipeline.cache import canonical_json, stage_key


def test_key_changes_with_the_code_fingerprint():
    """"for physics stages, the fingerprint of the source code": editing the code gives a new key."""
    args = ("eigen", 1, {"n_modes": 4}, {"linearize": "k1"})
    keys = {stage_key(*args), stage_key(*args, code="a" * 64), stage_key(*args, code="b" * 64)}
    assert len(keys) == 3
    assert stage_key(*args, code="a" * 64) == stage_key(*args, code="a" * 64)


def test_floats_round_trip_exactly_and_neighbouring_floats_get_different_keys():
    values = [0.1, 1.0 / 3.0, 4.0, float(np.nextafter(4.0, 5.0)), 1e-300, 12345.678901234567, -2.5e-7]
    for x in values:
        assert json.loads(canonical_json(x)) == x
        assert canonical_json(x) == repr(x)
    assert stage_key("equilibrium", 1, {"pitch_deg": 4.0}) != \
        stage_key("equilibrium", 1, {"pitch_deg": float(np.nextafter(4.0, 5.0))})
    assert stage_key("equilibrium", 1, {"tol": 1e-10}) != stage_key("equilibrium", 1, {"tol": 1.0000001e-10})


def test_booleans_stay_booleans_and_never_share_a_key_with_integers():
    assert canonical_json({"a": True, "b": np.bool_(False), "c": 1}) == '{"a":true,"b":false,"c":1}'
    back = json.loads(canonical_json({"static_correction": True}))
    assert back["static_correction"] is True
    assert stage_key("eigen", 1, {"x": True}) != stage_key("eigen", 1, {"x": 1})
