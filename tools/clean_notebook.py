#!/usr/bin/env python3
# Usage: python tools/clean_notebook.py NOTEBOOK.ipynb ...  (after nbconvert --execute --inplace)
"""Make an executed notebook fit to commit: drop the widget views and widget state from its saved
outputs (the panels' static PNG and text stay, so pages without a kernel show the figures, not
'model not found'), drop the per-cell execution timestamps, join a cell's adjacent prints to one
stream (the kernel splits them where its buffer happened to flush, differently from run to run),
and name one kernel for the course."""
import sys

import nbformat

KERNEL = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}

for path in sys.argv[1:]:
    nb = nbformat.read(path, as_version=4)
    nb.metadata.pop("widgets", None)
    nb.metadata["kernelspec"] = KERNEL
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        joined = []
        for out in cell.get("outputs", []):
            out.get("data", {}).pop("application/vnd.jupyter.widget-view+json", None)
            if (out.get("output_type") == "stream" and joined and joined[-1].get("output_type") == "stream"
                    and joined[-1]["name"] == out["name"]):
                joined[-1]["text"] += out["text"]
            else:
                joined.append(out)
        if cell.cell_type == "code":
            cell.outputs = joined
    nbformat.write(nb, path)
