"""Stage keys: canonical, order-independent, sensitive to every input, never Python hash()."""

import subprocess
import sys

import numpy as np
import pytest

from pipeline.cache import canonical_json, stage_key


def test_canonical_json_sorts_keys_and_normalises_numpy():
    a = canonical_json({"b": np.float64(0.7), "a": [np.int64(1), (2, 3)], "c": np.array([1.5, 2.0])})
    b = canonical_json({"a": [1, [2, 3]], "c": [1.5, 2.0], "b": 0.7})
    assert a == b == '{"a":[1,[2,3]],"b":0.7,"c":[1.5,2.0]}'


def test_key_is_sha256_hex_and_independent_of_dict_order():
    k1 = stage_key("equilibrium", 1, {"pitch_deg": 4.0, "rotor": {"omega_v": 0.7, "omega_w": 1.15}},
                   {"influence": "ab"})
    k2 = stage_key("equilibrium", 1, {"rotor": {"omega_w": 1.15, "omega_v": 0.7}, "pitch_deg": 4.0},
                   {"influence": "ab"})
    assert k1 == k2 and len(k1) == 64 and int(k1, 16) >= 0


@pytest.mark.parametrize("change", ["name", "version", "config", "upstream"])
def test_key_changes_with_each_input(change):
    args = {"name": "eigen", "version": 1, "config": {"n_modes": 4}, "upstream": {"linearize": "k1"}}
    base = stage_key(args["name"], args["version"], args["config"], args["upstream"])
    changed = dict(args)
    changed[change] = {"name": "response", "version": 2, "config": {"n_modes": 5},
                       "upstream": {"linearize": "k2"}}[change]
    assert stage_key(changed["name"], changed["version"], changed["config"], changed["upstream"]) != base


def test_key_is_stable_across_processes():
    # hash() is salted per process; the key must not be
    code = ("from pipeline.cache import stage_key;"
            "print(stage_key('flutter', 1, {'mode': 'lag', 'bracket': [0.0, 15.0]}, {}))")
    keys = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
            for _ in range(2)}
    assert keys == {stage_key("flutter", 1, {"mode": "lag", "bracket": [0.0, 15.0]}, {}) + "\n"}


def test_non_finite_numbers_are_rejected():
    with pytest.raises(ValueError, match="non-finite"):
        stage_key("equilibrium", 1, {"pitch_deg": float("nan")})
