"""The student's answers as plain data: recorded inside the kernel, read back in the grader.

The grader's last cell in the student's kernel calls :func:`record`: it imports the homework's
module, calls the ``answer`` its ``HOMEWORK`` names at ``HOMEWORK.questions(seed)`` (:class:`~dqlesson.homework.spec.Homework`)
and writes what that returns as JSON, with what the audit hook refused, to a file in the
kernel's scratch folder. Once the kernel is gone, the grader reads the file with :func:`load`
(a regular file, not followed, at most :data:`MAX_RECORD` bytes, a well-formed envelope) and
judges the answers in its own process (``HOMEWORK.judge``). What the student's code does inside
its kernel therefore changes nothing but the numbers it answered with, and a record that is
malformed, too large or forged is a problem of that student's row.

The file holds ``{"homework": key, "seed": seed, "answers": {…}, "violations": […]}``.
"""
from __future__ import annotations

import importlib
import json
import os
import stat

__all__ = ["MAX_RECORD", "record", "load"]

#: Bytes the record file may have; a larger one is not read.
MAX_RECORD = 8_000_000


def record(namespace, seed, path, homework="dqlesson.homework.part1"):
    """Record the student's answers (run in the kernel by the grading cell) into the file ``path``.

    Parameters
    ----------
    namespace : dict
        The kernel's user namespace after the student's cells.
    seed : int
        The seed the grader drew for this submission.
    path : str
        The record file (JSON), in the kernel's own folder.
    homework : str
        The module whose ``HOMEWORK`` records the answers.
    """
    from . import guard
    plugged = importlib.import_module(homework).HOMEWORK
    module, function = plugged.answer.split(":")
    answer = getattr(importlib.import_module(module), function)
    data = {"homework": plugged.key, "seed": seed, "answers": answer(namespace, plugged.questions(seed)),
            "violations": guard.violations()[:10]}
    temporary = path + ".part"
    with open(temporary, "w", encoding="utf-8") as file:
        json.dump(data, file)
    os.replace(temporary, path)


def load(path, limit=MAX_RECORD):
    """The record in the file ``path``, or ``(None, why not)``.

    Parameters
    ----------
    path : str
        The record file.
    limit : int
        The most bytes it may have.

    Returns
    -------
    (dict, None) or (None, str)
        The record (``answers`` a dict, ``violations`` a list), or why there is none: not a
        regular file (opened without following a link and without blocking), too large, or
        not a well-formed record.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError as e:
        return None, f"the grading cell left no answers ({e.strerror})"
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            return None, "the answers file is not a regular file"
        if info.st_size > limit:
            return None, f"the answers file holds {info.st_size} bytes, more than the {limit} allowed"
        text = os.read(fd, limit + 1)
    finally:
        os.close(fd)
    try:
        data = json.loads(text.decode("utf-8"))
        if not (isinstance(data, dict) and isinstance(data.get("answers"), dict)
                and isinstance(data.get("violations"), list)):
            raise ValueError("not a record")
    except (ValueError, UnicodeDecodeError, RecursionError) as e:
        return None, f"the answers file is malformed ({type(e).__name__})"
    return data, None
