#!/usr/bin/env python3
# Usage: python tools/strip_widget_views.py NOTEBOOK.ipynb  (after nbconvert --execute --inplace)
"""Drop widget views and widget state from a notebook's saved outputs (the panels' static PNG
and text stay), so that pages without a kernel show the static figures, not 'model not found'."""
import sys, nbformat
path = sys.argv[1]
nb = nbformat.read(path, as_version=4)
nb.metadata.pop("widgets", None)
for cell in nb.cells:
    for out in cell.get("outputs", []):
        out.get("data", {}).pop("application/vnd.jupyter.widget-view+json", None)
nbformat.write(nb, path)
