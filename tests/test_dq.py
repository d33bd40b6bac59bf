"""The algebra against the official DQ Robotics library, its laws, and its symbolic side."""
import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

import dqlesson as dl
from dqlesson import DQ, E_, i_, j_, k_

R = pytest.importorskip("dqrobotics", reason="the reference library dqrobotics is needed: pip install -r environment-test.txt")

RNG = np.random.default_rng(20261212)
SAMPLES = [RNG.normal(size=8) * RNG.choice([0.01, 1, 100]) for _ in range(300)]


def close(ours, theirs, rtol=1e-12):
    """Equal to 1e-12 relative to the size of the result (DQ Robotics' rounding residues included)."""
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    assert ours.shape == theirs.shape
    scale = max(1.0, np.abs(theirs).max())
    assert np.all(np.abs(ours - theirs) <= rtol * scale), (ours, theirs)


def pair(v):
    return DQ(v), R.DQ(np.asarray(v, float))


UNARY = ["P", "D", "Re", "Im", "conj", "sharp", "norm", "inv", "normalize"]
UNIT = ["translation", "rotation", "rotation_axis", "log"]
MATRICES = ["hamiplus4", "haminus4", "hamiplus8", "haminus8"]
VECTORS = ["vec3", "vec4", "vec6", "vec8"]
BINARY = ["dot", "cross", "Ad", "Adsharp"]


@pytest.mark.parametrize("name", UNARY)
def test_unary_functions_match_dqrobotics(name):
    for v in SAMPLES:
        a, ra = pair(v)
        close(getattr(dl, name)(a).vec8(), getattr(R, name)(ra).vec8())


@pytest.mark.parametrize("name", UNIT)
def test_unit_functions_match_dqrobotics(name):
    for v in SAMPLES:
        a, ra = dl.normalize(DQ(v)), R.normalize(R.DQ(v))
        close(getattr(dl, name)(a).vec8(), getattr(R, name)(ra).vec8())
        close(dl.rotation_angle(a), R.rotation_angle(ra))


@pytest.mark.parametrize("name", MATRICES + VECTORS)
def test_matrices_and_vectors_match_dqrobotics(name):
    for v in SAMPLES:
        a, ra = pair(v)
        close(getattr(dl, name)(a), getattr(R, name)(ra))


@pytest.mark.parametrize("name", BINARY)
def test_binary_functions_match_dqrobotics(name):
    for v, w in zip(SAMPLES, SAMPLES[1:]):
        (a, ra), (b, rb) = pair(v), pair(w)
        if name in ("dot", "cross"):
            a, ra, b, rb = dl.Im(a), R.Im(ra), dl.Im(b), R.Im(rb)
        close(getattr(dl, name)(a, b).vec8(), getattr(R, name)(ra, rb).vec8())


def test_arithmetic_and_exp_match_dqrobotics():
    for v, w in zip(SAMPLES, SAMPLES[1:]):
        (a, ra), (b, rb) = pair(v), pair(w)
        close((a * b).vec8(), (ra * rb).vec8())
        close((a + b).vec8(), (ra + rb).vec8())
        close((a - b).vec8(), (ra - rb).vec8())
        close((2.5 * a - b * 0.5).vec8(), (2.5 * ra - rb * 0.5).vec8())
        close(dl.exp(dl.Im(a) / 10).vec8(), R.exp(R.Im(ra) * 0.1).vec8())
        assert dl.is_unit(dl.normalize(a)) == R.is_unit(R.normalize(ra)) is True
        assert dl.is_unit(a) == R.is_unit(ra)
        assert dl.is_pure(dl.Im(a)) and not dl.is_pure(a)


@pytest.mark.parametrize("v", [[1], [-1], [1, 0, 0, 0, 0, 0.5, 1, 1.5], [-1, 0, 0, 0, 0, -0.5, -1, -1.5],
                               [math.cos(1e-9), 0, 0, math.sin(1e-9)], [0, 1, 0, 0]])
def test_branches_match_dqrobotics(v):
    """Zero rotation (axis convention k), the 2*pi rotation of -1, half turns."""
    a, ra = pair(v)
    for name in UNIT:
        close(getattr(dl, name)(a).vec8(), getattr(R, name)(ra).vec8())
    close(dl.rotation_angle(a), R.rotation_angle(ra))
    close(dl.exp(dl.log(a)).vec8(), R.exp(R.log(ra)).vec8())


def test_equality_uses_one_tolerance_like_dqrobotics():
    a, ra = pair(SAMPLES[0])
    for delta in (0.9e-12, 1.1e-12, 1e-6):
        assert (a == a + delta) == (ra == ra + R.DQ([delta]))
    assert DQ([1]) == 1 and 1 == DQ([1]) and DQ([1]) != 2


def test_constructor_sizes_and_constants():
    assert DQ([5]).vec8().tolist() == [5, 0, 0, 0, 0, 0, 0, 0]
    assert DQ([1, 2, 3]) == i_ + 2 * j_ + 3 * k_
    assert DQ([1, 2, 3, 4]) == 1 + 2 * i_ + 3 * j_ + 4 * k_
    assert DQ([1, 2, 3, 4, 5, 6]) == i_ + 2 * j_ + 3 * k_ + E_ * (4 * i_ + 5 * j_ + 6 * k_)
    assert DQ(np.arange(8)) == DQ(list(range(8)))
    assert i_ * j_ == k_ and j_ * k_ == i_ and k_ * i_ == j_ and i_ * i_ == -1 and E_ * E_ == 0
    with pytest.raises(ValueError, match="1, 3, 4, 6 or 8 coefficients, but 2"):
        DQ([1, 2])
    with pytest.raises(TypeError, match="coefficient"):
        DQ(["a"])


def test_numpy_and_sympy_scalars_on_either_side_give_dqs():
    t = sympy.Symbol("t")
    for product in (np.float64(0.5) * k_, k_ * np.float64(0.5), sympy.sin(t) * k_, k_ * sympy.sin(t),
                    np.int64(2) * k_, 0.5 * k_, 2 * k_):
        assert type(product) is DQ
    assert (np.float64(0.5) * k_) == 0.5 * k_
    assert (sympy.sin(t) * k_).vec3()[2] == sympy.sin(t)
    assert k_ / 2 == 0.5 * k_
    with pytest.raises(TypeError, match="divided by a scalar"):
        k_ / k_
    with pytest.raises(ZeroDivisionError):
        k_ / 0


def test_vec_types_numbers_and_symbols():
    t = sympy.Symbol("t")
    v = dl.vec3(DQ([1, 2, 3]))
    assert isinstance(v, np.ndarray) and v.dtype == float and v.tolist() == [1, 2, 3]
    m = dl.vec4(DQ([t, 1, 2, 3]))
    assert isinstance(m, sympy.Matrix) and m.shape == (4, 1) and m[0] == t


def test_display_terminal_and_latex():
    assert repr(DQ([1, 2, 3, 4, 5, 6, 7, 8])) == "1 + 2i + 3j + 4k + E*(5 + 6i + 7j + 8k)"
    assert repr(DQ([0, -1, 0, 0.5])) == "-i + 0.5k"
    assert repr(DQ(0)) == "0"
    assert repr(E_ * i_) == "E*(i)"
    latex = (1 + E_ * 0.5 * i_)._repr_latex_()
    assert latex == r"$1 + \varepsilon\left(0.5\hat{\imath}\right)$"
    t = sympy.Symbol("theta_1")
    assert r"\hat{k}" in (sympy.sin(t) * k_).latex() and r"\theta_{1}" in (sympy.sin(t) * k_).latex()


def test_lesson_translation_simplifies_symbolically():
    theta1 = sympy.Symbol("theta1", real=True)
    l1 = sympy.Symbol("l1", positive=True)
    x = (sympy.cos(theta1 / 2) + k_ * sympy.sin(theta1 / 2)) * (1 + E_ * (l1 / 2) * i_)
    t = dl.translation(x).simplify()
    assert t == l1 * sympy.cos(theta1) * i_ + l1 * sympy.sin(theta1) * j_
    assert dl.vec3(t) == sympy.Matrix([l1 * sympy.cos(theta1), l1 * sympy.sin(theta1), 0])


def test_symbolic_equals_numeric_after_substitution():
    a, b = sympy.symbols("a b", real=True)
    x = (sympy.cos(a / 2) + k_ * sympy.sin(a / 2)) * (1 + E_ * (b / 2) * i_)
    values = {a: 0.7, b: -1.3}
    xn = (math.cos(0.35) + k_ * math.sin(0.35)) * (1 + E_ * (-0.65) * i_)
    for f in (dl.translation, dl.rotation, dl.conj, dl.sharp, dl.inv, lambda y: y * y, dl.norm):
        symbolic, numeric = f(x).subs(values), f(xn)
        assert not symbolic.is_symbolic
        close(symbolic.vec8(), numeric.vec8())
    close(dl.log(x).subs(values).vec8(), dl.log(xn).vec8())


def test_unit_only_operations_reject_non_unit_with_the_norm():
    x = DQ([1, 2, 3, 4])
    for f in (dl.translation, dl.rotation, dl.log, dl.rotation_axis, dl.rotation_angle):
        with pytest.raises(ValueError, match=r"needs a unit dual quaternion.*norm"):
            f(x)
    with pytest.raises(ValueError, match="pure"):
        dl.exp(DQ([1, 2]) if False else DQ([1, 2, 3, 4]))
    with pytest.raises(ValueError, match="non-zero primary"):
        dl.inv(E_)
    with pytest.raises(TypeError, match="must be a DQ"):
        dl.translation([1, 0, 0])


finite = st.floats(-10, 10, allow_nan=False)
dqs = st.lists(finite, min_size=8, max_size=8).map(DQ)
units = dqs.filter(lambda x: dl.norm(x.P()).vec8()[0] > 1e-3).map(dl.normalize)


@settings(max_examples=200, deadline=None)
@given(dqs, dqs, dqs)
def test_product_is_associative_and_distributive(a, b, c):
    scale = 1 + max(np.abs(a.vec8()).max(), np.abs(b.vec8()).max(), np.abs(c.vec8()).max()) ** 3
    np.testing.assert_allclose(((a * b) * c).vec8(), (a * (b * c)).vec8(), atol=1e-12 * scale)
    np.testing.assert_allclose((a * (b + c)).vec8(), (a * b + a * c).vec8(), atol=1e-12 * scale)


@settings(max_examples=200, deadline=None)
@given(units, units)
def test_products_of_unit_dual_quaternions_are_unit(x, y):
    assert dl.is_unit(x * y)
    assert dl.is_unit(dl.conj(x)) and (x * dl.conj(x)) == 1


@settings(max_examples=200, deadline=None)
@given(st.lists(finite, min_size=3, max_size=3), st.floats(-3, 3), st.lists(finite, min_size=3, max_size=3))
def test_translation_and_rotation_round_trip(tv, angle, axis):
    n = np.asarray(axis)
    n = n / np.linalg.norm(n) if np.linalg.norm(n) > 1e-3 else np.array([0, 0, 1.0])
    r = math.cos(angle / 2) + DQ(list(n)) * math.sin(angle / 2)
    t = DQ(tv)
    x = r + 0.5 * E_ * t * r
    np.testing.assert_allclose(dl.translation(x).vec8(), t.vec8(), atol=1e-12 * 20)
    np.testing.assert_allclose(dl.rotation(x).vec8(), r.vec8(), atol=1e-12)
    # acos near 1 loses half the digits: DQ Robotics' log shares this branch, so ~sqrt(eps)
    np.testing.assert_allclose(dl.exp(dl.log(x)).vec8(), x.vec8(), atol=1e-7)


@settings(max_examples=100, deadline=None)
@given(dqs, dqs)
def test_hamilton_matrices_represent_the_product(a, b):
    scale = 1 + np.abs(a.vec8()).max() * np.abs(b.vec8()).max()
    np.testing.assert_allclose(dl.hamiplus8(a) @ b.vec8(), (a * b).vec8(), atol=1e-12 * scale)
    np.testing.assert_allclose(dl.haminus8(b) @ a.vec8(), (a * b).vec8(), atol=1e-12 * scale)
