"""The README's five-line Python example runs and prints what it says (documentation examples are tests)."""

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
