"""The Python examples of the READMEs run, and their assertions hold."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def python_blocks(path):
    text = path.read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


@pytest.mark.parametrize("readme", ["README.md", "naff-py/README.md"])
def test_readme_python_examples_run(readme):
    path = ROOT / readme
    if not path.exists():
        pytest.skip(f"{readme} is not beside the tests (an installed copy)")
    blocks = python_blocks(path)
    assert blocks, f"{readme} has no python example"
    scope = {}
    for block in blocks:  # one namespace: later blocks use the names of earlier ones
        exec(compile(block, str(path), "exec"), scope)
