"""The operating-system sandbox each submission's kernel runs in: bubblewrap and prlimit, default deny.

:func:`command` wraps a kernel's command line in ``bwrap`` (Debian package ``bubblewrap``).
The kernel's filesystem is built from nothing, and holds only what it names:

- read-only: ``/usr`` (the system's programs and libraries, and the ``/bin``, ``/lib``…
  links into it), the interpreter's installation (``sys.base_prefix``) and the venv
  (``sys.prefix``), a handful of ``/etc`` files the C library reads (:data:`ETC`), the
  grading copy of the package (:func:`grading_copy`: dqlesson's own files without the
  homework's withheld modules, no ``.git``, tests, notebooks or course, and of this grader only
  the two modules the kernel runs, :data:`KERNEL_MODULES`) at :data:`PACKAGE_DIR`,
  and the submission's files at :data:`SUBMISSION_DIR`;
- the kernel's own connection folder (its connection file and IPC sockets), at the same path as
  outside, so that the grader reaches it; nothing else of the grader's scratch folder;
- size-capped tmpfs (``--size``): the home and working folder :data:`HOME` (the submission is
  copied there before the kernel starts), ``/tmp``, and ``/dev/shm``; ``/dev`` holds only
  ``null zero full random urandom tty`` and, like the root, is read-only; ``/proc`` is the sandbox's own.

There is no ``/run``, no home of anybody, no other checkout, no socket file but the kernel's
own. The kernel gets its own user, network, PID, IPC, UTS and cgroup namespaces
(``--unshare-all``), may not make more user namespaces (``--disable-userns``), has no
capabilities, a clean environment, a session of its own, and dies with the grader. Inside,
``prlimit`` sets CPU time, address space, file size and process count as hard limits.

:func:`available` tries a tiny sandbox once (with every option :func:`command` uses); the
grader refuses to run without one unless told to grade trusted work without it.
:func:`check_limits` refuses limits the grader's own cannot hold (a child cannot get more than
its parent's hard limit).
"""
from __future__ import annotations

import compileall
import functools
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

__all__ = ["PACKAGE", "HOME", "PACKAGE_DIR", "SUBMISSION_DIR", "available", "check_limits", "command",
           "grading_copy"]

#: The Debian package that provides ``bwrap``.
PACKAGE = "bubblewrap"
#: The kernel's home (a size-capped tmpfs) and, in it, its working folder.
HOME = "/home/student"
#: Where the grading copy of the package is (read-only; the kernel's ``PYTHONPATH``).
PACKAGE_DIR = "/opt/grading"
#: Where the submission's files are, read-only (copied into the working folder at start).
SUBMISSION_DIR = "/opt/submission"
#: The ``/etc`` files bound (when they exist): name lookup tables the C library reads.
ETC = ("/etc/ld.so.cache", "/etc/localtime", "/etc/nsswitch.conf")
#: The devices of ``/dev`` (bwrap's ``--dev`` set), besides a sized ``/dev/shm``.
DEVICES = ("null", "zero", "full", "random", "urandom", "tty")
#: Bytes of ``/dev/shm``.
SHM_SIZE = 1 << 20
#: The top-level folders of the package never copied for grading, and suffixes of files kept.
_NOT_COPIED = {"__pycache__", ".git", "tests", "notebooks", "course"}
_KEPT_SUFFIXES = (".py", ".json", ".txt", ".typed", ".cfg", ".csv")
#: Options a bwrap must know for :func:`command`.
_OPTIONS = ("--disable-userns", "--size", "--remount-ro")


def _bwrap_help(bwrap):
    done = subprocess.run([bwrap, "--help"], capture_output=True, text=True, timeout=30)
    return done.stdout + done.stderr


@functools.lru_cache(maxsize=1)
def available():
    """``None`` if a bubblewrap sandbox can be made here, else why not (a sentence naming the package)."""
    bwrap = shutil.which("bwrap")
    if bwrap is None or shutil.which("prlimit") is None:
        return (f"bubblewrap is not installed (no `bwrap` on PATH): install the Debian package {PACKAGE} "
                f"(`apt-get install {PACKAGE}`)")
    try:
        missing = [o for o in _OPTIONS if o not in _bwrap_help(bwrap)]
        if missing:
            return (f"bubblewrap ({PACKAGE}) is too old: it has no {', '.join(missing)} "
                    f"(the fence needs bubblewrap 0.8 or later)")
        done = subprocess.run([bwrap, *_system_binds(), "--size", "65536", "--tmpfs", "/tmp", "--unshare-all",
                               "--unshare-user", "--disable-userns", "--cap-drop", "ALL", "--die-with-parent",
                               "--new-session", "true"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"bubblewrap ({PACKAGE}) cannot run here: {e}"
    if done.returncode != 0:
        return (f"bubblewrap ({PACKAGE}) is installed but cannot make a sandbox here "
                f"(unprivileged user namespaces disabled?): {done.stderr.strip()[:200]}")
    return None


def check_limits(memory, file_size, processes, cpu):
    """Raise ``RuntimeError`` naming the limit when this process's own cannot hold a kernel's.

    A kernel's limits are set by ``prlimit`` below the grader's hard limits; a grader started
    under ``ulimit -v 2000000`` (say) could not give a kernel 4 GiB, and would grade nobody.

    Parameters
    ----------
    memory, file_size : int
        Bytes of address space and of the largest file a kernel gets.
    processes : int
        Processes and threads of its user.
    cpu : float
        Seconds of CPU time of one kernel.
    """
    wanted = (("address space (ulimit -v)", resource.RLIMIT_AS, int(memory), "bytes"),
              ("file size (ulimit -f)", resource.RLIMIT_FSIZE, int(file_size), "bytes"),
              ("processes (ulimit -u)", resource.RLIMIT_NPROC, int(processes), "processes"),
              ("CPU time (ulimit -t)", resource.RLIMIT_CPU, int(cpu), "seconds"))
    for name, which, value, unit in wanted:
        soft, hard = resource.getrlimit(which)
        if hard != resource.RLIM_INFINITY and hard < value:
            raise RuntimeError(f"refusing to grade: this process's hard limit of {name} is {hard} {unit}, below the "
                               f"{value} {unit} each kernel is given; raise it or lower the kernels' limit")


def _system_binds():
    """bwrap arguments for the system's programs and libraries: ``/usr`` and its links."""
    args = ["--ro-bind", "/usr", "/usr"]
    for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    return args


def _within(path, folder):
    path, folder = os.path.realpath(path), os.path.realpath(folder)
    return path == folder or path.startswith(folder.rstrip("/") + "/")


def _module_path(root, dotted):
    """The file or folder of the module ``dotted`` under ``root`` (which holds its top package)."""
    parts = dotted.split(".")
    folder = Path(root).joinpath(*parts)
    return folder if folder.is_dir() else folder.with_suffix(".py")


#: The grader's modules the student's kernel imports (the guard and the answers' reply): the
#: grading copy holds these files of dqgrade, under an empty ``dqgrade/__init__.py``.
KERNEL_MODULES = ("dqgrade.guard", "dqgrade.record")


def grading_copy(target, withheld=(), extra=()):
    """Copy the installed dqlesson for grading into ``target``: its source files only, without
    the modules ``withheld``; the grader's :data:`KERNEL_MODULES`; and each module of ``extra``
    (its file only, e.g. an instructor's own homework module) with empty ``__init__.py`` files
    for its packages. The copy is then compiled once, here: its kernels read it read-only and
    write no bytecode, so each would otherwise compile every module it imports anew.

    Parameters
    ----------
    target : path
        An empty folder (the kernel's ``PYTHONPATH``).
    withheld : sequence of str
        Dotted names of dqlesson's modules or packages left out (a package with its submodules).
    extra : sequence of str
        Dotted names of modules outside dqlesson that the kernel imports.

    Returns
    -------
    pathlib.Path
        ``target``.

    Raises
    ------
    ValueError
        If a withheld name is not a module of dqlesson.
    """
    import dqlesson  # the package's folder: the grader runs from the same install
    source = Path(dqlesson.__file__).resolve().parent
    target = Path(target)
    left_out = set()
    for name in withheld:
        if not (isinstance(name, str) and (name == "dqlesson" or name.startswith("dqlesson."))) or name == "dqlesson":
            raise ValueError(f"withheld must name modules of dqlesson (dotted, e.g. 'dqlesson.planar'), got {name!r}")
        left_out.add(_module_path(source.parent, name).resolve())
    stack = [(source, target / "dqlesson")]
    while stack:
        folder, into = stack.pop()
        into.mkdir(parents=True, exist_ok=True)
        for entry in sorted(folder.iterdir()):
            if entry.name in _NOT_COPIED or entry.name.startswith(".") or entry.resolve() in left_out:
                continue
            if entry.is_dir() and not entry.is_symlink():
                stack.append((entry, into / entry.name))
            elif entry.is_file() and entry.suffix in _KEPT_SUFFIXES:
                shutil.copyfile(entry, into / entry.name)
    for name in (*KERNEL_MODULES, *extra):
        if name.split(".")[0] == "dqlesson":
            continue
        import importlib.util  # find_spec of a withheld module outside dqlesson
        spec = importlib.util.find_spec(name)
        if spec is None or not spec.origin or not os.path.isfile(spec.origin):
            raise ValueError(f"no module {name!r} to copy for grading")
        parts = name.split(".")
        for depth in range(1, len(parts)):
            package = target.joinpath(*parts[:depth])
            package.mkdir(parents=True, exist_ok=True)
            (package / "__init__.py").touch()
        destination = target.joinpath(*parts[:-1], f"{parts[-1]}.py")
        if os.path.basename(spec.origin) == "__init__.py":
            destination = target.joinpath(*parts, "__init__.py")
            destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(spec.origin, destination)
    compileall.compile_dir(str(target), quiet=2)
    return target


def _installed_elsewhere(bound):
    """dqlesson's installed folder when it lies inside one of the ``bound`` trees (a regular,
    not editable, install in the venv): it is then covered by an empty folder."""
    import dqlesson  # the installed folder of the package the grader runs from
    installed = os.path.dirname(os.path.realpath(dqlesson.__file__))
    return [installed] if any(_within(installed, b) for b in bound) else []


def command(argv, connection, environment, *, package, submission, cpu, memory, file_size, processes,
            disk, tmp):
    """``argv`` wrapped in bwrap and prlimit, in a filesystem that holds only what it names.

    Parameters
    ----------
    argv : list of str
        The kernel's command line (run with the working folder ``HOME/work``).
    connection : path
        The kernel's own connection folder (its connection file and IPC sockets), bound
        writable at the same path; nothing else of the grader's is visible.
    environment : dict
        The kernel's whole environment.
    package : path
        The grading copy (:func:`grading_copy`), bound read-only at :data:`PACKAGE_DIR`.
    submission : path or None
        The submission's files, bound read-only at :data:`SUBMISSION_DIR`.
    cpu : int
        Seconds of CPU time.
    memory, file_size : int
        Bytes: the address space, and the largest file it may write.
    processes : int
        Processes and threads of its user.
    disk, tmp : int
        Bytes of the home tmpfs (which holds the working folder) and of ``/tmp``: memory of the
        machine's, counted toward the submission's (see :class:`~dqgrade.run.Limits`).

    Returns
    -------
    list of str
    """
    connection = os.path.realpath(connection)
    python = [os.path.realpath(p) for p in {sys.prefix, sys.base_prefix}]
    wrapped = ["bwrap", "--unshare-all", "--unshare-user", "--disable-userns", "--uid", "1000", "--gid", "1000",
               "--cap-drop", "ALL", "--die-with-parent", "--new-session", "--clearenv", *_system_binds()]
    for path in ETC:
        wrapped += ["--ro-bind-try", path, path]
    wrapped += ["--proc", "/proc", "--dir", "/dev"]
    for device in DEVICES:
        wrapped += ["--dev-bind", f"/dev/{device}", f"/dev/{device}"]
    wrapped += ["--size", str(SHM_SIZE), "--tmpfs", "/dev/shm",
                "--size", str(int(tmp)), "--tmpfs", "/tmp",
                "--size", str(int(disk)), "--tmpfs", HOME, "--dir", f"{HOME}/work"]
    # Python after the tmpfs folders: a venv under /tmp (a CI clone's) is bound into the fresh /tmp, not hidden by it
    for p in sorted(python):
        if not _within(p, "/usr"):
            wrapped += ["--ro-bind", p, p]
    for installed in _installed_elsewhere(["/usr", *python]):
        wrapped += ["--tmpfs", installed, "--remount-ro", installed]
    wrapped += ["--ro-bind", os.path.realpath(package), PACKAGE_DIR]
    if submission is not None:
        wrapped += ["--ro-bind", os.path.realpath(submission), SUBMISSION_DIR]
    wrapped += ["--bind", connection, connection, "--remount-ro", "/", "--chdir", f"{HOME}/work"]
    for name, value in sorted(environment.items()):
        wrapped += ["--setenv", name, value]
    limits = ["prlimit", f"--cpu={int(cpu)}", f"--as={int(memory)}", f"--fsize={int(file_size)}",
              f"--nproc={int(processes)}", "--"]
    return [*wrapped, "--", *limits, *argv]
