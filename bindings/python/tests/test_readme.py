"""The README's first solve runs and prints what its comments say."""
import contextlib
import io
import re
from pathlib import Path


def test_first_solve():
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    code = re.search(r"## Python: first solve\n\n```python\n(.*?)```", readme, re.S).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    lines = out.getvalue().splitlines()
    assert lines[0] == "4 4" and "ii [2.0, 2.0, 2.0]" in lines
    assert lines[-1] == "coincident_rays - the rays of image_points[0] and image_points[1] coincide"
