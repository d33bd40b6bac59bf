"""The homeworks the class grader can judge: each a :class:`~dqlesson.homework.spec.Homework`.

:data:`HOMEWORKS` holds the course's own, by key: the ``HOMEWORK`` of each module of
:data:`BUILT_IN` (``dqlesson.homework.part1`` to ``part4``). :func:`find_homework` also takes the name of any importable module holding a
``HOMEWORK``, so that an instructor's own homework plugs in without changing dqlesson::

    python -m dqgrade SUBMISSIONS --homework part2 --out grades.csv
    python -m dqgrade SUBMISSIONS --homework mycourse.homework4 --out grades.csv

>>> sorted(HOMEWORKS)[0], HOMEWORKS["part1"].notebook
('part1', '02_homework.ipynb')
>>> find_homework("part1")[0]
'dqlesson.homework.part1'
"""
from __future__ import annotations

import importlib
from pathlib import Path

from dqlesson.homework.spec import Homework

__all__ = ["BUILT_IN", "HOMEWORKS", "MODULES", "find_homework", "course_notebooks"]

#: The repository's folder of notebooks, when dqlesson runs from a checkout.
NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"

#: The course's homework modules, in the order of the course.
BUILT_IN = ("dqlesson.homework.part1", "dqlesson.homework.part2", "dqlesson.homework.part3",
            "dqlesson.homework.part4")


def _homework_of(module_name):
    """``HOMEWORK`` of the module ``module_name``, checked; None if there is no such module."""
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as e:
        if e.name is not None and (module_name + ".").startswith(e.name + "."):   # the module itself is
            return None                                                       # absent, not what it imports
        raise
    homework = getattr(module, "HOMEWORK", None)
    if not isinstance(homework, Homework):
        raise TypeError(f"{module_name}.HOMEWORK must be a dqlesson.homework.spec.Homework, "
                        f"got {type(homework).__name__}")
    return homework


def _discover():
    modules, homeworks = {}, {}
    for name in BUILT_IN:
        homework = _homework_of(name)
        if homework is not None:
            if homework.key in homeworks:
                raise ValueError(f"two homeworks have the key {homework.key!r}: {modules[homework.key]} and {name}")
            modules[homework.key], homeworks[homework.key] = name, homework
    return modules, homeworks


#: ``{key: module name}`` and ``{key: Homework}`` of the course's homeworks, in the order of the course.
MODULES, HOMEWORKS = _discover()


def find_homework(name):
    """The homework called ``name``, and the module that holds it.

    Parameters
    ----------
    name : str
        A key of :data:`HOMEWORKS` (``"part1"``), or the dotted name of an importable module
        whose ``HOMEWORK`` is a :class:`~dqlesson.homework.spec.Homework`.

    Returns
    -------
    (str, Homework)
        The module's name (the student's kernel imports it to record the answers) and its
        ``HOMEWORK``.

    Raises
    ------
    ValueError
        If ``name`` is neither a key nor such a module (the message lists the keys).
    TypeError
        If the module's ``HOMEWORK`` is no Homework.
    """
    if name in HOMEWORKS:
        return MODULES[name], HOMEWORKS[name]
    homework = _homework_of(name) if isinstance(name, str) and all(p.isidentifier() for p in name.split(".")) else None
    if homework is None:
        raise ValueError(f"no homework {name!r}: expected one of {', '.join(HOMEWORKS)}, or the name of a module "
                         f"holding a HOMEWORK")
    return name, homework


def course_notebooks(homework):
    """Where a course homework's notebooks are in the repository's checkout.

    Parameters
    ----------
    homework : Homework
        One of :data:`HOMEWORKS`.

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The exercise, ``notebooks/NOTEBOOK``, and its solution,
        ``notebooks/solutions/STEM_solution.ipynb`` (either may be absent outside a checkout).

    >>> [p.relative_to(NOTEBOOKS).as_posix() for p in course_notebooks(HOMEWORKS["part1"])]
    ['02_homework.ipynb', 'solutions/02_homework_solution.ipynb']
    """
    return NOTEBOOKS / homework.notebook, NOTEBOOKS / "solutions" / f"{Path(homework.notebook).stem}_solution.ipynb"
