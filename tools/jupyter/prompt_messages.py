"""Kernel messages reach the page as soon as they are sent: the course's kernel websocket sets
``TCP_NODELAY`` (imported by ``jupyter_server_config.py`` beside this file and by
``tools/voila/voila.py``).

jupyter_server never calls Tornado's ``set_nodelay`` on a kernel's websocket, so Nagle's algorithm
holds back every small message written while the one before it is not yet acknowledged, and the
browser acknowledges late (Linux's delayed ACK: 40 ms). A slider move's reply is several small
messages in a row (the kernel's "busy", the widget's echo, the new picture, "idle"), so each move
waited about 40 ms on nothing: from the Enter to the new picture decoded in Chromium, the floor of
``tools/bench_click.py`` (an Image widget swapping two PNGs encoded beforehand) took 58–60 ms
with the server's default and 29–31 ms with this class.
"""
from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection


class PromptKernelConnection(ZMQChannelsWebsocketConnection):
    """jupyter_server's kernel websocket connection, with Nagle's algorithm off on its socket."""

    def connect(self):
        self.websocket_handler.set_nodelay(True)
        return super().connect()
