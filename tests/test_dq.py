"""The algebra against the official DQ Robotics library, its laws, and its symbolic side."""
import inspect
import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

import dqlesson as dl
from dqlesson import DQ, DQ_threshold, E_, i_, j_, k_
from dqlesson.symbolic import functions_for

R = pytest.importorskip("dqrobotics", reason="the reference library dqrobotics is needed: pip install -r environment-test.txt")

RNG = np.random.default_rng(20261212)
SAMPLES = [RNG.normal(size=8) * RNG.choice([0.01, 1, 100]) for _ in range(300)]
EPS = np.finfo(float).eps
NAN, INF = float("nan"), float("inf")


def close(ours, theirs, rtol=DQ_threshold):
    """Equal to 1e-12 relative to the size of the result (DQ Robotics' rounding residues included)."""
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    assert ours.shape == theirs.shape
    scale = max(1.0, np.abs(theirs).max())
    assert np.all(np.abs(ours - theirs) <= rtol * scale), (ours, theirs)


def pair(v):
    return DQ(v), R.DQ(np.asarray(v, float))


def rotation_z(phi):
    """Rotation by phi about z, built by hand: cos(phi/2) + k sin(phi/2)."""
    return math.cos(phi / 2) + k_ * math.sin(phi / 2)


def translation_x(length):
    """Translation by length along x, built by hand: 1 + E i length/2."""
    return 1 + E_ * i_ * (length / 2)


def rotation_about(axis, phi):
    n = np.asarray(axis, float) / np.linalg.norm(axis)
    return math.cos(phi / 2) + DQ(list(n)) * math.sin(phi / 2)


UNARY = ["P", "D", "Re", "Im", "conj", "sharp", "norm", "inv", "normalize"]
UNIT = ["translation", "rotation", "rotation_axis", "log"]
MATRICES = ["hamiplus4", "haminus4", "hamiplus8", "haminus8", "generalized_jacobian", "crossmatrix4"]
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


@pytest.mark.parametrize("v", [[1], [1, 0, 0, 0, 0, 0.5, 1, 1.5], [0, 1, 0, 0], [0, 0, 0, -1, 0, 1, 2, 0],
                               [math.cos(1.5), 0, math.sin(1.5), 0]])
def test_branches_match_dqrobotics(v):
    """Zero rotation (axis convention k), half turns, a turn by 3 rad."""
    a, ra = pair(v)
    for name in UNIT:
        close(getattr(dl, name)(a).vec8(), getattr(R, name)(ra).vec8())
    close(dl.rotation_angle(a), R.rotation_angle(ra))
    close(dl.exp(dl.log(a)).vec8(), R.exp(R.log(ra)).vec8())


# DQ Robotics' 2*acos(w) loses half the digits near w = +-1: it gives the angle 0 for a turn by
# 2e-9 and, for DQ([-1]), the axis 0 and log 0 (so exp(log(-1)) = 1). Exact answers instead:
@pytest.mark.parametrize("v, angle, axis, log", [
    ([-1], 2 * math.pi, k_, math.pi * k_),
    ([-1, 0, 0, 0, 0, -0.5, -1, -1.5], 2 * math.pi, k_, math.pi * k_ + E_ * (0.5 * i_ + j_ + 1.5 * k_)),
    ([math.cos(1e-9), 0, 0, math.sin(1e-9)], 2e-9, k_, 1e-9 * k_),
    ([math.cos(1e-9), 0, -math.sin(1e-9), 0], 2e-9, -j_, -1e-9 * j_),
    ([-math.cos(1e-9), 0, 0, math.sin(1e-9)], 2 * math.pi - 2e-9, k_, (math.pi - 1e-9) * k_),
])
def test_branches_near_zero_and_two_pi_are_exact(v, angle, axis, log):
    x = DQ(v)
    assert abs(dl.rotation_angle(x) - angle) <= 4 * EPS * angle
    assert dl.rotation_axis(x) == axis and dl.log(x) == log
    assert dl.exp(dl.log(x)) == x


def test_the_two_pi_example_has_axis_k_and_round_trips():
    """rotation_z(a) rotation_z(2 pi - a): w = -1 up to rounding; Im P / sin(acos(w)/2) gave axes like -2.49k."""
    for a in RNG.uniform(0, 2 * math.pi, 200):
        x = rotation_z(a) * rotation_z(2 * math.pi - a) * translation_x(0.3)
        axis = dl.rotation_axis(x)
        assert axis == k_ or axis == -k_, (a, axis)
        assert abs(np.linalg.norm(axis.vec3()) - 1) <= 2 * EPS
        assert dl.exp(dl.log(x)) == x, a
        close(dl.translation(x).vec8(), (0.3 * i_).vec8())


def test_exp_log_round_trip_for_random_unit_dqs_including_near_zero_and_two_pi():
    """Random axes and translations, angles spread over [0, 2 pi] and crowded at both ends."""
    offsets = [0.0, 1e-300, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3]
    for k, v in enumerate(SAMPLES):
        delta = offsets[k % len(offsets)]
        phi = [delta, 2 * math.pi - delta, RNG.uniform(0, 2 * math.pi)][k % 3]
        r = rotation_about(v[:3], phi)
        x = r + 0.5 * E_ * DQ(list(v[3:6] / 100)) * r
        y = dl.exp(dl.log(x))
        assert y == x, (phi, x, y)
        assert abs(dl.rotation_angle(x) - phi) <= 8 * EPS * max(1.0, phi), phi
        assert abs(np.linalg.norm(dl.rotation_axis(x).vec3()) - 1) <= 4 * EPS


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
    with pytest.raises(ZeroDivisionError, match="division of a dual quaternion by 0"):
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


def _numbers(value):
    """A DQ, a matrix or a number as a float array, after substitution."""
    if isinstance(value, DQ):
        assert not value.is_symbolic
        return value.vec8()
    return np.array(value, dtype=float)


SYMBOLIC = {
    "translation": dl.translation, "rotation": dl.rotation, "conj": dl.conj, "sharp": dl.sharp,
    "inv": dl.inv, "square": lambda y: y * y, "norm": dl.norm, "normalize": dl.normalize,
    "log": dl.log, "rotation_angle": dl.rotation_angle, "rotation_axis": dl.rotation_axis,
    "tplus": dl.tplus, "pinv": dl.pinv, "pow": lambda y: dl.pow(y, 0.25),
    "dec_mult": lambda y: dl.dec_mult(y, y), "Q4": lambda y: dl.Q4(dl.P(y)), "Q8": dl.Q8,
    "generalized_jacobian": dl.generalized_jacobian, "crossmatrix4": dl.crossmatrix4,
    "exp_log": lambda y: dl.exp(dl.log(y)),
}


@pytest.mark.parametrize("name", SYMBOLIC)
def test_symbolic_equals_numeric_after_substitution(name):
    """The same function on symbols then substituted, and on numbers: angles up to near 2*pi."""
    f = SYMBOLIC[name]
    a, b = sympy.symbols("a b", real=True)
    x = (sympy.cos(a / 2) + k_ * sympy.sin(a / 2)) * (1 + E_ * (b / 2) * i_)
    symbolic = f(x)
    assert functions_for(x) is sympy and functions_for(x.subs({a: 0.5, b: 1})) is math
    for angle in (0.7, -2.0, 5.0, 2 * math.pi - 1e-6):
        values = {a: angle, b: -1.3}
        xn = rotation_z(angle) * translation_x(-1.3)
        substituted = symbolic.subs(values)
        close(_numbers(substituted), _numbers(f(xn)))


def test_unit_only_operations_reject_non_unit_with_the_norm():
    x = DQ([1, 2, 3, 4])
    for f in (dl.translation, dl.rotation, dl.log, dl.rotation_axis, dl.rotation_angle):
        with pytest.raises(ValueError, match=r"needs a unit dual quaternion.*norm"):
            f(x)
    with pytest.raises(ValueError, match="pure"):
        dl.exp(DQ([1, 2, 3, 4]))
    with pytest.raises(ValueError, match="non-zero primary"):
        dl.inv(E_)
    with pytest.raises(TypeError, match="must be a DQ"):
        dl.translation([1, 0, 0])


# ---------------------------------------------------------------------- DQ Robotics' whole DQ API
def _public(namespace):
    return {n for n in dir(namespace) if not n.startswith("_") and not inspect.ismodule(getattr(namespace, n))}


def test_every_dqrobotics_name_and_method_exists():
    """``from dqrobotics import *`` code finds each of its names in dqlesson, and each DQ method."""
    assert _public(R) - set(dl.__all__) == set()
    assert set(dl.__all__) <= _public(dl)
    assert _public(R.DQ) - _public(DQ) == set()
    assert (DQ.i, DQ.j, DQ.k, DQ.E) == (i_, j_, k_, E_)


def _unit_pairs():
    for v, w in zip(SAMPLES, SAMPLES[1:]):
        yield (dl.normalize(DQ(v)), R.normalize(R.DQ(v))), (dl.normalize(DQ(w)), R.normalize(R.DQ(w)))


def _as_array(value):
    return value.vec8() if isinstance(value, (DQ, R.DQ)) else value


NEW_UNIT = {  # name: (ours, theirs), called on unit x, y and a number s
    "tplus": (lambda x, y, s: dl.tplus(x), lambda x, y, s: R.tplus(x)),
    "pinv": (lambda x, y, s: dl.pinv(x), lambda x, y, s: R.pinv(x)),
    "dec_mult": (lambda x, y, s: dl.dec_mult(x, y), lambda x, y, s: R.dec_mult(x, y)),
    "pow": (lambda x, y, s: dl.pow(x, s), lambda x, y, s: R.pow(x, s)),
    "Q4": (lambda x, y, s: dl.Q4(dl.P(x)), lambda x, y, s: R.Q4(R.P(x))),
    "Q8": (lambda x, y, s: dl.Q8(x), lambda x, y, s: R.Q8(x)),
    "method T": (lambda x, y, s: x.T(), lambda x, y, s: x.T()),
    "method pow": (lambda x, y, s: x.pow(a=s), lambda x, y, s: x.pow(a=s)),
    "method Ad": (lambda x, y, s: x.Ad(y), lambda x, y, s: x.Ad(y)),
    "method Adsharp": (lambda x, y, s: x.Adsharp(dq2=y), lambda x, y, s: x.Adsharp(dq2=y)),
    "method Q8": (lambda x, y, s: x.Q8(), lambda x, y, s: x.Q8()),
    "method generalized_jacobian": (lambda x, y, s: x.generalized_jacobian(), lambda x, y, s: x.generalized_jacobian()),
}


@pytest.mark.parametrize("name", NEW_UNIT)
def test_new_unit_operations_match_dqrobotics(name):
    ours, theirs = NEW_UNIT[name]
    for ((x, rx), (y, ry)), s in zip(_unit_pairs(), RNG.uniform(-3, 3, len(SAMPLES))):
        expected = theirs(rx, ry, s)
        result = ours(x, y, s)
        assert type(result) is (DQ if isinstance(expected, R.DQ) else np.ndarray)
        close(_as_array(result), _as_array(expected))


def test_conjugator_matrices_match_dqrobotics():
    assert np.array_equal(dl.C4(), R.C4()) and np.array_equal(dl.C8(), R.C8())
    for v in SAMPLES[:20]:
        a = DQ(v)
        close(dl.C8() @ a.vec8(), dl.conj(a).vec8())
        close(dl.C4() @ a.vec4(), dl.conj(a).vec4())


PREDICATES = ["is_unit", "is_pure", "is_real", "is_real_number", "is_quaternion", "is_pure_quaternion",
              "is_line", "is_plane"]


def _shapes(v):
    """A general dual quaternion and the special kinds the predicates tell apart."""
    a = DQ(v)
    line = dl.normalize(dl.Im(a.P()))
    plane = line + E_ * v[4]
    return [a, dl.Im(a), a.P(), dl.Re(a), DQ([v[0]]), dl.Im(a.P()), dl.normalize(a), line,
            line + E_ * dl.cross(line, dl.Im(a.D())), plane, plane + E_ * i_ * DQ_threshold / 2]


@pytest.mark.parametrize("name", PREDICATES)
def test_predicates_match_dqrobotics_and_return_bools(name):
    seen = set()
    for v in SAMPLES[:100]:
        for x in _shapes(v):
            ours, theirs = getattr(dl, name)(x), getattr(R, name)(R.DQ(x.vec8()))
            assert type(ours) is bool and ours == theirs, (name, x)
            seen.add(ours)
    assert seen == {True, False}


def test_unit_only_new_operations_reject_non_unit():
    x = DQ([1, 2, 3, 4])
    for f in (dl.tplus, dl.pinv, dl.Q8, lambda y: dl.pow(y, 0.5), lambda y: dl.dec_mult(k_, y)):
        with pytest.raises(ValueError, match=r"needs a unit dual quaternion.*norm"):
            f(x)
    with pytest.raises(ValueError, match="Q4.. needs a unit quaternion"):
        dl.Q4(translation_x(1.0))
    with pytest.raises(TypeError, match="real exponent.*True"):
        dl.pow(k_, True)


# ---------------------------------------------------------------------- constructor and q
def test_positional_arities_are_those_of_dqrobotics():
    """0 or 8 coefficients by position (and, beyond DQ Robotics, one scalar); others TypeError."""
    for n in (0, 2, 3, 4, 5, 6, 7, 8, 9):
        args = [float(c) for c in range(1, n + 1)]
        try:
            expected = R.DQ(*args).vec8()
        except TypeError:
            with pytest.raises(TypeError, match=f"but {n} were given"):
                DQ(*args)
        else:
            close(DQ(*args).vec8(), expected)
    names = dict(q0=1, q1=2, q2=3, q3=4, e0=5, e1=6, e2=7, e3=8)
    assert DQ(**names) == DQ(1, 2, 3, 4, e0=5, e1=6, e2=7, e3=8) == DQ(range(1, 9))
    close(DQ(**names).vec8(), R.DQ(**names).vec8())
    close(DQ(v=[1, 2, 3]).vec8(), R.DQ(v=[1, 2, 3]).vec8())
    with pytest.raises(TypeError, match=r"\['e0'\] by name"):
        DQ(1, e0=2)
    assert DQ(2.5) == DQ([2.5]) and DQ(DQ([1, 2, 3])) == DQ([1, 2, 3])


def test_vectors_of_shape_n_and_n_by_1_only():
    for column in ([[1], [2], [3]], np.arange(1.0, 5.0).reshape(4, 1), sympy.Matrix([1, 2, 3, 4, 5, 6])):
        close(np.ravel(DQ(column).vec8()), R.DQ(np.asarray(column, float)).vec8())
    for array, shape in (([[1, 2], [3, 4]], r"\(2, 2\)"), (np.ones((1, 4)), r"\(1, 4\)"),
                         (np.ones((2, 2, 2)), r"\(2, 2, 2\)"), (sympy.Matrix([[1, 2, 3]]), r"\(1, 3\)")):
        with pytest.raises(ValueError, match=f"shape {shape}"):
            DQ(array)
    with pytest.raises(ValueError, match=r"one number, not the nested \[1, 2\]"):
        DQ([[1, 2], [3]])


def test_bools_strings_and_complex_numbers_are_refused_by_name():
    for value, text in ((True, "bool True"), ([1, False, 0], "bool False"), (np.True_, "bool np.True_"),
                        ("ab", "'ab' of type str"), (["a"], "'a' of type str"), ([1j], r"1j of type complex"),
                        (None, "None of type NoneType")):
        with pytest.raises(TypeError, match=text):
            DQ(value)
    with pytest.raises(TypeError, match="unsupported operand"):
        k_ * True


def test_q_is_read_only_and_assigning_it_takes_eight_coefficients():
    x = DQ([1, 2, 3])
    with pytest.raises(ValueError, match="read-only"):
        x.q[0] = 5.0
    x.q = range(8)
    assert x == DQ(list(range(8)))
    with pytest.raises(ValueError, match="exactly 8 coefficients, but 3"):
        x.q = [1, 2, 3]
    with pytest.raises(AttributeError, match="constants"):
        i_.q = range(8)
    assert i_ == DQ([1, 0, 0]) and x.to_string() == repr(x)
    t = sympy.Symbol("t")
    assert isinstance(DQ([t]).q, sympy.ImmutableMatrix)


# ---------------------------------------------------------------------- numeric holes
def test_huge_and_tiny_coefficients_scale_before_squaring():
    assert dl.normalize(DQ([1e200, 0, 0, 0])) == 1 and dl.normalize(DQ([0, 0, 3e-200, 4e-200])) == 0.6 * j_ + 0.8 * k_
    for v in SAMPLES[:50]:
        x = DQ(v)
        for scale in (1e200, 1e-200, 1e-13):
            y = x * scale
            close(dl.normalize(y).vec8(), dl.normalize(x).vec8())
            assert dl.is_unit(dl.normalize(y))
            close((dl.inv(y) * scale).vec8(), dl.inv(x).vec8())
        close(dl.norm(x * 1e200).vec8() / 1e200, dl.norm(x).vec8())
    # (DQ Robotics gives 0 for normalize(DQ([1e200])) and inv(DQ([1e200])): the squares overflow.)


def test_translation_of_a_huge_displacement_is_inf_not_nan():
    assert dl.translation(translation_x(1e300)) == 1e300 * i_
    t = dl.translation(DQ([1, 0, 0, 0, 0, 1e308, 0, 0]))  # 2e308 is not a float
    assert t.vec8()[1] == INF and not np.isnan(t.vec8()).any()


def test_division_refuses_only_an_exact_zero():
    close((DQ(1) / 1e-13).vec8() / 1e13, DQ(1).vec8())
    close((k_ / 1e-300).vec8() / 1e300, k_.vec8())
    assert dl.inv(DQ([1e-13])) == 1e13 and R.inv(R.DQ([1e-13])) == 1e13
    for zero in (0, 0.0, -0.0, sympy.Integer(0)):
        with pytest.raises(ZeroDivisionError, match="division of a dual quaternion by"):
            k_ / zero
    with pytest.raises(ValueError, match="non-zero primary part"):
        dl.normalize(E_ * 3)


def test_nan_is_never_zero_unit_or_equal():
    nan_rotation = math.cos(NAN / 2) + k_ * math.sin(NAN / 2)
    marked = dl.known_unit(DQ([NAN] * 8))  # as the robots declare their poses unit by construction
    for x in (DQ([NAN] * 8), nan_rotation, marked, DQ([1, 0, 0, 0, NAN, 0, 0, 0])):
        assert not dl.is_unit(x)
        with pytest.raises(ValueError, match="needs a unit dual quaternion"):
            dl.log(x)
    assert DQ([NAN]) != DQ([NAN]) and DQ([NAN]) != 0 and DQ([NAN]) != 1 and not (DQ([NAN]) == 1)
    assert not dl.is_pure(DQ([NAN, 1, 0, 0])) and not dl.is_real(DQ([1, NAN, 0, 0]))
    # (DQ Robotics' comparison |a - b| > threshold lets NaN through: there DQ([nan]) == 1.)


def test_infinite_coefficients_follow_ieee_and_are_refused_where_a_norm_divides():
    assert DQ([INF]) == DQ([INF]) and DQ([INF]) != DQ([-INF]) and DQ([INF]) != 1
    assert not dl.is_unit(DQ([INF])) and dl.norm(DQ([INF, 0, 0, 0])).vec8()[0] == INF
    for f, x in ((dl.inv, DQ([INF])), (dl.normalize, DQ([1, 0, 0, INF])), (dl.exp, DQ([0, INF, 0, 0])),
                 (dl.inv, DQ([1, 0, 0, 0, NAN, 0, 0, 0]))):
        with pytest.raises(ValueError, match=r"needs finite coefficients, got (inf|nan)"):
            f(x)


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
@given(st.lists(finite, min_size=3, max_size=3), st.floats(-2 * math.pi, 2 * math.pi),
       st.lists(finite, min_size=3, max_size=3))
def test_translation_and_rotation_round_trip(tv, angle, axis):
    n = np.asarray(axis)
    n = n / np.linalg.norm(n) if np.linalg.norm(n) > 1e-3 else np.array([0, 0, 1.0])
    r = math.cos(angle / 2) + DQ(list(n)) * math.sin(angle / 2)
    t = DQ(tv)
    x = r + 0.5 * E_ * t * r
    np.testing.assert_allclose(dl.translation(x).vec8(), t.vec8(), atol=DQ_threshold * 20)
    np.testing.assert_allclose(dl.rotation(x).vec8(), r.vec8(), atol=DQ_threshold)
    # atan2 keeps every digit near 0 and 2*pi (DQ Robotics' acos keeps about half there)
    np.testing.assert_allclose(dl.exp(dl.log(x)).vec8(), x.vec8(), atol=DQ_threshold * 20)


@settings(max_examples=100, deadline=None)
@given(dqs, dqs)
def test_hamilton_matrices_represent_the_product(a, b):
    scale = 1 + np.abs(a.vec8()).max() * np.abs(b.vec8()).max()
    np.testing.assert_allclose(dl.hamiplus8(a) @ b.vec8(), (a * b).vec8(), atol=1e-12 * scale)
    np.testing.assert_allclose(dl.haminus8(b) @ a.vec8(), (a * b).vec8(), atol=1e-12 * scale)


def test_a_drifted_product_of_declared_unit_factors_is_measured_not_trusted():
    """200 000 products of unit rotations drift past DQ_threshold: is_unit says so, as it does for an equal copy."""
    from dqlesson.kinematics import rotation_z

    step = rotation_z(0.1)
    x = dl.known_unit(DQ(1))
    for _ in range(200_000):
        x = x * step
    drift = abs(float(dl.norm(DQ(list(x.vec8()))).vec8()[0]) - 1)
    primary = float(np.linalg.norm(x.vec4()))
    assert abs(primary - 1) > DQ_threshold, f"the product did not drift ({primary!r}); the test needs more steps"
    copy = DQ(list(x.vec8()))
    assert copy == x and not dl.is_unit(copy) and not dl.is_unit(x), drift


def test_known_unit_skips_the_symbolic_proof_only():
    theta = sympy.Symbol("theta", real=True)
    rotation = sympy.cos(theta / 2) + k_ * sympy.sin(theta / 2)
    assert dl.is_unit(dl.known_unit(rotation)) and dl.is_unit(rotation)   # declared, and proved
    assert not dl.is_unit(dl.known_unit(DQ([2.0])))                     # numbers are measured


def test_a_symbolic_proof_of_unit_norm_is_made_once_per_pose(monkeypatch):
    """A pose built again from the same symbols (a robot's fkm called many times with symbols, as a check
    does for a student who forgot to substitute) is proved unit once: trigsimp runs for the first call only."""
    simplified = []
    trigsimp = sympy.trigsimp
    monkeypatch.setattr(sympy, "trigsimp", lambda e: simplified.append(e) or trigsimp(e))
    phi = sympy.Symbol("phi_proved_once", real=True)        # a name no other test proves anything with

    def pose(length):
        rotation = sympy.cos(phi / 2) + k_ * sympy.sin(phi / 2)
        return rotation * (1 + E_ * 0.5 * length * i_)

    assert dl.is_unit(pose(1)) and len(simplified) == 2      # the primary part's norm and the dual part's
    assert dl.is_unit(pose(1)) and dl.translation(pose(1)).is_symbolic and len(simplified) == 2
    assert not dl.is_unit(2 * pose(1)) and len(simplified) == 4   # another pose: proved (here: refuted) anew
    assert not dl.is_unit(2 * pose(1)) and len(simplified) == 4

def test_a_dq_robotics_dq_is_read_wherever_a_dq_is():
    x = R.DQ([0.0, 1.0, 2.0, 3.0])
    assert dl.as_dq(x) == DQ([0, 1, 2, 3]) and dl.is_pure_quaternion(x) and dl.vec3(x).tolist() == [1, 2, 3]
    assert DQ(x) == DQ([0, 1, 2, 3]) and dl.as_dq([0, 1, 2]) is None
    np.testing.assert_array_equal(dl.pure_quaternion_xyz(x), [1, 2, 3])
    assert dl.pure_quaternion_xyz(R.DQ([1e-11, 1, 0, 0])) is None          # a real part beyond the tolerance
    assert dl.pure_quaternion_xyz(DQ([1e-13, 1, 0, 0])).tolist() == [1, 0, 0]
    assert dl.pure_quaternion_xyz([0, 1, 2, 3, 0, 0, 0, 0]).tolist() == [1, 2, 3]
    with pytest.raises(TypeError, match="needs numbers"):
        dl.pure_quaternion_xyz(DQ([0, sympy.Symbol("x"), 0, 0]))


def test_is_unit_is_the_norm_equal_to_one_at_the_tolerance_s_edge():
    """is_unit reads the norm's two parts without building the dual number: the same answer as norm(x) == 1,
    on random dual quaternions and on unit ones moved just inside and just outside DQ_threshold."""
    rng = np.random.default_rng(3)
    cases = [DQ(list(v)) for v in rng.normal(size=(300, 8))]
    for v in rng.normal(size=(300, 8)):
        p = v[:4] / np.linalg.norm(v[:4])
        d = v[4:] - (v[4:] @ p) * p
        for eps in (0.0, 0.5 * DQ_threshold, 0.99 * DQ_threshold, 1.01 * DQ_threshold, 2 * DQ_threshold):
            cases += [DQ(list(p * (1 + eps)) + list(d)), DQ(list(p) + list(d + eps * p))]
    cases += [DQ([math.nan] * 8), DQ([math.inf] + [0] * 7), DQ([1e-13] * 8), DQ([1, 0, 0, 0, math.inf, 0, 0, 0])]
    assert [dl.is_unit(x) for x in cases] == [dl.norm(x) == 1 for x in cases]
    assert sum(dl.is_unit(x) for x in cases) > 600                 # the edge is met from both sides
