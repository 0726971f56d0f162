"""The one computation: the Phong model at a point (or at many), recording every value.

    I = I_a·k_a + Σ_L [ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n ],  R̂ = 2N̂(N̂·L̂) − L̂

per RGB channel, then clamped to [0, 1]. L̂ points from the surface point toward the light, V̂
toward the eye; all geometry is in view coordinates. ``model = "blinn-phong"`` replaces R̂·V̂ by
N̂·Ĥ with Ĥ = normalize(L̂ + V̂) (Blinn 1977; OpenGL and three.js).

Only what the effect plan (:mod:`phongcalc.model.plan`) calls for is computed: a light the material
absorbs costs nothing, a scene without specular never reflects L̂.

The model is written once, :func:`shade_vectors`, over an arithmetic it is handed
(:class:`phongcalc.model.arith.base.Arith`): Python floats for a float64 point, decimal and
mpmath for references, sympy and the surds for exact forms, numpy for float32/float16 points
and for arrays of points (:func:`shade_points`). A precision names its backend in
:data:`phongcalc.model.arith.ARITHMETICS`; what differs between them is the arithmetic, never
the loop. The fused numpy kernel (:mod:`phongcalc.model.kernel`) and the GLSL shader are
separate implementations, held to this loop by differential tests.

References: lecture, question 1; Phong, B. T. (1975), Illumination for computer generated
pictures, CACM 18(6); OpenGL 1.x fixed-function lighting (spec. 2.1, §2.14.1).
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from fractions import Fraction

from phongcalc.errors import PhongError, PrecisionError
from phongcalc.model.arith import arith_for, array_arith_for
from phongcalc.model.plan import LightPlan, Plan, plan_scene
from phongcalc.printers.numbers import general
from phongcalc.problem import Problem


@dataclass(frozen=True)
class Variation:
    """A named departure from the model, for diagnosing mistakes (``phongcalc check``).

    The default Variation is the model itself. Under a variation the max(0, ·) guards and the
    gate are decided on computed values (the exact facts describe the model, not the mistake),
    so run it in float64 or mp arithmetic.
    """

    unnormalized: frozenset[str] = frozenset()  # of "N", "L", "V": used at their given length
    negate_R: bool = False  # reflect(L̂, N̂) instead of reflect(−L̂, N̂): R̂ points the wrong way
    guards: bool = True  # max(0, ·) on N̂·L̂ and R̂·V̂
    round_N_dot_L: int | None = None  # N̂·L̂ rounded to this many decimals before use
    exponent: str = "dot"  # "dot": max(0, R̂·V̂)^n; "none": no exponent; "k_s": (k_s·R̂·V̂)^n
    clamp_terms: bool = False  # clamp each term to [0, 1] before summing
    clamp: bool = True  # clamp the sum to [0, 1]


MODEL = Variation()


@dataclass(init=False)
class LightShading:
    """Every value computed for one light (None where the plan did not call for it).

    One is made per light and point, so ``LightShading(index, plan)`` sets those two and the
    loop sets what it computes; every other value reads as its class default, None.
    """

    index: int
    plan: LightPlan
    L_hat: object = None
    N_dot_L_raw: object = None
    N_dot_L: object = None
    distance: object = None
    attenuation: object = None
    spot_cos: object = None
    spot: object = None
    R_hat: object = None
    H_hat: object = None
    spec_dot_raw: object = None  # R̂·V̂ (Phong) or N̂·Ĥ (Blinn-Phong), before max(0, ·)
    spec_dot: object = None
    spec_factor: object = None  # max(0, ·)^n
    spec_gap: object = None  # 1 − R̂·V̂ (or 1 − N̂·Ĥ) as raised where the dot product is near 1
    diffuse: object = None
    specular: object = None

    def __init__(self, index: int, plan: LightPlan):
        self.index = index
        self.plan = plan


@dataclass(slots=True)
class Shading:
    """Every intermediate value of one shading, in the arithmetic it was computed in."""

    problem: Problem
    arith: object
    plan: Plan
    N_hat: object
    V_hat: object
    ambient: object
    lights: list[LightShading] = field(default_factory=list)
    diffuse: object = None
    specular: object = None
    I_unclamped: object = None
    I: object = None

    @property
    def precision(self) -> str:
        return self.arith.name


def shade(problem: Problem, precision="exact", variation: Variation = MODEL) -> Shading:
    """Shade the problem's one point in the given arithmetic, recording every step.

    >>> from phongcalc.input.toml import load_problem
    >>> s = shade(load_problem("problems/q08-point-p.toml"))
    >>> s.lights[0].N_dot_L, s.I_unclamped[0]
    (sqrt(2)/2, 3*sqrt(2)/10 + 31/50)
    >>> [float(x) for x in shade(load_problem("problems/q08-point-p.toml"), "float64").I]
    [1.0, 1.0, 0.0]
    """
    if precision == "exact" and variation is MODEL:
        fast = shade_fast_exact(problem)
        if fast is not None:
            return fast
    ar = arith_for(precision) if isinstance(precision, str) else precision
    plan = plan_scene(problem, point=variation is MODEL)
    keep = variation.unnormalized  # vectors used at their given length keep their scale
    N = ar.vector(problem.N, direction="N" not in keep)
    V = ar.vector(problem.V, direction="V" not in keep) if plan.needs_V else None
    Ls, distances = [], []
    for lp, light in zip(plan.lights, problem.lights, strict=True):
        L = problem.light_vector(light)
        Ls.append(ar.vector(L, direction="L" not in keep) if lp.included else None)
        distances.append(
            ar.length(L, "a light distance")
            if lp.included and lp.attenuation
            else None
        )
    if problem.transform is not None and not ar.exact and variation is MODEL:
        # [transform]: eye space in this arithmetic itself, as a vertex shader computes it
        from phongcalc.model.transform import eye_vectors

        N, V, Ls = eye_vectors(problem, ar, plan)
    return shade_vectors(problem, ar, plan, N, V, Ls, distances, variation=variation)


def shade_fast_exact(problem: Problem) -> Shading | None:
    """The exact shading without sympy (:mod:`phongcalc.model.surds`), or None where the point
    leaves the class it prints exactly as sympy does: then sympy computes it."""
    from phongcalc.model.arith import surds
    from phongcalc.model.surds import OutsideError

    if not surds.accepts(problem):
        return None
    try:
        shading = shade(problem, surds.FastExactArith())
        surds.prepare(shading_values(shading))  # printed forms now: a refusal surfaces here
    except (OutsideError, PhongError, ArithmeticError, ValueError):
        return None  # sympy's path gives the answer, or the error, it always gave
    return shading


def shade_points(
    problem: Problem, precision, N, V, Ls, distances=None, lit_masks=None, plan=None
) -> Shading:
    """Shade many points at once (the batch path): N, V, each L arrays of shape (..., 3).

    The plan is the scene's (no point facts), so the max(0, ·) guards, the gate and the spot
    cone are decided per element on the computed values. ``distances[i]`` (shape (...)) is
    light i's distance, needed where it declares attenuation; ``lit_masks[i]`` (bool, shape
    (...)) is False where light i is shadowed. Lights the plan drops may be given as None.
    ``plan`` may pass in ``plan_scene(problem, point=False)`` made once for many calls.
    """
    ar = array_arith_for(precision) if isinstance(precision, str) else precision
    plan = plan if plan is not None else plan_scene(problem, point=False)
    distances = distances if distances is not None else [None] * len(Ls)
    return shade_vectors(problem, ar, plan, N, V, Ls, distances, lit_masks=lit_masks)


def shade_vectors(
    problem: Problem,
    ar,
    plan: Plan,
    N,
    V,
    Ls,
    distances,
    lit_masks=None,
    variation: Variation = MODEL,
) -> Shading:
    """The model itself, for vectors already in the arithmetic ``ar``: the one loop.

    Every backend runs this code (:class:`~phongcalc.model.arith.base.Arith`); a point's signs
    come from the plan's exact facts, an array's are decided per element on its values.
    """
    with ar.context():  # numpy's quiet overflow, decimal's digits
        return shade_loop(problem, ar, plan, N, V, Ls, distances, lit_masks, variation)


def shade_loop(problem, ar, plan, N, V, Ls, distances, lit_masks, variation) -> Shading:
    channels = plan.channels
    keep = variation.unnormalized
    N_hat = N if "N" in keep else ar.normalize(N)
    V_hat = None if V is None else V if "V" in keep else ar.normalize(V)
    shape = ar.shape_of(N_hat)[:-1]
    ambient = (
        ar.color_product(ar.color(problem.I_a), ar.color(problem.k_a, "k_a"), channels)
        if plan.ambient
        else ar.color_zero()
    )
    k_d = ar.color(problem.k_d, "k_d")
    k_s = ar.color(problem.k_s, "k_s")
    n = problem.n
    if plan.needs_V:
        ar.scalar(n, "the exponent n")  # a precision that cannot hold n says so here
    diffuse_terms, specular_terms = [], []  # summed once after the loop: O(L) in exact sums
    records = []
    masks = lit_masks if lit_masks is not None else [None] * len(Ls)
    color, normalize, cosine = ar.color, ar.normalize, ar.cosine  # looked up once, not a light
    scale_product, max0_where = ar.color_scale_product, ar.max0_where
    keep_L, guards, rounding = "L" in keep, variation.guards, variation.round_N_dot_L
    k_s_mistake = variation.exponent == "k_s"
    add_diffuse, add_specular = diffuse_terms.append, specular_terms.append
    for lp, light, L, d, mask in zip(
        plan.lights, problem.lights, Ls, distances, masks, strict=True
    ):
        rec = LightShading(lp.index, lp)
        records.append(rec)
        if not lp.included:
            continue
        facts = lp.facts
        I_L = color(light.I_L, "I_L")
        # Normalize L: L̂ = L/‖L‖.
        rec.L_hat = L if keep_L else normalize(L)
        # N̂·L̂, the cosine of the angle of incidence; its sign is decided exactly for a point.
        raw = cosine(N, L) if not keep else ar.dot_raw(N_hat, rec.L_hat)
        if facts is not None and facts.N_dot_L_sign == 0:
            raw = ar.zero(raw)
        if rounding is not None:  # the lecture's 0.7 for 1/√2, used from here on
            raw = ar.rounded(raw, rounding)
        rec.N_dot_L_raw = raw
        lit = raw > 0 if facts is None else facts.N_dot_L_sign > 0
        if mask is not None:
            lit = ar.both(lit, mask)
        if not guards:
            rec.N_dot_L = raw
        else:
            rec.N_dot_L = max0_where(raw, lit)  # max(0, N̂·L̂) where lit, else 0
        # Light reaching the point: I_L · attenuation · spot factor.
        scale = None
        if lp.attenuation:
            rec.distance = d
            rec.attenuation = scale = attenuation(ar, light, d)
        if lp.spotlight:
            rec.spot_cos, rec.spot = spot(ar, light, L, facts)
            scale = rec.spot if scale is None else scale * rec.spot
        if lp.diffuse:
            # Diffuse: I_L·k_d·max(0, N̂·L̂).
            factor = rec.N_dot_L if scale is None else rec.N_dot_L * scale
            rec.diffuse = scale_product(I_L, k_d, factor, channels)
            add_diffuse(rec.diffuse)
        if lp.specular:
            rec.spec_factor = specular_factor(problem, ar, rec, N_hat, V_hat, lit, n, variation)
            if mask is not None:  # a shadowed point gets no highlight, gate or no gate
                rec.spec_factor = ar.mask(rec.spec_factor, mask)
            factor = rec.spec_factor if scale is None else rec.spec_factor * scale
            k = k_s
            if k_s_mistake:  # the mistake (k_s·R̂·V̂)^n
                # k_s^n in the arithmetic: the exact Fraction (1/2)^(10^18) would not fit memory.
                k = ar.color_of([ar.power(ar.scalar(x, "k_s"), n) for x in problem.k_s])
            rec.specular = scale_product(I_L, k, factor, channels)
            add_specular(rec.specular)
    # Σ over the lights, light 1 first (floats add in that order, as a running sum would).
    diffuse_sum = ar.color_total(diffuse_terms, shape)
    specular_sum = ar.color_total(specular_terms, shape)
    terms = [ambient, diffuse_sum, specular_sum]
    if variation.clamp_terms:
        terms = [ar.color_clamp(t) for t in terms]
    I_unclamped = ar.color_sum(*terms)  # (ambient + diffuse) + specular
    ar.check_finite(I_unclamped, "the colour")
    I = ar.color_clamp(I_unclamped) if variation.clamp else I_unclamped
    return Shading(
        problem, ar, plan, N_hat, V_hat, ambient, records, diffuse_sum, specular_sum, I_unclamped, I
    )


def attenuation(ar, light, d):
    """1/(a + b·d + c·d²) of a light at distance d (a point or an array of them)."""
    a, b, c = (ar.scalar(x, "an attenuation coefficient") for x in light.attenuation)
    return ar.check_finite(ar.reciprocal(a + b * d + c * d * d), "the attenuation")


def spot(ar, light, L, facts=None):
    """(cos∠(−L, D), the spot factor): max(0, cos)^e inside the cone, 0 outside (OpenGL).

    A cutoff of 180° is no spotlight at all: the factor is 1 whatever the exponent and the
    direction (OpenGL 2.1 §2.14.1, Mesa).
    """
    D = ar.vector(light.spot_direction)
    cos = ar.cosine(ar.negated(L), D)
    if light.spot_cutoff == 180:
        return cos, ar.one() + ar.zero(cos)
    inside = cos >= ar.cos_degrees(light.spot_cutoff) if facts is None else facts.inside_cone
    e = light.spot_exponent
    return cos, ar.choose(inside, lambda: ar.power(ar.max0(cos), e), lambda: ar.zero(cos))


def specular_factor(problem: Problem, ar, rec: LightShading, N_hat, V_hat, lit, n: Fraction,
                    variation: Variation = MODEL):
    """max(0, R̂·V̂)^n (Phong) or max(0, N̂·Ĥ)^n (Blinn-Phong), recording the vectors."""
    facts = rec.plan.facts
    if problem.model == "phong":
        # Reflect L̂ about N̂: R̂ = 2N̂(N̂·L̂) − L̂.
        if variation.unnormalized:
            rec.R_hat = ar.reflect_raw(rec.L_hat, N_hat, rec.N_dot_L_raw)
        else:
            rec.R_hat = ar.reflect(rec.L_hat, N_hat, rec.N_dot_L_raw)
        if variation.negate_R:
            rec.R_hat = ar.negated(rec.R_hat)
        u, v = rec.R_hat, V_hat
    else:
        # The half vector: Ĥ = (L̂ + V̂)/‖L̂ + V̂‖.
        rec.H_hat = ar.half_vector(rec.L_hat, V_hat)
        u, v = N_hat, rec.H_hat
    if variation is not MODEL:
        # A mistake keeps its own numbers: the plain dot product, no guard unless kept; the
        # gate is the problem's (toggling it is a mistake of its own).
        rec.spec_dot_raw = dot_raw = ar.dot_raw(u, v)
        rec.spec_dot = dot_raw if not variation.guards else ar.max0(dot_raw)
        if variation.exponent == "none":
            power = rec.spec_dot
        elif not variation.guards and n == int(n):
            power = ar.int_power(rec.spec_dot, int(n))
        else:
            power = ar.power(ar.max0(rec.spec_dot), n)
        if problem.gate_specular:
            power = power if lit else ar.zero(power)
        return power
    # 1 − u·v = ‖u − v‖²/2 keeps its accuracy near the mirror direction.
    gap = ar.one_minus_dot(u, v)
    if facts is not None:
        if facts.mirror:
            gap = ar.zero(gap)
        elif facts.spec_sign == 0:
            gap = ar.one() + ar.zero(gap)
    point = facts is not None  # one point: every decision below is a Python bool
    # Far from the mirror direction (u·v < 1/2) the dot product itself is the accurate one:
    # 1 − (1 − u·v) loses u·v = 2⁻⁶⁰ entirely, and with it a tiny n's factor 0.99996.
    far = None if ar.exact else gap > 0.5
    if far is None or not ar.any(far):
        far, dot_raw = None, ar.simplify(ar.one() - gap)
    elif point:
        dot_raw = ar.dot_raw(u, v)
    else:  # the direct dot product where u·v < 1/2, 1 − gap elsewhere
        direct, near = ar.dot_raw(u, v), ar.simplify(ar.one() - gap)
        dot_raw = ar.choose(far, lambda: direct, lambda: near)
    if facts is not None and (facts.half_undefined or facts.spec_sign == 0):
        dot_raw = ar.zero(dot_raw)  # R̂·V̂ = 0 exactly: 0 (the direct dot's rounding is no sign)
    rec.spec_dot_raw = dot_raw
    rec.spec_gap = gap if far is None else None  # what power_one_minus raises, shown 1 − gap
    positive = dot_raw > 0 if facts is None else (facts.spec_sign or 0) > 0
    if facts is None and problem.model == "blinn-phong":
        # Ĥ undefined where L̂ = −V̂: normalize() gave the zero vector there, so N̂·Ĥ = 0.
        positive = ar.both(positive, ar.nonzero(rec.H_hat))
    rec.spec_dot = ar.mask(dot_raw, positive)
    if point:  # ar.choose below, decided in Python (no closures: a point's cost is calls)
        if not positive:
            return ar.one() + ar.zero(dot_raw) if not n else ar.zero(dot_raw)
        if far is None:
            return ar.power_one_minus(gap, n)
        return ar.power(ar.max0(dot_raw), n)
    if far is None:
        near_power = lambda: ar.power_one_minus(gap, n)  # noqa: E731
    else:  # (u·v)^n = exp(n·log(u·v)) where u·v < 1/2, exp(n·log1p(−gap)) elsewhere
        near_power = lambda: ar.choose(  # noqa: E731
            far, lambda: ar.power(ar.max0(dot_raw), n), lambda: ar.power_one_minus(gap, n)
        )
    power = ar.choose(
        positive,
        near_power,
        lambda: ar.one() + ar.zero(dot_raw) if n == 0 else ar.zero(dot_raw),
    )
    if facts is None and problem.gate_specular:
        power = ar.mask(power, lit)
    return power


# A reference known to be right ---------------------------------------------------------------
REFERENCE_AGREE = 25  # significant digits two reference evaluations must share
REFERENCE_MAX_DIGITS = 10000


def input_digits(problem: Problem) -> int:
    """About how many decimal digits the problem's widest exact number has (p and q of p/q)."""
    numbers = [*problem.N, *problem.V, *problem.I_a, *problem.k_a, *problem.k_d, *problem.k_s,
               problem.n]
    for light in problem.lights:
        numbers += problem.light_vector(light)
        numbers += light.I_L
        numbers += light.attenuation or ()
        numbers += light.spot_direction or ()
    bits = 0  # the widest p and q together, in bits (the digits grow with the bits)
    for q in numbers:
        if type(q) is not Fraction:  # an int in a Problem made by hand
            q = Fraction(q)
        b = abs(q._numerator).bit_length() + q._denominator.bit_length()
        if b > bits:
            bits = b
    return max(1, bits * 30103 // 100000 + 1)


def reference_digits(problem: Problem) -> int:
    """The first working precision of a reference: the inputs' digits, the exponent's digits
    (n multiplies the error of the base it raises) and 60 more."""
    n_digits = len(str(int(problem.n))) if problem.n >= 1 else 1
    return min(REFERENCE_MAX_DIGITS, 60 + input_digits(problem) + n_digits)


def shading_values(s: Shading) -> list:
    """Every number a shading records, in a fixed order (for comparing two of them)."""
    out: list = []
    flat(out, (s.N_hat, s.V_hat, s.ambient, s.diffuse, s.specular, s.I_unclamped, s.I))
    for rec in s.lights:  # a point's values are scalars and 3-tuples of them: no recursion
        for x in (rec.L_hat, rec.N_dot_L_raw, rec.attenuation, rec.spot, rec.R_hat, rec.H_hat,
                  rec.spec_dot_raw, rec.spec_factor, rec.diffuse, rec.specular):
            if type(x) is tuple:
                if x and isinstance(x[0], (tuple, list)):
                    flat(out, x)
                else:
                    out += x
            elif isinstance(x, list):
                flat(out, x)
            elif x is not None:
                out.append(x)
    return out


def flat(out: list, xs) -> None:
    """The numbers of ``xs`` (nested tuples and lists of them, None for none) onto ``out``."""
    for x in xs:
        if isinstance(x, (tuple, list)):
            flat(out, x)
        elif x is not None:
            out.append(x)


def agree(a: Shading, b: Shading, digits: int = REFERENCE_AGREE) -> bool:
    """Whether every value of two mp shadings agrees to ``digits`` significant digits.

    A value below 10^−(D − digits − 10), D the narrower one's digits, need only agree to
    within 10^−(D − 10) absolutely: an exact 0 that the arithmetic reaches as a rounding residue
    (a component of R̂) is about 10^−D at D digits and 10^−2D at 2D.
    """
    va, vb = shading_values(a), shading_values(b)
    if len(va) != len(vb):
        return False
    mp = b.arith.mp
    tol = mp.mpf(10) ** -digits
    floor = mp.mpf(10) ** -(a.arith.digits - digits - 10)
    return all(abs(x - y) <= tol * max(abs(y), floor) for x, y in zip(va, vb, strict=True))


def reference_shading(problem: Problem) -> tuple[Shading | None, str | None]:
    """A shading of ``problem`` right in every value to ``REFERENCE_AGREE`` digits, or None
    and the reason it could not be had.

    mpmath at D digits and at 2D + 10 digits, D from :func:`reference_digits`, must agree in
    every recorded value (not only I: an error column is shown for each step); where they do
    not, D is doubled, up to ``REFERENCE_MAX_DIGITS``. A fixed mp:50 is no reference near the
    mirror direction with a large n: there it rounds R̂·V̂ to 1 or the highlight to 0.

    >>> from phongcalc.input.toml import load_problem
    >>> ref, why = reference_shading(load_problem("problems/q08-point-p.toml"))
    >>> ref.precision.startswith("mp:"), why
    (True, None)
    """
    digits = reference_digits(problem)
    while True:
        first = shade(problem, f"mp:{digits}")
        wider = min(2 * digits + 10, REFERENCE_MAX_DIGITS)
        second = shade(problem, f"mp:{wider}")
        if agree(first, second):
            mp = second.arith.mp  # what the agreement vouches for, for the shown digits
            second.arith.certificate = (
                mp.mpf(10) ** -REFERENCE_AGREE,
                mp.mpf(10) ** -(first.arith.digits - REFERENCE_AGREE - 10),
            )
            return second, None
        if wider >= REFERENCE_MAX_DIGITS:
            return None, (
                f"no reference value could be had: mpmath at {digits} and {wider} digits "
                f"disagree beyond {REFERENCE_AGREE} digits, so no error is stated"
            )
        digits = wider


# Exact within a time budget, else a certified value ------------------------------------------
EXACT_BUDGET = 8.0  # seconds of CPU time for the exact form and its certified decimals
WALL_FACTOR = 4  # and at most this many budgets of wall time, however busy the machine


class BudgetExceeded(BaseException):
    """The exact computation ran past its budget (a BaseException: sympy's ``except
    Exception`` clauses must not swallow it). ``wall`` is True where the wall-time bound
    fired first (a machine too busy to give the computation its CPU time)."""

    wall = False


class WallBudgetExceeded(BudgetExceeded):
    wall = True


@contextmanager
def time_budget(seconds: float | None):
    """Raise BudgetExceeded in this block after ``seconds`` of the process's CPU time
    (ITIMER_PROF), or WallBudgetExceeded after ``WALL_FACTOR`` times as much wall time (main
    thread, POSIX; elsewhere the block runs unbounded).

    CPU time, not wall time: the same file gets the same answer on an idle machine and on a
    loaded one (a wall-time budget of 8 s gave five 80-digit Blinn-Phong lights, 2 s of
    work, their exact form idle and the certified fallback at a load of 9 on 2 cores).
    """
    import signal
    import threading

    if (
        seconds is None
        or not hasattr(signal, "setitimer")
        or threading.current_thread() is not threading.main_thread()
    ):
        yield
        return

    def on_cpu(signum, frame):
        raise BudgetExceeded

    def on_wall(signum, frame):
        raise WallBudgetExceeded

    previous = signal.getsignal(signal.SIGPROF), signal.getsignal(signal.SIGALRM)
    try:
        signal.signal(signal.SIGPROF, on_cpu)
        signal.signal(signal.SIGALRM, on_wall)
        signal.setitimer(signal.ITIMER_PROF, seconds)
        signal.setitimer(signal.ITIMER_REAL, seconds * WALL_FACTOR)
        yield
    finally:
        while True:  # a signal on its way must not cut the clean-up short
            try:
                signal.setitimer(signal.ITIMER_PROF, 0)
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGPROF, previous[0])
                signal.signal(signal.SIGALRM, previous[1])
                break
            except BudgetExceeded:
                continue


def shade_exact(problem: Problem, then=None, budget: float | None = None):
    """The exact shading (``then(shading)`` if given, e.g. its derivation) and no notes; where
    the exact form is out of reach (a root sympy cannot take in reasonable time, a value past
    Python's digit limits, or ``budget`` seconds of CPU time spent: :func:`time_budget`) the
    certified reference instead, with a note saying so. Every valid scene gets an answer.

    >>> from phongcalc.input.toml import load_problem
    >>> s, notes = shade_exact(load_problem("problems/q08-point-p.toml"))
    >>> s.precision, notes
    ('exact', ())
    """
    then = then or (lambda s: s)
    budget = EXACT_BUDGET if budget is None else budget
    fast = shade_fast_exact(problem)  # no sympy, quick: outside the budget
    if fast is not None:
        return then(fast), ()
    exact = arith_for("exact")  # imports sympy: not part of the computation the budget bounds
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    try:
        with working(f"exact arithmetic (budget {general(budget)} s)"), time_budget(budget):
            return then(shade(problem, exact)), ()
    except PrecisionError as exc:
        why = str(exc).removeprefix("exact: ").split("; choose")[0]
    except BudgetExceeded as exc:
        why = f"the exact form took longer than its budget of {general(budget)} s"
        if exc.wall:
            why += f" ({general(WALL_FACTOR * budget)} s of wall time on a busy machine)"
    except RecursionError:
        why = "the exact form is nested too deeply for sympy"
    with working("a certified value instead (mpmath, until two evaluations agree)"):
        reference, failed = reference_shading(problem)
    if reference is None:
        raise PrecisionError(f"exact: {why}, and {failed}", instead="mp:50 or float64")
    digits = reference.arith.digits
    note = (
        f"exact: {why}; shown instead: mpmath at {digits} digits, which agrees with a "
        f"second evaluation to {REFERENCE_AGREE} significant digits in every value, so each "
        "shown digit is right"
    )
    return then(reference), (note,)
