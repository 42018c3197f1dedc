"""The README's Python session runs as written (from a folder that has examples/)."""
import contextlib
import io
import os
import pathlib
import re

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def test_the_readme_session_runs(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    section = text[text.index("\n## Python\n"):]
    section = section[:section.index("\n## ", 1)]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    lines = out.getvalue().splitlines()
    assert "['hot'] ['stir', 'press']" in lines
    assert lines[lines.index("['hot'] ['stir', 'press']") + 1:][:3] == [
        "stir ok", "stir ok", "press ok"]
