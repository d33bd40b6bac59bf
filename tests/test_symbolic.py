"""Sympy helpers: what counts as symbolic, the course's symbols, angle sums, Jacobians, lambdify."""
import inspect
import math

import numpy as np
import pytest
import sympy

from dqlesson import DQ, i_, j_
from dqlesson.symbolic import (combine_angles, finite_difference_jacobian, functions_for, is_symbolic, jacobian,
                               joint_symbols, length_symbols, lambdify, simplify_dq)

a, b, x, y = sympy.symbols("a b x y", real=True)
#: Central differences with h = 1e-6 are exact to about h² and rounding: 1e-8 covers both.
FD_TOLERANCE = 1e-8
RNG = np.random.default_rng(11)


@pytest.mark.parametrize("value,expected", [
    (a, True), (sympy.sin(a) + 1, True), (sympy.Float(0.5), True), (DQ([0, a, 0, 0]), True),
    (0.3, False), (np.float64(0.3), False), (DQ([0, 1.0, 0, 0]), False), (np.zeros(3), False), ("a", False),
])
def test_is_symbolic(value, expected):
    assert is_symbolic(value) is expected


def test_functions_for_picks_sympy_if_any_value_is_symbolic():
    assert functions_for(0.3, 2) is math
    assert functions_for(0.3, a) is sympy
    assert functions_for(DQ([0, a, 0, 0])) is sympy


def test_the_courses_symbols():
    theta, lengths = joint_symbols(3), length_symbols(3)
    assert [s.name for s in theta] == ["theta1", "theta2", "theta3"]
    assert [s.name for s in lengths] == ["l1", "l2", "l3"]
    assert all(s.is_real for s in theta) and all(s.is_positive for s in lengths)
    assert joint_symbols(3) == theta  # the same symbols each time (sympy caches them)


@pytest.mark.parametrize("expr,expected", [
    (sympy.cos(a / 2) ** 2 - sympy.sin(a / 2) ** 2, sympy.cos(a)),
    (2 * sympy.sin(a / 2) * sympy.cos(a / 2), sympy.sin(a)),
    (sympy.cos(a) * sympy.cos(b) - sympy.sin(a) * sympy.sin(b), sympy.cos(a + b)),
    (sympy.sin(a) * sympy.cos(b) + sympy.cos(a) * sympy.sin(b), sympy.sin(a + b)),
    (x * (sympy.cos(a / 2) ** 2 - sympy.sin(a / 2) ** 2), x * sympy.cos(a)),
])
def test_combine_angles_writes_sums_of_angles(expr, expected):
    assert combine_angles(expr) == expected


def test_combine_angles_passes_numbers_through():
    for value in (0.5, 3, np.float64(2.0)):
        assert combine_angles(value) is value


def test_simplify_dq_combines_every_coefficient():
    half = sympy.cos(a / 2) ** 2 - sympy.sin(a / 2) ** 2
    double = 2 * sympy.sin(a / 2) * sympy.cos(a / 2)
    assert simplify_dq(DQ([0, half, double, 0])) == sympy.cos(a) * i_ + sympy.sin(a) * j_


def test_jacobian_is_sympys():
    J = jacobian([x * y, x + sympy.sin(y), 0], (x, y))
    assert J == sympy.Matrix([[y, x], [1, sympy.cos(y)], [0, 0]])


def test_finite_difference_jacobian_of_a_known_function():
    def f(q):
        return np.array([math.cos(q[0]) * q[1], math.sin(q[0] + q[1]), q[1] ** 3])

    for q in RNG.uniform(-2, 2, (5, 2)):
        expected = [[-math.sin(q[0]) * q[1], math.cos(q[0])],
                    [math.cos(q[0] + q[1]), math.cos(q[0] + q[1])],
                    [0.0, 3 * q[1] ** 2]]
        fd = finite_difference_jacobian(f, q)
        assert fd.shape == (3, 2)
        np.testing.assert_allclose(fd, expected, atol=FD_TOLERANCE)


def test_lambdify_math_gives_floats_and_numpy_works_elementwise():
    expressions = [sympy.cos(a) * x, x + 1, sympy.Integer(0)]
    single, batch = lambdify([a, x], expressions, "math"), lambdify([a, x], expressions, "numpy")
    assert single(0.0, 2.0) == [2.0, 3.0, 0]
    out = batch(np.array([0.0, math.pi]), np.array([2.0, 3.0]))
    np.testing.assert_allclose(out[0], [2.0, -3.0])
    np.testing.assert_array_equal(out[1], [3.0, 4.0])


def test_lambdify_math_and_numpy_round_alike_bit_for_bit():
    # squares and reciprocals are printed as x*x and 1/x in both (pow and x**-1.0 may round differently)
    expressions = [x ** 2 + 1 / (y ** 2 + 1), (x - y) ** 2 / (x ** 2 + y ** 2 + 1), 1 / (x + 3)]
    single, batch = lambdify([x, y], expressions, "math"), lambdify([x, y], expressions, "numpy")
    for source in (inspect.getsource(single), inspect.getsource(batch)):
        assert "**" not in source, source
    xs, ys = RNG.uniform(-2, 2, (2, 200))
    columns = batch(xs, ys)
    for k in range(len(xs)):
        assert single(xs[k], ys[k]) == [float(c[k]) for c in columns]


def test_lambdify_sines_are_maths_bit_for_bit_on_this_machine():
    # numpy's own vector sin/cos (AVX-512, some Arm builds) may differ from math.sin in the last bit;
    # the numpy function takes them from the C library there, so this holds on every machine
    expressions = [sympy.sin(x) * sympy.cos(x + y), sympy.tan(y / 3) + sympy.cos(2 * x)]
    single, batch = lambdify([x, y], expressions, "math"), lambdify([x, y], expressions, "numpy")
    xs, ys = RNG.uniform(-30, 30, (2, 4000))
    columns = batch(xs, ys)
    assert [single(xs[k], ys[k]) for k in range(len(xs))] == np.transpose(columns).tolist()


def test_a_numpy_whose_sines_differ_from_maths_is_not_used(monkeypatch):
    """A numpy whose vector sine is one ulp off (as AVX-512's is for a share of arguments) is probed and
    replaced by the C library's sine, elementwise, so the batched function still gives math's numbers."""
    from dqlesson import symbolic

    def one_ulp_off(x, *args, **kwargs):
        return np.nextafter(ufunc_sin(x, *args, **kwargs), np.inf)

    ufunc_sin = np.sin
    monkeypatch.setattr(np, "sin", one_ulp_off)
    symbolic.trigonometry.cache_clear()
    try:
        functions = symbolic.trigonometry()
        assert sorted(functions) == ["cos", "sin", "tan"]
        batch = lambdify([x], [sympy.sin(x), sympy.cos(x)], "numpy")
        xs = RNG.uniform(-10, 10, 500)
        np.testing.assert_array_equal(batch(xs), [[math.sin(v) for v in xs], [math.cos(v) for v in xs]])
        assert np.any(one_ulp_off(xs) != batch(xs)[0])  # the patched numpy was not used
        # non-finite arguments give NaN as numpy's do (math.sin(inf) raises); shapes are kept
        out = functions["sin"](np.array([[0.0, np.inf], [-np.inf, np.nan]]))
        assert out.shape == (2, 2) and out[0, 0] == 0.0 and np.isnan(out.ravel()[1:]).all()
    finally:
        symbolic.trigonometry.cache_clear()



#: Numbers only, as Parts 2-4's homeworks and their checks compute: a DQ pose, a DH robot's
#: pose control, Part 4's three QP runs (joint limits, walls, the sphere).
NUMBERS_ONLY = """
import sys
import numpy as np
from dqlesson import E_, i_, k_, log, translation, vec8
from dqlesson.homework import part4
from dqlesson.robotics import ControlObjective, planar_robot_dh, pseudoinverse_control_run
x = (k_ * (1 + E_ * 0.5 * i_)).normalize()
robot = planar_robot_dh([1.0, 1.0, 1.0])
run = pseudoinverse_control_run(robot, np.full(3, 0.3), vec8(robot.fkm(np.full(3, 0.6))), ControlObjective.Pose,
                                gain=5.0)
for scenario in part4.SCENARIOS:
    part4.lesson_run(scenario)
print(sorted({name.split(".")[0] for name in sys.modules} & {"sympy", "mpmath"}), log(x), translation(x))
"""
#: What needs sympy imports it: the planar chains' stored derivations, then symbols the package makes.
SYMBOLS = """
import sys
from dqlesson.kinematics import derive
from dqlesson.planar import TwoDofPlanarRobot
from dqlesson.symbolic import joint_symbols
t = derive(2).t
print(sorted({name.split(".")[0] for name in sys.modules} & {"sympy", "mpmath"}),
      TwoDofPlanarRobot(1, 1).fkm(joint_symbols(2)))
"""


def run_python(code):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_numbers_never_import_sympy_and_symbols_do():
    """sympy is imported where it is first used (:class:`dqlesson.symbolic._Sympy`): a kernel
    that computes with numbers only, as Parts 2-4's homeworks do, never pays its half second."""
    assert run_python(NUMBERS_ONLY) == "[] 1.5708k + E*(-0.5i) -i"     # DQ Robotics: 1.570796k + E*( - 0.5i)  - 1i
    assert run_python(SYMBOLS) == ("['mpmath', 'sympy'] (1.0*cos(theta1) + 1.0*cos(theta1 + theta2))*i + "
                                   "(1.0*sin(theta1) + 1.0*sin(theta1 + theta2))*j")   # l1 c1 + l2 c12, l1 s1 + l2 s12
