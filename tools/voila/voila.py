"""Voilà's configuration for the course's app (Voilà 0.5): read when voila is started with
``--Voila.config_file_paths=tools/voila`` (the README's command, from the repository's folder).

* Cells tagged ``voila-hide`` are left out of the app: exercises to type into, "Run All"
  prose — what an app user, who cannot edit or run cells, cannot use. A notebook keeps them.
* Kernel messages are sent at once (``tools/jupyter/prompt_messages.py``: Nagle's algorithm off
  on the kernel's websocket), as in the course's JupyterLab.
* Notebook 7's Lab extension is not loaded: it fails to load inside Voilà 0.5.13 (console
  error RUNTIME-012, voila-dashboards/voila#1514) and adds nothing to a dashboard.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "jupyter"))
from prompt_messages import PromptKernelConnection  # noqa: E402 - in tools/jupyter

#: The tag that leaves a cell (markdown or code) out of the Voilà app.
HIDDEN_TAG = "voila-hide"


def hide_tagged_cells(request_handler, notebook, cwd):
    """Voilà's prelaunch hook: the notebook without its cells tagged ``voila-hide`` (run before
    the kernel starts, at every page load; the notebook's file is not changed)."""
    notebook.cells = [cell for cell in notebook.cells if HIDDEN_TAG not in cell.get("metadata", {}).get("tags", [])]
    return notebook


c = get_config()  # noqa: F821 - defined by traitlets when it loads this file
c.VoilaConfiguration.prelaunch_hook = hide_tagged_cells
c.VoilaConfiguration.extension_denylist = ["@jupyter-notebook/lab-extension"]
c.Voila.kernel_websocket_connection_class = PromptKernelConnection
