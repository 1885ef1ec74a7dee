#!/usr/bin/env python3
"""Executes a notebook afresh and writes it as a Markdown page with its outputs and figures.

    docs_notebook.py NOTEBOOK OUT_DIR CWD

The notebook runs with CWD as its working folder (the repository's root, where a reader starts
it); a cell that raises fails the build. OUT_DIR receives <name>.md and the figures it shows.
"""
import pathlib
import sys

import nbclient
import nbformat
from nbconvert import MarkdownExporter


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    notebook, out, cwd = (pathlib.Path(a) for a in sys.argv[1:])
    nb = nbformat.read(notebook, as_version=4)
    # A fixed kernel and a timeout per cell: the tutorial's longest cell, a certificate with its
    # worst-case search, takes a few seconds; 300 s leaves room for a loaded machine.
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(cwd)}}).execute()
    body, resources = MarkdownExporter().from_notebook_node(nb, resources={"output_files_dir": f"{notebook.stem}_files"})
    out.mkdir(parents=True, exist_ok=True)
    for name, data in resources.get("outputs", {}).items():
        path = out / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    (out / f"{notebook.stem}.md").write_text(body, encoding="utf-8")


if __name__ == "__main__":
    main()
