"""docs/notebook.ipynb runs in a real Jupyter kernel and shows the derivation (nbclient)."""

from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")


def test_example_notebook_runs_and_shows_the_derivation():
    nb = nbformat.read(Path("docs/notebook.ipynb"), as_version=4)
    nbclient.NotebookClient(nb, timeout=60, kernel_name="python3", resources={
        "metadata": {"path": str(Path.cwd())}
    }).execute()
    cells = [c for c in nb.cells if c.cell_type == "code"]
    shown = cells[0].outputs[0]["data"]
    # The record's Markdown, with the lecture's exact answer (Q8: I = 0.62 + 3√2/10, clamped).
    assert "text/markdown" in shown
    assert "## Colour of point P" in shown["text/markdown"]
    assert r"\frac{3 \sqrt{2}}{10} + \frac{31}{50}" in shown["text/markdown"]
    args = cells[1].outputs[0]["data"]["text/plain"]
    assert "'I_L', '[1, 1, 1]'" in args and "3√2/10" in args
    # print() of the blue-light scene: the lecture's Q5, a yellow surface under blue is black.
    printed = "".join(o.get("text", "") for o in cells[2].outputs)
    assert "I = [0, 0, 0]" in printed
