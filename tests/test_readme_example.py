"""The README's Python examples run and print what they say (documentation examples are tests)."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs():
    text = README.read_text()
    section = text.split("## Python API", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    flap, lag, torsion_deg, lag_damping = map(float, out.getvalue().split())
    assert 0.03 < flap < 0.06 and -0.02 < lag < 0 and torsion_deg < 0 and lag_damping > 0


def test_readme_3d_example_runs_and_its_reduced_wake_follows_the_direct_one():
    """The second example (the 3-D chain, coarse): every first root of the direct wake and of MROM-20 is
    printed; at 11 deg the blade is stable, the flap root heavily damped, and the paper's MROM-20 keeps the
    frequencies within 5 % (measured 2026-12-24: lag / flap / torsion 0.6 / 2.5 / 4.8 % off at this coarse
    panelling, so the bound is a regression check of the example, not the issue's 2 % criterion, which the
    studies' panelling is judged by; its damping is what MROM-20 misses: README, "Reduced wakes")."""
    section = README.read_text().split("## Python API", 1)[1]
    code = re.findall(r"```python\n(.*?)```", section, re.S)[1]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    roots = {}
    for line in out.getvalue().splitlines():
        name, mode, real, imag = line.split()
        roots[name, mode] = complex(float(real), float(imag))
    assert set(roots) == {(n, m) for n in ("direct", "MROM-20") for m in ("lag", "flap", "torsion")}
    for (name, mode), s in roots.items():
        assert s.real < 0, (name, mode, s)
        assert abs(s.imag - roots["direct", mode].imag) < 0.05 * roots["direct", mode].imag, (name, mode, s)
    assert -roots["direct", "flap"].real > 0.1          # the flap root carries the aerodynamic damping
    assert 1.0 < roots["direct", "lag"].imag < 1.6      # near the rotating lag frequency (omega_v 1.2, coupled)
