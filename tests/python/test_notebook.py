"""examples/notebooks/tutorial.ipynb runs from the repository's root as a reader runs it (the manual
shows it as `make docs` executed it): no cell raises, the run ends as the paper's Sec. IV-A does, and
the figure and the certificate and margins cells show something."""

import nbclient
import nbformat


def test_the_tutorial_notebook_runs(source):
    nb = nbformat.read(source / "examples" / "notebooks" / "tutorial.ipynb", as_version=4)
    # 300 s a cell: the longest, the certificate with its worst-case search, takes seconds.
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(source)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    # Sec. IV-A: the run ends pressing with F_dx = 18 N (the paper's, not read from the notebook).
    assert "ok final F_x = 18.000000000 N" in text
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 2  # Fig. 5 and the margins map
