"""The audit hook in a submission's kernel: friendly messages for writes, reads, programs and
signals the grader does not allow. It is no fence: the fence is the sandbox
(:mod:`~dqgrade.sandbox`), and the verdict is computed outside the kernel
(:mod:`~dqgrade.record`).

The grader's kernel run (:mod:`dqgrade.run`) sends :func:`install` as a cell before the
student's cells; what it refused is recorded with the answers and shown in the student's row
("refused: …"). This module imports only the standard library, so that installing it costs
nothing and loads nothing of the student's.

The guard (:func:`install`) is an audit hook (:func:`sys.addaudithook`, which code cannot
remove once it is added) and resource limits:

- writing, creating, renaming, removing or changing a file outside the submission's own
  folder is refused with :class:`PermissionError` and recorded, and so is reading the other
  submissions;
- starting a program (``subprocess``, ``os.system``, ``os.exec*``, ``fork``) or signalling
  another process (the grader, say) is refused and recorded;
- the size of a file it writes and the memory it takes are bounded (``RLIMIT_FSIZE``,
  ``RLIMIT_AS``), so a runaway loop fails with ``OSError``/``MemoryError`` instead of filling
  the disk or the machine.

An audit hook is no sandbox against code written to escape it (``ctypes`` can call the C
library directly, ``gc`` reaches its closure): it catches the mistakes and the naive attempts,
with a message that says what is not allowed. Without the sandbox (``--no-sandbox``) it is all
there is: grade only trusted work that way.
"""
from __future__ import annotations

import os
import sys

__all__ = ["install", "violations"]

#: Flags of an ``open`` that may change a file.
_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_APPEND | os.O_CREAT | os.O_TRUNC

#: Audit events that change the file at some of their arguments: event -> (positions, verb).
_PATH_EVENTS = {
    **{event: ((0,), event[3:]) for event in (
        "os.remove", "os.rmdir", "os.mkdir", "os.truncate", "os.chmod", "os.chown", "os.utime", "os.chflags",
        "os.lchflags", "os.setxattr", "os.removexattr", "os.mkfifo", "os.mknod")},
    "shutil.rmtree": ((0,), "rmtree"),
    "os.rename": ((0, 1), "rename"),
    "os.link": ((1,), "link"),
    "os.symlink": ((1,), "symlink"),
    "sqlite3.connect": ((0,), "opening a database"),
}

#: Audit events that start a program.
_PROGRAM_EVENTS = ("subprocess.Popen", "os.system", "os.exec", "os.posix_spawn", "os.spawn", "os.fork",
                   "os.forkpty", "pty.spawn")

_state = {"violations": [], "installed": False}


def violations():
    """What the guard refused so far, in order: a list of short texts."""
    return list(_state["violations"])


def _resolve(path):
    """An absolute path with the links resolved, or None for a file descriptor or bad input."""
    if isinstance(path, int) or path is None:
        return None
    try:
        path = os.fsdecode(os.fspath(path))
    except TypeError:
        return None
    return os.path.realpath(path)


def install(root, hidden=(), file_size=None, memory=None):
    """Fence this process into ``root``: writes elsewhere, programs and signals are refused.

    Parameters
    ----------
    root : str
        The submission's own folder (its scratch copy): the only place it may change files.
    hidden : sequence of str, optional
        Folders it may not even read (the folder of all submissions, the grader's output).
    file_size, memory : int, optional
        Limits in bytes for one written file and for the address space.
    """
    if _state["installed"]:
        return
    _state["installed"] = True
    inside = os.path.realpath(root)
    hidden = tuple(os.path.realpath(h) for h in hidden)
    devices = ("/dev/null",)
    own_pid = os.getpid()
    record = _state["violations"]

    def within(path, folder):
        return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)

    def refuse(what):
        if what not in record:
            record.append(what)
        raise PermissionError(f"dqgrade: {what} is not allowed while grading")

    def check_change(path, verb):
        resolved = _resolve(path)
        if resolved is not None and not within(resolved, inside) and resolved not in devices:
            refuse(f"{verb} {resolved} (outside its folder)")

    def hook(event, args):
        if event == "open":
            path, _, flags = args
            resolved = _resolve(path)
            if resolved is None:
                return
            if any(within(resolved, h) for h in hidden) and not within(resolved, inside):
                refuse(f"reading {resolved} (another submission or the grader's files)")
            if flags & _WRITE_FLAGS:
                check_change(path, "writing")
        elif event in _PATH_EVENTS and args and args[0] != ":memory:":
            positions, verb = _PATH_EVENTS[event]
            for position in positions:
                check_change(args[position], verb)
        elif event in _PROGRAM_EVENTS:
            refuse(f"starting a program ({event})")
        elif event in ("os.kill", "os.killpg") and (event == "os.killpg" or args[0] != own_pid):
            refuse("signalling the grader" if args[0] == os.getppid() else "signalling another process")

    sys.addaudithook(hook)
    try:
        import resource
    except ImportError:   # not on Unix: no limits to set
        return
    for limit, value in ((getattr(resource, "RLIMIT_FSIZE", None), file_size),
                         (getattr(resource, "RLIMIT_AS", None), memory)):
        if limit is not None and value:
            soft, hard = resource.getrlimit(limit)
            value = value if hard == resource.RLIM_INFINITY else min(value, hard)
            resource.setrlimit(limit, (value, hard))
