"""Write ``dqlesson/_derivations.py``: the planar chains' symbolic kinematics for n = 1 … 3, derived from scratch.

``python tools/write_derivations.py`` (from the repository's root) runs
:func:`dqlesson.kinematics.derive_from_scratch` for each n and stores its four expressions (the
translation t, its Jacobian J, the damped pseudo-inverse and the Gram determinant) as sympy's
``srepr`` text, which :func:`dqlesson.kinematics.derive` reads back. Run it after a change of the
derivation; ``tests/test_kinematics.py`` fails while the stored expressions differ from a fresh
derivation.
"""
from __future__ import annotations

import sys
from pathlib import Path

import sympy

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from dqlesson.kinematics import derive_from_scratch  # noqa: E402

#: The chains stored: the course's 1-, 2- and 3-link planar robots.
STORED_DOFS = (1, 2, 3)

HEADER = '''"""The planar chains' symbolic kinematics for n = 1 … 3, as sympy ``srepr`` text (generated: do not edit).

Written by ``tools/write_derivations.py`` from :func:`dqlesson.kinematics.derive_from_scratch`;
:func:`dqlesson.kinematics.derive` reads them back, and ``tests/test_kinematics.py`` holds them
equal to a fresh derivation. Per n: the translation t (3×1), its Jacobian J (3×n), the damped
pseudo-inverse (n×3) and the determinant of the Gram matrix it inverts.
"""

#: n -> (t, J, J_pinv, gram_det), each ``sympy.srepr`` text.
SREPR = {
'''


def main():
    lines = [HEADER]
    for dof in STORED_DOFS:
        d = derive_from_scratch(dof)
        lines.append(f"    {dof}: (\n")
        for expression in (d.t, d.J, d.J_pinv, d.gram_det):
            lines.append(f"        {sympy.srepr(expression)!r},\n")
        lines.append("    ),\n")
    lines.append("}\n")
    target = REPO / "dqlesson" / "_derivations.py"
    target.write_text("".join(lines))
    print(f"wrote {target.relative_to(REPO)} ({target.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
