"""The course's Jupyter configuration, read when JupyterLab (or Notebook 7) is started with
``JUPYTER_CONFIG_PATH=tools/jupyter`` from the repository's folder (the README's command).

* **The lesson opens itself**: the server serves the repository and its URL — the one it opens
  in the browser and the one it prints (``http://127.0.0.1:8888/lab/tree/notebooks/01_…ipynb?token=…``)
  — goes to notebook 01, not to the Launcher.
* **Saving keeps the pictures**: a notebook is saved without its widget views and widget state
  (Ctrl+S and autosave alike), so a saved notebook reopened without a kernel shows each panel's
  static picture and text (as the committed notebooks do), never "Error displaying widget: model
  not found". What the student typed and ran is saved as usual.
* **A slider's picture comes without a wait**: the kernel's websocket sends each message at once
  (``prompt_messages.py`` beside this file: Nagle's algorithm off), not 40 ms later.
* ``labconfig/page_config.json`` beside this file turns JupyterLab's news announcements off (the
  "Would you like to get notified about official Jupyter news?" toast over the panels).
"""
import os
import sys

#: The repository's folder (this file is tools/jupyter/jupyter_server_config.py).
COURSE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
#: The notebook the course opens with.
FIRST_LESSON = "notebooks/01_robot_control_basics.ipynb"
#: Output data a notebook is saved without: a widget view needs the kernel that made it.
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def save_without_widgets(model, **kwargs):
    """``ContentsManager.pre_save_hook``: drop the widget views from a notebook's outputs and its
    widget state from its metadata, in the model about to be written (the open page keeps them)."""
    if model.get("type") != "notebook" or not isinstance(model.get("content"), dict):
        return
    notebook = model["content"]
    notebook.get("metadata", {}).pop("widgets", None)
    for cell in notebook.get("cells", []):
        for output in cell.get("outputs", []) or []:
            data = output.get("data")
            if isinstance(data, dict) and data.pop(WIDGET_VIEW, None) is not None and not data:
                data["text/plain"] = "(an interactive panel: press Run All to show it again)"


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prompt_messages import PromptKernelConnection  # noqa: E402 - found beside this file

c = get_config()  # noqa: F821 - defined by traitlets when it loads this file
c.ServerApp.root_dir = COURSE
c.LabApp.default_url = f"/lab/tree/{FIRST_LESSON}"
c.ContentsManager.pre_save_hook = save_without_widgets
c.ServerApp.kernel_websocket_connection_class = PromptKernelConnection
