"""Every Python snippet of the docs runs (issue 31: a doc can never drift from the code).

A page's ```python blocks run in order in one namespace, in a scratch directory that holds the
page's named TOML blocks (a block whose first line is ``# FILE.toml`` is saved as FILE.toml, as
tests/suite/docs.rs does for the page's ``gmsm`` commands). A block marked ``python,no_run``
needs what a test machine lacks (a cluster's scheduler) and is compiled only. Each script of
examples/python runs too.
"""

import os
import pathlib
import re
import runpy
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGES = sorted(
    [*ROOT.glob("docs/**/*.md"), ROOT / "README.md", ROOT / "python" / "README.md"],
    key=lambda p: str(p),
)
FENCE = re.compile(r"^( *)```([^\n]*)\n(.*?)^\1```", flags=re.S | re.M)


def blocks(text, lang):
    """(info string, code) of each fenced block whose info string starts with `lang`."""
    out = []
    for indent, info, body in FENCE.findall(text):
        if info.split(",")[0].strip() == lang:
            code = "\n".join(line[len(indent) :] for line in body.splitlines())
            out.append((info, code))
    return out


def pages_with_python():
    return [p for p in PAGES if blocks(p.read_text(), "python")]


@pytest.mark.parametrize("page", pages_with_python(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_python_snippet_of_the_page_runs(page, tmp_path, monkeypatch):
    text = page.read_text()
    for _, toml in blocks(text, "toml"):
        first = toml.splitlines()[0] if toml.strip() else ""
        if re.fullmatch(r"# [\w.-]+\.toml", first.strip()):
            (tmp_path / first.strip()[2:]).write_text(toml)
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__doc__"}
    for k, (info, code) in enumerate(blocks(text, "python")):
        compiled = compile(code, f"{page.relative_to(ROOT)} block {k + 1}", "exec")
        if "no_run" not in info:
            exec(compiled, namespace)


EXAMPLES = sorted((ROOT / "examples" / "python").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_every_python_example_runs(script, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # No arguments: each script writes its figures into the working directory, tmp_path.
    monkeypatch.setattr(sys, "argv", [str(script)])
    monkeypatch.setenv("MPLBACKEND", "Agg")
    runpy.run_path(str(script), run_name="__main__")
    assert os.getcwd() == str(tmp_path)


def test_the_python_reference_has_a_row_for_every_public_name():
    import gmsm
    from gmsm import plot

    text = (ROOT / "docs" / "reference" / "python.md").read_text()
    rows = "\n".join(line for line in text.splitlines() if line.startswith("|"))

    def listed(name):
        return re.search(rf"`{re.escape(name)}[`(.]", rows) is not None

    missing = [n for n in gmsm.__all__ if not listed(n)]
    missing += [f"plot.{n}" for n in plot.__all__ if not listed(f"plot.{n}")]
    assert not missing, f"docs/reference/python.md lacks {missing}"
