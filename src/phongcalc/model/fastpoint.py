"""The float64 point path in plain Python floats: no numpy, no sympy, no mpmath.

The engine (:mod:`phongcalc.model.engine`) shades a point in float64 through numpy arrays of three
components, plans it with exact rational sign facts and records every value: about 0.3 ms a
point, and ``import numpy`` costs a command more than the rest of ``list``. Python floats are
IEEE float64, so this module runs the engine's own float64 algorithms on Python floats, one
operation for one operation (the prescaled directions, the compensated dot product Dot2,
‖û − v̂‖²/2 for 1 − û·v̂, exp(n·log1p(−d)) for (1 − d)^n), and gives the same numbers:

- every value before a transcendental function is bit for bit the engine's (IEEE +, −, ×, ÷
  and √ are correctly rounded in both);
- a value that goes through exp, log or log1p (the specular and spot factors and what is
  built on them) can differ in its last place: numpy's SIMD exp and log1p and the C library's
  round differently in a few per cent of arguments (each within an ulp of the truth). The
  tests hold the two to that bound.

Where this path would not give the engine's numbers it does not guess: a scene it does not
cover (a spotlight with cutoff 180°, a coordinate that is not a normal float64, an overflow, a
non-rational cutoff whose cone test needs mpmath) raises :class:`EngineNeededError` and the
caller runs the engine.

Signs are decided as Shewchuk's filtered predicates decide them (:func:`point_facts`): in
floats with a rigorous bound on the rounding error, and exactly (in integers) only when the
bound does not settle the sign. :func:`colour` shades a point with nothing recorded
(``benchmarks/point.py``); :func:`derivation` records every step for ``solve --format json``
and gives each value its error against a reference computed in :mod:`decimal`, at two
precisions that must agree as the engine's mpmath reference must (:func:`settled_reference`).

References: Shewchuk, J. R. (1997), Adaptive precision floating-point arithmetic and fast
robust geometric predicates, DCG 18(3); Ogita, Rump and Oishi (2005), Accurate sum and dot
product, SISC 26(6).
"""

from __future__ import annotations

import math
import sys
from decimal import Context, Decimal, localcontext
from fractions import Fraction

from phongcalc.model.plan import RATIONAL_COS_SQUARED, LightPlan, Plan, PointFacts, plan_scene
from phongcalc.model.plan import point_facts as exact_point_facts
from phongcalc.problem import Problem

exp, frexp, ldexp, log, log1p, sqrt = (
    math.exp, math.frexp, math.ldexp, math.log, math.log1p, math.sqrt
)

EPS = 2.0**-52  # float64's machine epsilon (2u)
U = 2.0**-53  # its unit roundoff
MAX = sys.float_info.max
TINY = sys.float_info.min  # smallest normal
SPLITTER = 2.0**27 + 1  # Dekker's splitter for Dot2's error-free product
# The engine's prescale() skips its scaling for largest components in [SAFE_LO, SAFE_HI].
SAFE_LO = math.sqrt(TINY) * 2.0**52
SAFE_HI = math.sqrt(MAX / 4)
SAFE_LO2, SAFE_HI2 = SAFE_LO**2, SAFE_HI**2
ONE_BELOW = 1.0 - EPS / 2  # the largest float below 1


class EngineNeededError(Exception):
    """This point is not one the fast path reproduces exactly; run the engine instead."""


# Conversions ------------------------------------------------------------------------------------
def to_float(q: Fraction) -> float:
    """q rounded to float64 (EngineNeededError beyond float64: the engine words that error).

    Reads the fraction's own integers: its ``numerator`` property costs five times the
    division (an AttributeError for a number that is not a Fraction sends the caller to the
    engine)."""
    try:
        return q._numerator / q._denominator
    except OverflowError:
        raise EngineNeededError from None


def direction(v) -> tuple[float, float, float]:
    return scaled(v)[0]


def scaled(v) -> tuple[tuple[float, float, float], int]:
    """The engine's ``FloatArith.vector``: v scaled by the exact power of two 2^−k that brings
    its largest component into [1, 2), then rounded, as float(x·2^−k) of each component.

    Rounding first and scaling after is the same where nothing is subnormal: that is checked,
    and so is the one place the binade can move (a largest component rounding up to 2^(k+1)).
    """
    a, b, c = v
    try:  # (the fractions' own integers: see to_float)
        x = a._numerator / a._denominator
        y = b._numerator / b._denominator
        z = c._numerator / c._denominator
    except OverflowError:
        raise EngineNeededError from None
    m = max(abs(x), abs(y), abs(z))
    if m == 0:
        if a._numerator or b._numerator or c._numerator:
            raise EngineNeededError  # below float64's range: the engine scales them first
        return (0.0, 0.0, 0.0), 0
    mant, e = math.frexp(m)
    k = e - 1  # 2^k ≤ m < 2^(k+1) for the rounded m
    if mant == 0.5 and not (
        (abs(x) == m and at_least_power_of_two(a, k))
        or (abs(y) == m and at_least_power_of_two(b, k))
        or (abs(z) == m and at_least_power_of_two(c, k))
    ):
        k -= 1  # the exact largest component lies below 2^k: it rounded up across the binade
    # A subnormal or lost component: rounding and scaling do not commute there.
    if (
        (abs(x) < TINY and (x or a._numerator))
        or (abs(y) < TINY and (y or b._numerator))
        or (abs(z) < TINY and (z or c._numerator))
    ):
        raise EngineNeededError
    x, y, z = math.ldexp(x, -k), math.ldexp(y, -k), math.ldexp(z, -k)
    if 0 < abs(x) < TINY or 0 < abs(y) < TINY or 0 < abs(z) < TINY:
        raise EngineNeededError
    return (x, y, z), k


def at_least_power_of_two(q: Fraction, k: int) -> bool:
    """|q| ≥ 2^k, exactly, in integers."""
    num, den = abs(q._numerator), q._denominator
    return num >= den << k if k >= 0 else num << -k >= den


def length(v) -> float:
    """The engine's ``FloatArith.length``: ‖v·2^−k‖·2^k of an exact vector."""
    if not any(v):
        return 0.0
    s, k = scaled(v)
    ss = (s[0] * s[0] + s[1] * s[1]) + s[2] * s[2]  # numpy's sum of three: in order
    try:
        x = math.ldexp(math.sqrt(ss), k)
    except OverflowError:
        raise EngineNeededError from None
    if x > MAX:
        raise EngineNeededError
    return x


def color(c) -> tuple[float, float, float]:
    a, b, d = c
    try:  # (the fractions' own integers: see to_float)
        return (a._numerator / a._denominator, b._numerator / b._denominator,
                d._numerator / d._denominator)
    except OverflowError:
        raise EngineNeededError from None


# The engine's float64 vector operations, on 3-tuples -----------------------------------------
def sum_squares(v) -> float:
    return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]


def prescale(v):
    m = max(abs(v[0]), abs(v[1]), abs(v[2]))
    if SAFE_LO <= m <= SAFE_HI:
        return v
    e = math.frexp(m if m > 0 else 1.0)[1]
    return (math.ldexp(v[0], -e), math.ldexp(v[1], -e), math.ldexp(v[2], -e))


def norm(v) -> float:
    ss = sum_squares(v)
    if not SAFE_LO2 <= ss <= SAFE_HI2:
        ss = sum_squares(prescale(v))
    return math.sqrt(ss)


def normalize(v):
    """v̂ = v/‖v‖ (the zero vector stays zero), as the engine rounds it."""
    s, ss = v, sum_squares(v)
    if not SAFE_LO2 <= ss <= SAFE_HI2:
        s = prescale(v)
        ss = sum_squares(s)
    n = math.sqrt(ss)
    if not n > 0:
        n = 1.0
    return (s[0] / n, s[1] / n, s[2] / n)


def two_product(a: float, b: float):
    p = a * b
    c = SPLITTER * a
    a_hi = c - (c - a)
    a_lo = a - a_hi
    c = SPLITTER * b
    b_hi = c - (c - b)
    b_lo = b - b_hi
    return p, a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)


def dot2(u, v) -> float:
    """u·v as if in twice the working precision (Ogita–Rump–Oishi Dot2), as the engine."""
    p, s = two_product(u[0], v[0])
    h, r = two_product(u[1], v[1])
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    p = x
    h, r = two_product(u[2], v[2])
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    return x + s


def dot2_flat(u0: float, u1: float, u2: float, v0: float, v1: float, v2: float) -> float:
    """:func:`dot2` of (u0, u1, u2) and (v0, v1, v2), its two_product written out: the same
    operations, without the tuples and the calls."""
    p = u0 * v0
    c = SPLITTER * u0
    a_hi = c - (c - u0)
    a_lo = u0 - a_hi
    c = SPLITTER * v0
    b_hi = c - (c - v0)
    b_lo = v0 - b_hi
    s = a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    h = u1 * v1
    c = SPLITTER * u1
    a_hi = c - (c - u1)
    a_lo = u1 - a_hi
    c = SPLITTER * v1
    b_hi = c - (c - v1)
    b_lo = v1 - b_hi
    r = a_lo * b_lo - (((h - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    p = x
    h = u2 * v2
    c = SPLITTER * u2
    a_hi = c - (c - u2)
    a_lo = u2 - a_hi
    c = SPLITTER * v2
    b_hi = c - (c - v2)
    b_lo = v2 - b_hi
    r = a_lo * b_lo - (((h - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    return x + s


def clip1(x: float) -> float:
    return -1.0 if x < -1 else 1.0 if x > 1 else x


def cosine(u, v) -> float:
    su, sv = prescale(u), prescale(v)
    d = norm(su) * norm(sv)
    if not d > 0 or d == math.inf:
        raise EngineNeededError
    return clip1(dot2(su, sv) / d)


def cosine_of_directions(u, v) -> float:
    """:func:`cosine` of two vectors from :func:`direction` (largest component in [1, 2)):
    there the engine's prescaling changes nothing and its squares are safe, so it is skipped.
    """
    d = math.sqrt(sum_squares(u)) * math.sqrt(sum_squares(v))
    if not d > 0:
        raise EngineNeededError
    return clip1(dot2(u, v) / d)


def one_minus_dot(u, v) -> float:
    w = (u[0] - v[0], u[1] - v[1], u[2] - v[2])
    x = sum_squares(w) / 2
    return 0.0 if x < 0 else 2.0 if x > 2 else x


def reflect(L_hat, N_hat, N_dot_L: float):
    """R̂ = 2N̂(N̂·L̂) − L̂, renormalized (GLSL's reflect(−L̂, N̂))."""
    return normalize((2 * N_hat[0] * N_dot_L - L_hat[0], 2 * N_hat[1] * N_dot_L - L_hat[1],
                      2 * N_hat[2] * N_dot_L - L_hat[2]))


def half_vector(L_hat, V_hat):
    return normalize((L_hat[0] + V_hat[0], L_hat[1] + V_hat[1], L_hat[2] + V_hat[2]))


def power_one_minus(d: float, n: Fraction, nf: float) -> float:
    """(1 − d)^n = exp(n·log1p(−d)) for d in [0, 2]: 0 where d ≥ 1, 1 where n = 0
    (``n`` exact, ``nf`` its float)."""
    if n == 0:
        return 1.0
    value = math.exp(nf * math.log1p(-min(d, ONE_BELOW)))
    return value if d < 1 else 0.0 * value


def power(x: float, e: Fraction) -> float:
    """x^e for x ≥ 0 (the spot exponent) as exp(e·log x), with 0^0 = 1."""
    if e == 0:
        return 1.0
    return math.exp(to_float(e) * math.log(x)) if x > 0 else 0.0


def max0(x: float) -> float:
    return x if x >= 0 or x != x else 0.0  # numpy's maximum keeps −0 and NaN


def clamp(x: float) -> float:
    return 0.0 if x < 0 else 1.0 if x > 1 else x


def finite(c):
    if not (math.isfinite(c[0]) and math.isfinite(c[1]) and math.isfinite(c[2])):
        raise EngineNeededError  # the engine reports the overflow in its own words
    return c


# Exact facts, decided in floats with a rigorous error bound (Shewchuk's filter) -----------------
class Facts:
    """:class:`phongcalc.model.plan.PointFacts` as the fast path carries them (a plain slotted
    object: a frozen dataclass costs microseconds to make)."""

    __slots__ = ("N_dot_L_sign", "spec_sign", "mirror", "half_undefined", "inside_cone")

    def __init__(self, N_dot_L_sign, spec_sign=None, mirror=False, half_undefined=False,
                 inside_cone=None):
        self.N_dot_L_sign, self.spec_sign, self.mirror = N_dot_L_sign, spec_sign, mirror
        self.half_undefined, self.inside_cone = half_undefined, inside_cone

    def as_point_facts(self) -> PointFacts:
        return PointFacts(
            self.N_dot_L_sign, self.spec_sign, self.mirror, self.half_undefined, self.inside_cone
        )


def point_facts(problem: Problem, light, N, V, L):
    """The plan's point facts of one light, decided in floats where a rigorous error bound
    settles them and exactly (:func:`integer_facts`) where it does not.

    ``N``, ``V``, ``L`` are the exact vectors scaled by powers of two (signs unchanged: every
    test is homogeneous) and rounded, each component within a relative u of its exact value.
    A polynomial of degree d in them then moves by at most about d·u·Σ|monomials| from its
    exact value, and its float evaluation adds γ_k·Σ|monomials| (Higham, Thm. 3.1): a value
    beyond 32u (degree 2) or 48u (degree 4) of Σ|monomials| has the sign of the exact value.
    """
    if light.spot_direction is not None:
        return exact_point_facts(problem, light)  # the cone test: plan.py's own
    n0, n1, n2 = N
    l0, l1, l2 = L
    p0, p1, p2 = n0 * l0, n1 * l1, n2 * l2
    NL = p0 + p1 + p2
    aNL = abs(p0) + abs(p1) + abs(p2)
    if not abs(NL) > 32 * U * aNL + 1e-300:
        return integer_facts(problem, light)
    sNL = 1 if NL > 0 else -1
    v0, v1, v2 = V
    q0, q1, q2 = n0 * v0, n1 * v1, n2 * v2
    NV = q0 + q1 + q2
    aNV = abs(q0) + abs(q1) + abs(q2)
    if problem.model == "phong":
        # The sign of R̂·V̂ is the sign of r·V = 2(N·L)(N·V) − (N·N)(L·V).
        NN = n0 * n0 + n1 * n1 + n2 * n2
        w0, w1, w2 = l0 * v0, l1 * v1, l2 * v2
        LV = w0 + w1 + w2
        rV = 2 * NL * NV - NN * LV
        scale = 2 * aNL * aNV + NN * (abs(w0) + abs(w1) + abs(w2))
        if not abs(rV) > 48 * U * scale + 1e-300:  # (underflow counts far below 1e-300)
            return integer_facts(problem, light)
        if rV > 0:
            # R̂ = V̂ exactly only when r ∥ V: unless r×V is far from 0, the exact test.
            r0, r1, r2 = 2 * NL * n0 - NN * l0, 2 * NL * n1 - NN * l1, 2 * NL * n2 - NN * l2
            c = max(abs(r1 * v2 - r2 * v1), abs(r2 * v0 - r0 * v2), abs(r0 * v1 - r1 * v0))
            size = (2 * aNL * max(abs(n0), abs(n1), abs(n2)) + NN * max(abs(l0), abs(l1), abs(l2)))
            if c <= 256 * U * size * max(abs(v0), abs(v1), abs(v2)) + 1e-300:
                return integer_facts(problem, light)
            return Facts(sNL, 1)
        return Facts(sNL, -1)
    # Blinn-Phong: N̂·Ĥ > 0 needs an exact look at Ĥ ∥ N̂ and at L̂ = −V̂; only the case where
    # both cosines are clearly negative (no highlight) is decided here.
    if sNL < 0 and NV < 0 and abs(NV) > 32 * U * aNV + 1e-300:
        LV = l0 * v0 + l1 * v1 + l2 * v2
        cross_size = max(abs(l1 * v2 - l2 * v1), abs(l2 * v0 - l0 * v2), abs(l0 * v1 - l1 * v0))
        if not (LV < 0 and cross_size <= 64 * U * math.sqrt(sum_squares(L) * sum_squares(V))):
            return Facts(-1, -1)
    return integer_facts(problem, light)


def integers(v) -> tuple[int, int, int]:
    """v times the positive integer that clears its denominators: the same direction, so
    every sign and parallelism test of the plan is unchanged (each is homogeneous)."""
    a, b, c = v
    da, db, dc = a._denominator, b._denominator, c._denominator
    m = da if da == db == dc else math.lcm(da, db, dc)
    return (a._numerator * (m // da), b._numerator * (m // db), c._numerator * (m // dc))


def idot(a, b) -> int:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def icross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def isign(x: int) -> int:
    return (x > 0) - (x < 0)


def integer_facts(problem: Problem, light) -> PointFacts:
    """:func:`phongcalc.model.plan.point_facts` of a light without a spot cone, in integers
    (Python's
    integers are exact and many times faster than fractions): the exact fallback."""
    N, V = integers(problem.N), integers(problem.V)
    L = integers(problem.light_vector(light))
    NL = idot(N, L)
    if problem.model == "phong":
        NN = idot(N, N)
        r = tuple(2 * NL * n - NN * l for n, l in zip(N, L, strict=True))
        rV = idot(r, V)
        mirror = rV > 0 and not any(icross(r, V))
        return PointFacts(isign(NL), isign(rV), mirror, False, None)
    LV = idot(L, V)
    if LV < 0 and not any(icross(L, V)):
        return PointFacts(isign(NL), 0, False, True, None)
    NV, LL, VV = idot(N, V), idot(L, L), idot(V, V)
    sa, sb = isign(NL), isign(NV)
    if sa == sb or sb == 0:
        s = sa
    elif sa == 0:
        s = sb
    else:  # sign(NL/√LL + NV/√VV) through the squares
        s = sa * isign(NL * NL * VV - NV * NV * LL)
    c1, c2 = icross(L, N), icross(V, N)
    parallel = not any(icross(c1, c2)) and idot(c1, c2) <= 0 and idot(c1, c1) * VV == idot(
        c2, c2
    ) * LL
    return PointFacts(isign(NL), s, parallel and s > 0, False, None)


# The shading ------------------------------------------------------------------------------------
def check_covered(problem: Problem) -> None:
    """EngineNeededError for what this path leaves to the engine."""
    for light in problem.lights:
        if light.spot_direction is not None:
            cutoff = light.spot_cutoff
            if cutoff == 180 or cutoff not in RATIONAL_COS_SQUARED:
                # 180°: OpenGL's "no spotlight" (the engine's semantics are being settled);
                # other irrational cutoffs: the cone test runs in mpmath.
                raise EngineNeededError


def colour(problem: Problem) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(I, I_unclamped) of the problem's point in float64, nothing recorded: the fast path.

    The same numbers as ``shade(problem, "float64")`` (see the module's note on exp and
    log1p); raises :class:`EngineNeededError` where it leaves the point to the engine, and
    the engine's own errors otherwise.

    >>> from phongcalc.input.toml import load_problem
    >>> colour(load_problem("problems/q08-point-p.toml"))[0]
    (1.0, 1.0, 0.0)
    """
    try:
        return quick_colour(problem)
    except AttributeError:  # a number that is not a Fraction (a Problem made by hand)
        raise EngineNeededError from None


# colour() in one function ---------------------------------------------------------------------
# shade(problem, plan=None, record=False) after check_covered(problem), operation for operation,
# with its calls, tuples and plan objects folded into local variables: the same floats in the
# same order (tests/test_fastpoint.py holds the two bit for bit on thousands of seeded scenes),
# at about half the cost. The uncommon branches (attenuation, spotlights, Blinn-Phong, a
# normal outside the safe range, doubtful signs) call the same helpers shade() calls.


def quick_direction(v) -> tuple[float, float, float]:
    """:func:`direction`, the same floats and the same refusals, in fewer operations: the
    scaling by 2^−k is a multiplication (exact, or correctly rounded as ldexp where the result
    is subnormal, which is refused either way)."""
    a, b, c = v
    try:
        x = a._numerator / a._denominator
        y = b._numerator / b._denominator
        z = c._numerator / c._denominator
    except OverflowError:
        raise EngineNeededError from None
    ax = x if x >= 0 else -x
    ay = y if y >= 0 else -y
    az = z if z >= 0 else -z
    m = ax if ax >= ay else ay
    if az > m:
        m = az
    if m == 0:
        if a._numerator or b._numerator or c._numerator:
            raise EngineNeededError
        return (0.0, 0.0, 0.0)
    mant, k = frexp(m)
    k -= 1
    if mant == 0.5 and not (
        (ax == m and at_least_power_of_two(a, k))
        or (ay == m and at_least_power_of_two(b, k))
        or (az == m and at_least_power_of_two(c, k))
    ):
        k -= 1
    if (
        (ax < TINY and (x or a._numerator))
        or (ay < TINY and (y or b._numerator))
        or (az < TINY and (z or c._numerator))
    ):
        raise EngineNeededError
    if k == 0:
        return (x, y, z)
    f = ldexp(1.0, -k)  # exact: k lies in [−1023, 1023]
    x, y, z = x * f, y * f, z * f
    if k > 0 and ((-TINY < x < TINY and x) or (-TINY < y < TINY and y)
                  or (-TINY < z < TINY and z)):  # 0 < |x| < TINY: a subnormal result
        raise EngineNeededError
    return (x, y, z)


def quick_colour(problem: Problem):
    """(I, I_unclamped) as ``shade(problem, record=False)`` gives them (see :func:`colour`)."""
    lights = problem.lights
    for light in lights:  # check_covered
        if light.spot_direction is not None:
            cutoff = light.spot_cutoff
            if cutoff == 180 or cutoff not in RATIONAL_COS_SQUARED:
                raise EngineNeededError
    if problem.sweep is not None or problem.sphere is not None or problem.occluders:
        raise EngineNeededError  # a sweep or a sphere
    N = quick_direction(problem.N)
    ks = problem.k_s
    s0, s1, s2 = ks[0]._numerator, ks[1]._numerator, ks[2]._numerator
    needs_V = bool(lights) and bool(s0 or s1 or s2)
    V = quick_direction(problem.V) if needs_V else None
    phong = problem.model == "phong"
    n0, n1, n2 = N
    ssN = n0 * n0 + n1 * n1 + n2 * n2
    rN = sqrt(ssN)  # (cosine_of_directions' √(N·N), whatever the range)
    N_hat = (n0 / rN, n1 / rN, n2 / rN) if SAFE_LO2 <= ssN <= SAFE_HI2 else normalize(N)
    if V is not None:
        v0, v1, v2 = V
        ssV = v0 * v0 + v1 * v1 + v2 * v2
        if SAFE_LO2 <= ssV <= SAFE_HI2:
            rV = sqrt(ssV)
            V_hat = (v0 / rV, v1 / rV, v2 / rV)
        else:
            V_hat = normalize(V)
    else:
        v0, v1, v2 = N  # point_facts(…, V if V is not None else N, …)
        V_hat = None
    I_a, k_a = problem.I_a, problem.k_a
    try:
        ar = (I_a[0]._numerator / I_a[0]._denominator) * (k_a[0]._numerator / k_a[0]._denominator)
        ag = (I_a[1]._numerator / I_a[1]._denominator) * (k_a[1]._numerator / k_a[1]._denominator)
        ab = (I_a[2]._numerator / I_a[2]._denominator) * (k_a[2]._numerator / k_a[2]._denominator)
        kd = problem.k_d
        d0, d1, d2 = kd[0]._numerator, kd[1]._numerator, kd[2]._numerator
        kdr, kdg, kdb = d0 / kd[0]._denominator, d1 / kd[1]._denominator, d2 / kd[2]._denominator
        ksr, ksg, ksb = s0 / ks[0]._denominator, s1 / ks[1]._denominator, s2 / ks[2]._denominator
    except OverflowError:
        raise EngineNeededError from None
    n = problem.n
    n_zero = not n._numerator
    nf = to_float(n) if needs_V else 0.0
    gate = problem.gate_specular
    dr = dg = db = sr = sg = sb = 0.0
    # Each light: its direction (for every light, as shade() makes them all first), its plan
    # (quick_light_plans: what it lights, its filtered sign facts), then its terms.
    for light in lights:
        L_exact = light.L if light.L is not None else problem.light_vector(light)
        L = quick_direction(L_exact)
        I_L = light.I_L
        i0, i1, i2 = I_L[0]._numerator, I_L[1]._numerator, I_L[2]._numerator
        diffuse = bool((i0 and d0) or (i1 and d1) or (i2 and d2))
        specular = bool((i0 and s0) or (i1 and s1) or (i2 and s2))
        if (not diffuse and not specular) or light.in_shadow:
            continue
        l0, l1, l2 = L
        facts = None
        if light.spot_direction is None and phong:  # point_facts' Phong branch, inline
            p0, p1, p2 = n0 * l0, n1 * l1, n2 * l2
            NL = p0 + p1 + p2
            aNL = abs(p0) + abs(p1) + abs(p2)
            if abs(NL) > 32 * U * aNL + 1e-300:
                sNL = 1 if NL > 0 else -1
                q0, q1, q2 = n0 * v0, n1 * v1, n2 * v2
                NV = q0 + q1 + q2
                aNV = abs(q0) + abs(q1) + abs(q2)
                NN = n0 * n0 + n1 * n1 + n2 * n2
                w0, w1, w2 = l0 * v0, l1 * v1, l2 * v2
                LV = w0 + w1 + w2
                r_V = 2 * NL * NV - NN * LV
                scale = 2 * aNL * aNV + NN * (abs(w0) + abs(w1) + abs(w2))
                if abs(r_V) > 48 * U * scale + 1e-300:
                    if r_V > 0:
                        r0 = 2 * NL * n0 - NN * l0
                        r1 = 2 * NL * n1 - NN * l1
                        r2 = 2 * NL * n2 - NN * l2
                        c = max(abs(r1 * v2 - r2 * v1), abs(r2 * v0 - r0 * v2),
                                abs(r0 * v1 - r1 * v0))
                        size = (2 * aNL * max(abs(n0), abs(n1), abs(n2))
                                + NN * max(abs(l0), abs(l1), abs(l2)))
                        if c > 256 * U * size * max(abs(v0), abs(v1), abs(v2)) + 1e-300:
                            facts = spec_sign = 1
                    else:
                        facts = spec_sign = -1
        if facts is None:
            f = point_facts(problem, light, N, V if V is not None else N, L)
            if f.inside_cone is False:
                continue
            sNL, spec_sign, mirror, half_undefined = (
                f.N_dot_L_sign, f.spec_sign, f.mirror, f.half_undefined
            )
            inside_cone = f.inside_cone
        else:
            mirror = half_undefined = False
        if specular and gate and sNL <= 0:
            specular = False
        try:
            Ir = I_L[0]._numerator / I_L[0]._denominator
            Ig = I_L[1]._numerator / I_L[1]._denominator
            Ib = I_L[2]._numerator / I_L[2]._denominator
        except OverflowError:
            raise EngineNeededError from None
        ssL = l0 * l0 + l1 * l1 + l2 * l2
        rL = sqrt(ssL)
        L_hat = (l0 / rL, l1 / rL, l2 / rL) if SAFE_LO2 <= ssL <= SAFE_HI2 else normalize(L)
        # cosine_of_directions(N, L): Dot2 over the lengths, clipped
        d = rN * rL
        if not d > 0:
            raise EngineNeededError
        raw = dot2_flat(n0, n1, n2, l0, l1, l2) / d
        raw = -1.0 if raw < -1 else 1.0 if raw > 1 else raw
        if sNL == 0:
            raw = 0.0
        N_dot_L = (raw if raw >= 0 or raw != raw else 0.0) if sNL > 0 else 0.0
        scale = None
        if light.attenuation is not None:
            a, b, c = (to_float(q) for q in light.attenuation)
            dist = length(L_exact)
            try:
                att = 1 / (a + b * dist + c * dist * dist)
            except ZeroDivisionError:
                raise EngineNeededError from None
            if not math.isfinite(att):
                raise EngineNeededError
            scale = att
        if light.spot_direction is not None:
            D = direction(light.spot_direction)
            spot_cos = cosine_of_directions((-l0, -l1, -l2), D)
            spot_f = power(max0(spot_cos), light.spot_exponent) if inside_cone else 0.0
            scale = spot_f if scale is None else scale * spot_f
        if diffuse:
            f = N_dot_L if scale is None else N_dot_L * scale
            dr, dg, db = dr + f * (Ir * kdr), dg + f * (Ig * kdg), db + f * (Ib * kdb)
        if specular:
            if phong:  # reflect(L_hat, N_hat, raw): R̂ = 2N̂(N̂·L̂) − L̂, renormalized
                u0 = 2 * N_hat[0] * raw - L_hat[0]
                u1 = 2 * N_hat[1] * raw - L_hat[1]
                u2 = 2 * N_hat[2] * raw - L_hat[2]
                ss = u0 * u0 + u1 * u1 + u2 * u2
                if SAFE_LO2 <= ss <= SAFE_HI2:
                    ru = sqrt(ss)
                    u0, u1, u2 = u0 / ru, u1 / ru, u2 / ru
                else:
                    u0, u1, u2 = normalize((u0, u1, u2))
                w0, w1, w2 = V_hat
            else:
                u0, u1, u2 = N_hat
                w0, w1, w2 = half_vector(L_hat, V_hat)
            # one_minus_dot(u, w): ‖u − w‖²/2, in [0, 2]
            x, y, z = u0 - w0, u1 - w1, u2 - w2
            gap = (x * x + y * y + z * z) / 2
            gap = 0.0 if gap < 0 else 2.0 if gap > 2 else gap
            if mirror:
                gap = 0.0
            elif spec_sign == 0:
                gap = 1.0
            far = gap > 0.5
            spec_dot_raw = dot2_flat(u0, u1, u2, w0, w1, w2) if far else 1.0 - gap
            if half_undefined:
                spec_dot_raw = 0.0
            if not (spec_sign or 0) > 0:
                spec_factor = 1.0 if n_zero else 0.0
            elif n_zero:
                spec_factor = 1.0
            elif far:
                x = spec_dot_raw if spec_dot_raw >= 0 or spec_dot_raw != spec_dot_raw else 0.0
                spec_factor = exp(nf * log(x)) if x > 0 else 0.0
            else:
                value = exp(nf * log1p(-(gap if gap < ONE_BELOW else ONE_BELOW)))
                spec_factor = value if gap < 1 else 0.0 * value
            f = spec_factor if scale is None else spec_factor * scale
            sr, sg, sb = sr + f * (Ir * ksr), sg + f * (Ig * ksg), sb + f * (Ib * ksb)
    r, g, b = (ar + dr) + sr, (ag + dg) + sg, (ab + db) + sb
    if (r - r) or (g - g) or (b - b):  # finite(): x − x is 0 for a finite x, else NaN (true)
        raise EngineNeededError
    I_unclamped = (r, g, b)
    return (
        (0.0 if r < 0 else 1.0 if r > 1 else r, 0.0 if g < 0 else 1.0 if g > 1 else g,
         0.0 if b < 0 else 1.0 if b > 1 else b),
        I_unclamped,
    )


def shade(problem: Problem, plan: Plan | None = None, record: bool = True):
    """Shade the problem's point as :func:`phongcalc.model.engine.shade` does in float64.

    With ``record`` a :class:`~phongcalc.model.engine.Shading` (every value, for :func:`derive`);
    without, only (I, I_unclamped). ``plan`` defaults to the exact plan where recording (the
    derivation's sentences come from it) and to the filtered one otherwise.
    """
    if not problem.is_point:
        raise EngineNeededError  # sweeps and spheres are answered by phongcalc.model.scene
    N = direction(problem.N)
    light_vectors = [problem.light_vector(light) for light in problem.lights]
    Lf = [direction(L) for L in light_vectors]
    if plan is None and record:
        plan = plan_scene(problem, point=True)
    if plan is not None:
        needs_V = plan.needs_V
    else:
        needs_V = bool(problem.lights) and any(x._numerator for x in problem.k_s)
    V = direction(problem.V) if needs_V else None
    lights = plan.lights if plan is not None else quick_light_plans(problem, N, V, Lf)
    channels = plan.channels if plan is not None else (True, True, True)
    ambient_on = plan.ambient if plan is not None else True
    N_hat = normalize(N)
    V_hat = normalize(V) if V is not None else None
    if ambient_on:
        I_a, k_a = color(problem.I_a), color(problem.k_a)
        ambient = products(I_a, k_a, channels)
    else:
        ambient = (0.0, 0.0, 0.0)
    k_d, k_s = color(problem.k_d), color(problem.k_s)
    n = problem.n
    nf = to_float(n) if needs_V else 0.0  # (beyond float64: EngineNeededError, the engine says so)
    dr = dg = db = sr = sg = sb = 0.0
    records = []
    for lp, light, L_exact, L in zip(lights, problem.lights, light_vectors, Lf, strict=True):
        rec = light_record(lp) if record else None
        if record:
            records.append(rec)
        if not lp.included:
            continue
        facts = lp.facts
        I_L = color(light.I_L)
        L_hat = normalize(L)
        raw = cosine_of_directions(N, L)
        if facts.N_dot_L_sign == 0:
            raw = 0.0
        lit = facts.N_dot_L_sign > 0
        N_dot_L = max0(raw) if lit else 0.0
        scale = None
        att = spot_cos = spot_f = None
        if lp.attenuation:
            a, b, c = (to_float(x) for x in light.attenuation)
            d = length(L_exact)
            try:
                att = 1 / (a + b * d + c * d * d)
            except ZeroDivisionError:
                raise EngineNeededError from None
            if not math.isfinite(att):
                raise EngineNeededError
            scale = att
        if lp.spotlight:
            D = direction(light.spot_direction)
            spot_cos = cosine_of_directions((-L[0], -L[1], -L[2]), D)
            e = light.spot_exponent
            spot_f = power(max0(spot_cos), e) if facts.inside_cone else 0.0
            scale = spot_f if scale is None else scale * spot_f
        diffuse = specular = None
        R_hat = H_hat = spec_dot_raw = spec_dot = spec_factor = None
        if lp.diffuse:
            f = N_dot_L if scale is None else N_dot_L * scale
            diffuse = scaled_products(f, I_L, k_d, channels)
            dr, dg, db = dr + diffuse[0], dg + diffuse[1], db + diffuse[2]
        if lp.specular:
            if problem.model == "phong":
                R_hat = reflect(L_hat, N_hat, raw)
                u, v = R_hat, V_hat
            else:
                H_hat = half_vector(L_hat, V_hat)
                u, v = N_hat, H_hat
            gap = one_minus_dot(u, v)
            if facts.mirror:
                gap = 0.0
            elif facts.spec_sign == 0:
                gap = 1.0
            # Far from the mirror (u·v < 1/2) the engine takes the dot product itself and
            # (u·v)^n = exp(n·log(u·v)); near it 1 − ‖u − v‖²/2 and exp(n·log1p(−gap)).
            far = gap > 0.5
            spec_dot_raw = dot2(u, v) if far else 1.0 - gap
            if facts.half_undefined:
                spec_dot_raw = 0.0
            positive = (facts.spec_sign or 0) > 0
            spec_dot = spec_dot_raw if positive else 0.0
            if not positive:
                spec_factor = 1.0 if n == 0 else 0.0
            elif far:
                spec_factor = power(max0(spec_dot_raw), n)
            else:
                spec_factor = power_one_minus(gap, n, nf)
            f = spec_factor if scale is None else spec_factor * scale
            specular = scaled_products(f, I_L, k_s, channels)
            sr, sg, sb = sr + specular[0], sg + specular[1], sb + specular[2]
        if record:
            rec.L_hat, rec.N_dot_L_raw, rec.N_dot_L = L_hat, raw, N_dot_L
            if lp.attenuation:
                rec.distance, rec.attenuation = d, att
            rec.spot_cos, rec.spot = spot_cos, spot_f
            rec.R_hat, rec.H_hat = R_hat, H_hat
            rec.spec_dot_raw, rec.spec_dot, rec.spec_factor = spec_dot_raw, spec_dot, spec_factor
            rec.spec_gap = None if not lp.specular or far else gap  # raised as (1 − gap)^n
            rec.diffuse, rec.specular = diffuse, specular
    I_unclamped = finite(((ambient[0] + dr) + sr, (ambient[1] + dg) + sg, (ambient[2] + db) + sb))
    I = (clamp(I_unclamped[0]), clamp(I_unclamped[1]), clamp(I_unclamped[2]))
    if not record:
        return I, I_unclamped
    from phongcalc.model.engine import Shading

    return Shading(
        problem, FLOAT64, plan, N_hat, V_hat, ambient, records,
        (dr, dg, db), (sr, sg, sb), I_unclamped, I,
    )


def products(a, b, channels):
    """a ⊙ b in the planned channels (the engine's color_product)."""
    r, g, b_ = channels
    return (a[0] * b[0] if r else 0.0, a[1] * b[1] if g else 0.0, a[2] * b[2] if b_ else 0.0)


def scaled_products(f: float, a, b, channels):
    """f·(a ⊙ b) in the planned channels (the engine's color_scale of color_product)."""
    r, g, b_ = channels
    return (f * (a[0] * b[0]) if r else 0.0, f * (a[1] * b[1]) if g else 0.0,
            f * (a[2] * b[2]) if b_ else 0.0)


def light_record(lp: LightPlan):
    from phongcalc.model.engine import LightShading

    return LightShading(lp.index, lp)


class QuickPlan:
    """One light's part of the plan for :func:`colour`: the fields :func:`shade` reads."""

    __slots__ = ("index", "included", "diffuse", "specular", "attenuation", "spotlight", "facts")

    def __init__(self, index, included, diffuse=False, specular=False, attenuation=False,
                 spotlight=False, facts=None):
        self.index, self.included, self.diffuse, self.specular = index, included, diffuse, specular
        self.attenuation, self.spotlight, self.facts = attenuation, spotlight, facts


def quick_light_plans(problem: Problem, N, V, Lf) -> list[QuickPlan]:
    """The plan's per-light decisions for :func:`colour`, without its sentences: zero tests
    on exact coefficients (x·y = 0 iff x = 0 or y = 0, no multiplication) and filtered facts.
    """
    d0, d1, d2 = (x._numerator for x in problem.k_d)  # x·y = 0 iff x = 0 or y = 0
    s0, s1, s2 = (x._numerator for x in problem.k_s)
    plans = []
    for i, light in enumerate(problem.lights):
        I_L = light.I_L
        i0, i1, i2 = I_L[0]._numerator, I_L[1]._numerator, I_L[2]._numerator
        diffuse = bool((i0 and d0) or (i1 and d1) or (i2 and d2))
        specular = bool((i0 and s0) or (i1 and s1) or (i2 and s2))
        if (not diffuse and not specular) or light.in_shadow:
            plans.append(QuickPlan(i, False))
            continue
        facts = point_facts(problem, light, N, V if V is not None else N, Lf[i])
        if facts.inside_cone is False:
            plans.append(QuickPlan(i, False))
            continue
        if specular and problem.gate_specular and facts.N_dot_L_sign <= 0:
            specular = False
        plans.append(
            QuickPlan(
                i, True, diffuse, specular, light.attenuation is not None,
                light.spot_direction is not None, facts,
            )
        )
    return plans


# The backend object a Shading carries: names, floats and texts for the derivation --------------
def float64_text(x: float) -> str:
    """The shortest decimal that reads back as x, laid out as numpy's ``format_float_*``
    with ``unique=True, trim="-"`` (positional from 1e-4 to 1e6, else scientific).

    >>> float64_text(0.7071067811865476), float64_text(1.0), float64_text(1.5e-07)
    ('0.7071067811865476', '1', '1.5e-07')
    """
    if x == 0:
        return "0"
    sign = "-" if x < 0 else ""
    digits, exponent = shortest_digits(abs(x))  # x = 0.d1d2… × 10^exponent
    if 1e-4 <= abs(x) < 1e6:
        if exponent <= 0:
            return f"{sign}0.{'0' * -exponent}{digits}"
        if len(digits) <= exponent:
            return sign + digits + "0" * (exponent - len(digits))
        return f"{sign}{digits[:exponent]}.{digits[exponent:]}"
    e = exponent - 1
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return f"{sign}{mantissa}e{'-' if e < 0 else '+'}{abs(e):02d}"


def shortest_digits(x: float) -> tuple[str, int]:
    """(digits, exponent) of Python's shortest round-trip repr: x = 0.digits × 10^exponent."""
    text = repr(x)
    mantissa, _, exp = text.partition("e")
    exp10 = int(exp) if exp else 0
    whole, _, frac = mantissa.partition(".")
    if frac == "0":
        frac = ""
    digits = (whole + frac).lstrip("0")
    lead = len(whole) if whole != "0" else -(len(frac) - len(frac.lstrip("0")))
    digits = digits.rstrip("0") or "0"
    return digits, lead + exp10


class Float64Point:
    """The float64 backend as a :class:`~phongcalc.model.engine.Shading` names it for
    :func:`derive`:
    its values are Python floats and 3-tuples of them."""

    name = "float64"
    exact = False

    @staticmethod
    def floats(x):
        return tuple(float(c) for c in x) if isinstance(x, tuple) else float(x)

    @staticmethod
    def texts(x) -> list[str]:
        return [float64_text(c) for c in x] if isinstance(x, tuple) else [float64_text(x)]

    @staticmethod
    def cos_degrees(degrees: Fraction) -> float:
        """cos(degrees) in float64, exact where it is rational (as the engine's float backend)."""
        from phongcalc.model.arith import RATIONAL_COSINES

        exact = RATIONAL_COSINES.get(degrees)
        return float(exact) if exact is not None else math.cos(math.radians(float(degrees)))


FLOAT64 = Float64Point()


# The reference, in decimal ---------------------------------------------------------------
class DecimalPoint:
    """The engine's mpmath reference's formulas (:class:`phongcalc.model.arith.MpArith`) in
    :mod:`decimal`."""

    exact = False

    def __init__(self, digits: int):
        self.name = f"decimal:{digits}"
        self.digits = digits
        self.ctx = Context(prec=digits, Emax=10**18 - 1, Emin=-(10**18) + 1)

    @staticmethod
    def floats(x):
        return tuple(float(c) for c in x) if isinstance(x, tuple) else float(x)

    def scalar(self, q: Fraction) -> Decimal:
        return Decimal(q.numerator) / Decimal(q.denominator)

    def vector(self, v):
        return tuple(self.scalar(x) for x in v)

    def dot(self, u, v) -> Decimal:
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    def norm(self, v) -> Decimal:
        return self.dot(v, v).sqrt()

    def normalize(self, v):
        n = self.norm(v)
        return tuple(Decimal(0) for _ in v) if n == 0 else tuple(x / n for x in v)

    def cosine(self, u, v) -> Decimal:
        c = self.dot(u, v) / (self.norm(u) * self.norm(v))
        return max(Decimal(-1), min(Decimal(1), c))

    def one_minus_dot(self, u, v) -> Decimal:
        w = tuple(a - b for a, b in zip(u, v, strict=True))
        return self.dot(w, w) / 2

    def log1p_neg(self, d: Decimal) -> Decimal:
        """log(1 − d), with the digits 1 − d would lose carried."""
        extra = max(0, -d.adjusted()) + 5 if d else 0
        with localcontext(self.ctx) as c:
            c.prec = self.digits + extra
            return (1 - d).ln()

    def power_one_minus(self, d: Decimal, n: Fraction) -> Decimal:
        if n == 0 or d == 0:
            return Decimal(1)
        if d >= 1:
            return Decimal(0)
        return (self.scalar(n) * self.log1p_neg(d)).exp()

    def power(self, x: Decimal, e: Fraction) -> Decimal:
        if e == 0:
            return Decimal(1)
        return Decimal(0) if x <= 0 else (self.scalar(e) * x.ln()).exp()


def reference_shading(problem: Problem, plan: Plan, digits: int):
    """The problem's point in ``digits``-digit decimals, the engine's mpmath reference's way."""
    from phongcalc.model.engine import LightShading, Shading

    ar = DecimalPoint(digits)
    zero = Decimal(0)
    with localcontext(ar.ctx):
        N_hat = ar.normalize(ar.vector(problem.N))
        V_hat = ar.normalize(ar.vector(problem.V)) if plan.needs_V else None
        channels = plan.channels

        def product(a, b):
            return tuple(
                ar.scalar(x) * ar.scalar(y) if on else zero
                for x, y, on in zip(a, b, channels, strict=True)
            )

        ambient = product(problem.I_a, problem.k_a) if plan.ambient else (zero,) * 3
        diffuse_sum, specular_sum = [zero] * 3, [zero] * 3
        records = []
        for lp, light in zip(plan.lights, problem.lights, strict=True):
            rec = LightShading(lp.index, lp)
            records.append(rec)
            if not lp.included:
                continue
            facts = lp.facts
            L = ar.vector(problem.light_vector(light))
            rec.L_hat = ar.normalize(L)
            raw = ar.cosine(ar.vector(problem.N), L)
            if facts.N_dot_L_sign == 0:
                raw = zero
            rec.N_dot_L_raw = raw
            rec.N_dot_L = (raw if raw > 0 else zero) if facts.N_dot_L_sign > 0 else zero
            scale = None
            if lp.attenuation:
                a, b, c = (ar.scalar(x) for x in light.attenuation)
                d = ar.norm(L)
                rec.distance = d
                rec.attenuation = scale = 1 / (a + b * d + c * d * d)
            if lp.spotlight:
                D = ar.vector(light.spot_direction)
                rec.spot_cos = ar.cosine(tuple(-x for x in L), D)
                cos0 = rec.spot_cos if rec.spot_cos > 0 else zero
                rec.spot = ar.power(cos0, light.spot_exponent) if facts.inside_cone else zero
                scale = rec.spot if scale is None else scale * rec.spot
            if lp.diffuse:
                f = rec.N_dot_L if scale is None else rec.N_dot_L * scale
                rec.diffuse = tuple(f * x for x in product(light.I_L, problem.k_d))
                diffuse_sum = [s + x for s, x in zip(diffuse_sum, rec.diffuse, strict=True)]
            if lp.specular:
                if problem.model == "phong":
                    ndl = rec.N_dot_L_raw
                    rec.R_hat = ar.normalize(
                        tuple(2 * n * ndl - l for n, l in zip(N_hat, rec.L_hat, strict=True))
                    )
                    u, v = rec.R_hat, V_hat
                else:
                    rec.H_hat = ar.normalize(
                        tuple(a + b for a, b in zip(rec.L_hat, V_hat, strict=True))
                    )
                    u, v = N_hat, rec.H_hat
                gap = ar.one_minus_dot(u, v)
                if facts.mirror:
                    gap = zero
                elif facts.spec_sign == 0:
                    gap = Decimal(1)
                far = gap > Decimal("0.5")  # the engine's direct dot product there
                dot_raw = ar.dot(u, v) if far else 1 - gap
                if facts.half_undefined:
                    dot_raw = zero
                rec.spec_dot_raw = dot_raw
                positive = (facts.spec_sign or 0) > 0
                rec.spec_dot = dot_raw if positive else zero
                if not positive:
                    rec.spec_factor = Decimal(1) if problem.n == 0 else zero
                elif far:
                    rec.spec_factor = ar.power(dot_raw if dot_raw > 0 else zero, problem.n)
                else:
                    rec.spec_factor = ar.power_one_minus(gap, problem.n)
                f = rec.spec_factor if scale is None else rec.spec_factor * scale
                rec.specular = tuple(f * x for x in product(light.I_L, problem.k_s))
                specular_sum = [s + x for s, x in zip(specular_sum, rec.specular, strict=True)]
        I_unclamped = tuple(
            a + d + s for a, d, s in zip(ambient, diffuse_sum, specular_sum, strict=True)
        )
        I = tuple(zero if x < 0 else Decimal(1) if x > 1 else x for x in I_unclamped)
    return Shading(
        problem, ar, plan, N_hat, V_hat, ambient, records,
        tuple(diffuse_sum), tuple(specular_sum), I_unclamped, I,
    )


def settled_reference(problem: Problem, plan: Plan):
    """The decimal reference as the engine's :func:`~phongcalc.model.engine.reference_shading`
    settles its mpmath one: at D digits (:func:`~phongcalc.model.engine.reference_digits`) and at
    2D + 10, every value agreeing to ``REFERENCE_AGREE`` digits (a value near 0 to within
    10^−(D − 10)); the wider one is returned. Where they disagree, EngineNeededError: the engine
    raises the digits further (or says that no reference could be had)."""
    from phongcalc.model.engine import REFERENCE_AGREE, REFERENCE_MAX_DIGITS, reference_digits

    digits = reference_digits(problem)
    wider = min(2 * digits + 10, REFERENCE_MAX_DIGITS)
    a = reference_shading(problem, plan, digits)
    b = reference_shading(problem, plan, wider)
    tol = Decimal(10) ** -REFERENCE_AGREE
    floor = Decimal(10) ** -(digits - REFERENCE_AGREE - 10)
    va, vb = decimal_values(a), decimal_values(b)
    if len(va) != len(vb) or not all(
        abs(x - y) <= tol * max(abs(y), floor) for x, y in zip(va, vb, strict=True)
    ):
        raise EngineNeededError
    return b


def decimal_values(s) -> list:
    """Every number a decimal shading records, in a fixed order (the engine's
    ``shading_values``)."""
    out = []

    def flat(x):
        if x is None:
            return
        if isinstance(x, tuple | list):
            for item in x:
                flat(item)
        else:
            out.append(x)

    flat([s.N_hat, s.V_hat, s.ambient, s.diffuse, s.specular, s.I_unclamped, s.I])
    for r in s.lights:
        flat([r.L_hat, r.N_dot_L_raw, r.attenuation, r.spot, r.R_hat, r.H_hat,
              r.spec_dot_raw, r.spec_factor, r.diffuse, r.specular])
    return out


# The derivation for solve --precision float64 -----------------------------------------------------
def derivation(problem: Problem):
    """The engine's float64 derivation (values, and errors against a reference known right)
    without numpy or mpmath where this path covers the point; the engine's own where not.

    >>> from phongcalc.input.toml import load_problem
    >>> d = derivation(load_problem("problems/q08-point-p.toml"))
    >>> d.precision, d.value("N_dot_L", light=0).text
    ('float64', '0.7071067811865475')
    """
    from phongcalc.explain.steps import derive

    try:
        check_covered(problem)
        plan = plan_scene(problem, point=True)
        shading = shade(problem, plan)
        reference = settled_reference(problem, plan)
    except (EngineNeededError, ArithmeticError, AttributeError):
        return engine_derivation(problem)
    return derive(shading, reference)


def engine_derivation(problem: Problem):
    """The engine's float64 derivation with its errors against a reference known right
    (numpy and mpmath), and the reason where none could be had."""
    from dataclasses import replace

    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import reference_shading as engine_reference
    from phongcalc.model.engine import shade as engine_shade

    reference, why = engine_reference(problem)
    d = derive(engine_shade(problem, "float64"), reference)
    return replace(d, warnings=d.warnings + (why,)) if why else d


def engine_colour(problem: Problem) -> tuple[float, ...]:
    """I of the problem's point: the fast path where it covers the point, else the engine."""
    try:
        return colour(problem)[0]
    except (EngineNeededError, ArithmeticError):
        from phongcalc.model.engine import shade as engine_shade

        return tuple(float(x) for x in engine_shade(problem, "float64").I)

