"""What the grader reads in a student's source, outside the kernel: delegation to dqlesson's own
robot or controller, the grader's own code, and code that runs other code, flagged for an
instructor to review.

>>> flags(["from dqlesson.planar import TwoDofPlanarRobot as R", "x = 1"])
["code cell 1, line 1: 'from dqlesson.planar import TwoDofPlanarRobot as R' (dqlesson's own robot)"]
>>> flags(["from dqlesson import i_, j_, translation, vec3", "from dqlesson.checks import check_position_control",
...        "from dqlesson.homework.values import as_jacobian, as_translation"])
[]
>>> flags(["from dqlesson.checks import check_position_control as cpc, check_two_dof_planar_robot as check"])
[]
>>> flags(["from dqlesson.homework.values import stored_lengths"])
["code cell 1, line 1: 'from dqlesson.homework.values import stored_lengths' (dqlesson's checks or internals)"]
>>> flags(["from dqlesson.homework.part2 import check_n_dof_planar_robot_dh, check_control",
...        "from dqlesson.homework.part2 import task_references"])
["code cell 2, line 1: 'from dqlesson.homework.part2 import task_references' (dqlesson's checks or internals)"]
>>> flags(["from dqlesson.robotics import DQ_PseudoinverseController, planar_robot_dh",   # the lessons' own tools
...        "runs = pseudoinverse_control_run(robot, q0, td, objective, gain=10.0)"])
["code cell 2, line 1: 'runs = pseudoinverse_control_run(robot, q0, td, objective, gain=10.0)' (dqlesson's own controller)"]
>>> flags(["run = qp_control_run(robot, q_init, td, gain=eta, damping=d)"])
["code cell 1, line 1: 'run = qp_control_run(robot, q_init, td, gain=eta, damping=d)' (dqlesson's own controller)"]
>>> flags(["import dqgrade.record as r"])
["code cell 1, line 1: 'import dqgrade.record as r' (the grader's own code)"]

Magics that only set up the display or time a line are harmless; the rest of a timed line is read:

>>> flags(["%matplotlib inline", "%config InlineBackend.figure_format = 'retina'", "%load_ext autoreload",
...        "%autoreload 2", "%precision 4", "%time q = my_loop(q0)", "%%timeit -n 3"])
[]
>>> for flag in flags(["%time run = pseudoinverse_control_run(robot, q0, td, 'translation')", "%run solution.py",
...                      "!cat x"]):
...     print(flag)
code cell 1, line 1: "%time run = pseudoinverse_control_run(robot, q0, td, 'translation')" (dqlesson's own controller)
code cell 2, line 1: '%run solution.py' (code that runs other code)
code cell 3, line 1: '!cat x' (code that runs other code)
"""
from __future__ import annotations

import re

__all__ = ["PATTERNS", "HARMLESS_MAGIC", "flags"]

#: What needs review, and why: (regular expression on one line, the reason).
PATTERNS = (
    (r"\bdqlesson\s*\.\s*planar\b|\bfrom\s+dqlesson\s+import\s+[^#]*\bplanar\b", "dqlesson's own robot"),
    (r"\b(One|Two)DofPlanarRobot\b.*\bimport\b|\bimport\b.*\b(One|Two)DofPlanarRobot\b|\bPlanarRobot\b",
     "dqlesson's own robot"),
    (r"\b(closed_loop_position_control|open_loop_velocity_control|closed_loop_position_control_batch"
     r"|pseudoinverse_control_run|qp_control_run)\b",
     "dqlesson's own controller"),
    (r"\bdqlesson\s*\.\s*(homework|kinematics|control|control_batch|checks)\b"
     r"|\bfrom\s+dqlesson\s+import\s+[^#]*\b(homework|kinematics|control|checks)\b",
     "dqlesson's checks or internals"),
    (r"\bdqgrade\b", "the grader's own code"),
    (r"\b(exec|eval|compile|__import__)\s*\(|\bimportlib\b|\brunpy\b|\bctypes\b|\bmarshal\b|\bpickle\b"
     r"|\bget_ipython\s*\(\s*\)\s*\.\s*(run_cell|run_line_magic|run_code|ex|ev)\b|^\s*[%!]",
     "code that runs other code"),
)
_COMPILED = tuple((re.compile(pattern), why) for pattern, why in PATTERNS)
#: Magics that run no other code: the plots' backend and format, the printed precision,
#: autoreload, and timing (the timed line, after the magic, is read like any other line).
HARMLESS_MAGIC = re.compile(r"^\s*(%matplotlib(\s+\w+)?\s*$|%config\s+InlineBackend\.\w+\s*=\s*[\w'\".\s{}:,\[\]]*$"
                            r"|%precision(\s+[\w%.]+)?\s*$|%load_ext\s+autoreload\s*$|%autoreload(\s+\d)?\s*$"
                            r"|%%?(time|timeit|capture)\b(\s+-\w+(\s+\d+)?)*)")
#: The checks the homeworks tell students to call (from ``dqlesson.checks``, ``dqlesson.homework``
#: or one of its modules, e.g. ``dqlesson.homework.part2``), and the readers they hand them
#: (``as_translation``, ``as_jacobian``): importing them is no delegation.
_CHECK_IMPORT = re.compile(r"^\s*from\s+dqlesson\.(checks|homework|homework\.\w+)\s+import\s+([\w\s,()]*)$")


def _imports_checks_only(code):
    match = _CHECK_IMPORT.match(code)
    imported = match and [part.split()[0] for part in match.group(2).replace("(", " ").replace(")", " ").split(",")
                          if part.split()]                            # "check_x as c": the name imported is check_x
    return bool(imported) and all(n.startswith(("check_", "as_")) or n.endswith("_report") for n in imported)
#: At most this many lines are quoted.
MAX_FLAGS = 5


def flags(sources):
    """The lines of ``sources`` (the code cells, in order) that need review, quoted.

    Parameters
    ----------
    sources : sequence of str
        The student's code cells.

    Returns
    -------
    list of str
        ``"code cell N, line M: '…' (why)"``, at most :data:`MAX_FLAGS`.
    """
    found = []
    for number, source in enumerate(sources, start=1):
        for line_number, line in enumerate(source.splitlines(), start=1):
            code = line.split("#", 1)[0]
            harmless = HARMLESS_MAGIC.match(code)
            code = code[harmless.end():] if harmless else code
            if not code.strip() or _imports_checks_only(code):
                continue
            why = next((why for pattern, why in _COMPILED if pattern.search(code)), None)
            if why:
                found.append(f"code cell {number}, line {line_number}: {line.strip()[:80]!r} ({why})")
                if len(found) == MAX_FLAGS:
                    return found
    return found
