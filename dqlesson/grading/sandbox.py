"""The operating-system sandbox each submission's kernel runs in: bubblewrap and prlimit.

:func:`command` wraps a kernel's command line in ``bwrap`` (Debian package ``bubblewrap``):
its own user, network, PID, IPC, UTS and cgroup namespaces (``--unshare-all``: no network, no
other process visible or signalable), no capabilities, the whole system read-only
(``--ro-bind / /``), an empty private ``/tmp``, empty folders over the submissions, the
grader's output and any other folder named hidden, only the submission's own scratch folder
writable, a clean environment, a session of its own, and death with the grader. Inside,
``prlimit`` sets CPU time, address space, file size and process count limits as hard limits,
so that the student's code cannot raise them. The kernel is reached through IPC sockets in the
scratch folder (the connection file's transport ``ipc``).

:func:`available` tries a tiny sandbox once; the grader refuses to run without one unless it
is told to grade trusted work without it.
"""
from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys

__all__ = ["PACKAGE", "available", "command"]

#: The Debian package that provides ``bwrap``.
PACKAGE = "bubblewrap"


@functools.lru_cache(maxsize=1)
def available():
    """``None`` if a bubblewrap sandbox can be made here, else why not (a sentence naming the package)."""
    bwrap = shutil.which("bwrap")
    if bwrap is None or shutil.which("prlimit") is None:
        return (f"bubblewrap is not installed (no `bwrap` on PATH): install the Debian package {PACKAGE} "
                f"(`apt-get install {PACKAGE}`)")
    try:
        done = subprocess.run([bwrap, "--ro-bind", "/", "/", "--unshare-all", "--unshare-user", "--cap-drop", "ALL",
                               "--die-with-parent", "--new-session", "true"],
                              capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"bubblewrap ({PACKAGE}) cannot run here: {e}"
    if done.returncode != 0:
        return (f"bubblewrap ({PACKAGE}) is installed but cannot make a sandbox here "
                f"(unprivileged user namespaces disabled?): {done.stderr.strip()[:200]}")
    return None


def _within(path, folder):
    path, folder = os.path.realpath(path), os.path.realpath(folder)
    return path == folder or path.startswith(folder.rstrip("/") + "/")


def command(argv, scratch, environment, hidden=(), *, cwd, cpu, memory, file_size, processes):
    """``argv`` wrapped in bwrap and prlimit.

    Parameters
    ----------
    argv : list of str
        The kernel's command line.
    scratch : path
        The submission's own folder: the only one the kernel sees writable (it holds its
        working folder, its home and its connection file).
    environment : dict
        The kernel's whole environment.
    hidden : sequence of path
        Files (shown empty) and folders replaced by empty ones inside — except a folder that
        holds dqlesson or this Python, which the kernel needs (the submissions, the batch's scratch folder
        with the other kernels' sockets, the grader's output, the course's solutions);
        ``/tmp`` always is.
    cwd : path
        The kernel's working folder (inside ``scratch``).
    cpu : int
        Seconds of CPU time.
    memory, file_size : int
        Bytes: the address space, and the largest file it may write.
    processes : int
        Processes and threads of its user.

    Returns
    -------
    list of str
    """
    scratch = os.path.realpath(scratch)
    wrapped = ["bwrap", "--ro-bind", "/", "/", "--dev", "/dev", "--proc", "/proc", "--tmpfs", "/tmp"]
    needed = [os.path.dirname(os.path.dirname(os.path.abspath(__file__))), sys.prefix, sys.base_prefix,
              os.path.dirname(os.path.realpath(sys.executable)),
              *(p for p in environment.get("PYTHONPATH", "").split(os.pathsep) if p)]
    wrapped += [arg for p in needed if _within(p, "/tmp") for arg in ("--ro-bind-try", p, p)]
    for path in hidden:        # the own folder is bound afterwards, so it shows even inside a hidden one
        path = os.path.realpath(path)
        if os.path.isfile(path):
            wrapped += ["--ro-bind", "/dev/null", path]
        elif os.path.isdir(path) and not any(_within(n, path) for n in needed):
            wrapped += ["--tmpfs", path]
    wrapped += ["--bind", scratch, scratch, "--chdir", os.path.realpath(cwd),
                "--unshare-all", "--unshare-user", "--uid", "1000", "--gid", "1000", "--cap-drop", "ALL",
                "--die-with-parent", "--new-session", "--clearenv"]
    for name, value in sorted(environment.items()):
        wrapped += ["--setenv", name, value]
    limits = ["prlimit", f"--cpu={int(cpu)}", f"--as={int(memory)}", f"--fsize={int(file_size)}",
              f"--nproc={int(processes)}", "--"]
    return [*wrapped, "--", *limits, *argv]
