"""docs/notebook.ipynb runs in a real Jupyter kernel started where Jupyter starts it (nbclient,
the working folder docs/) and shows the derivation and the record's documented attributes."""

import pytest

from conftest import ROOT

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = ROOT / "docs" / "notebook.ipynb"


def test_example_notebook_runs_in_its_own_folder_and_shows_the_derivation():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # shipped clean
    # As Jupyter, nbconvert and nbclient open it: the kernel starts in the notebook's folder,
    # where there is no problems/ folder.
    assert not (NOTEBOOK.parent / "problems").exists()
    nbclient.NotebookClient(nb, timeout=60, kernel_name="python3", resources={
        "metadata": {"path": str(NOTEBOOK.parent)}
    }).execute()
    cells = [c for c in nb.cells if c.cell_type == "code"]
    errors = [o for c in cells for o in c.outputs if o.output_type == "error"]
    assert errors == []
    shown = cells[0].outputs[0]["data"]
    # The record's Markdown, with the lecture's exact answer (Q8: I = 0.62 + 3√2/10, clamped).
    assert "text/markdown" in shown
    assert "## Colour of point P" in shown["text/markdown"]
    assert r"\frac{3 \sqrt{2}}{10} + \frac{31}{50}" in shown["text/markdown"]
    # r.I, r.I_unclamped and the exact form: [1, 1, 0] and 0.62 + 3√2/10 = 1.0442640687119285.
    values = cells[1].outputs[0]["data"]["text/plain"]
    assert values == ("((1.0, 1.0, 0.0),\n (1.0442640687119285, 1.0442640687119285, 0.0),\n"
                      " '[3√2/10 + 31/50, 3√2/10 + 31/50, 0]')")
    args = cells[2].outputs[0]["data"]["text/plain"]
    assert "'I_L', '[1, 1, 1]'" in args and "3√2/10" in args
    # print() of the blue-light scene: the lecture's Q5, a yellow surface under blue is black.
    printed = "".join(o.get("text", "") for o in cells[3].outputs)
    assert "I = [0, 0, 0]" in printed
