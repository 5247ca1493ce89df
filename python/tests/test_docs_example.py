"""The Mackey-Glass example of docs/python.md, run from the document itself."""
import contextlib
import io
import re

from conftest import SOURCE_DIR


def example_block():
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    section = text.split("## Example: Mackey-Glass", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_mackey_glass_example_reaches_the_stated_nrmse():
    code = example_block()
    assert len(code.strip().splitlines()) <= 18
    out = io.StringIO()
    namespace = {}
    with contextlib.redirect_stdout(out):
        exec(compile(code, "docs/python.md", "exec"), namespace)
    print(out.getvalue().strip())
    assert out.getvalue().strip() == "NRMSE 0.027"  # the value docs/python.md states
    assert namespace["nrmse"] < 0.04
