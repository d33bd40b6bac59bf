"""The course's Jupyter and Voilà configurations (tools/jupyter, tools/voila), loaded as the servers load
them: both send kernel messages without Nagle's delay."""
import pathlib

import pytest
from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection
from traitlets.config.loader import PyFileConfigLoader

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIGS = {"ServerApp": ROOT / "tools" / "jupyter" / "jupyter_server_config.py",
           "Voila": ROOT / "tools" / "voila" / "voila.py"}


def load(path):
    return PyFileConfigLoader(path.name, path=str(path.parent)).load_config()


@pytest.mark.parametrize("app", CONFIGS)
def test_both_servers_use_the_prompt_kernel_connection(app):
    connection = load(CONFIGS[app])[app].kernel_websocket_connection_class
    assert connection.__name__ == "PromptKernelConnection"
    assert issubclass(connection, ZMQChannelsWebsocketConnection) and connection is not ZMQChannelsWebsocketConnection


def test_the_connection_turns_nagle_off_before_it_connects(monkeypatch):
    connection = load(CONFIGS["ServerApp"]).ServerApp.kernel_websocket_connection_class
    calls = []

    class Handler:  # the websocket handler: set_nodelay(True) sets TCP_NODELAY on its socket (Tornado)
        def set_nodelay(self, value):
            calls.append(("set_nodelay", value))

    monkeypatch.setattr(ZMQChannelsWebsocketConnection, "connect", lambda self: calls.append("connect") or "nudged")
    made = connection.__new__(connection)  # no kernel manager: only the handler is read before super().connect()
    made._trait_values["websocket_handler"] = Handler()
    assert made.connect() == "nudged"
    assert calls == [("set_nodelay", True), "connect"]
