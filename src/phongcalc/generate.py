"""Variants of a problem: the same question with other, pleasant numbers, one per student.

A variant keeps what the question is about and changes only its numbers: small integers for
vectors, one decimal for coefficients; the same channels absorbed, the same lights in front of
or behind the surface, the highlight visible or not as before (the exact facts of
:mod:`phongcalc.plan` must agree), the mirror direction kept where the original looks along
it, and no answer clamped away unless the original's was. Each variant is written as a problem
file with its ``[expected]`` answer key, loaded back, solved exactly, and its worked solution
written as Markdown beside it. Variant k depends only on the seed and k, so the same seed gives
the same files.
"""

from __future__ import annotations

import random
import re
from dataclasses import replace
from decimal import Decimal
from fractions import Fraction
from math import gcd
from pathlib import Path

from .errors import ProblemError
from .plan import mirror_direction, plan_scene
from .problem import Problem, dot

ATTEMPTS = 20000
LARGEST = 9  # no vector component beyond ±9 (a mirror direction can grow large)
SHININESS = (2, 4, 5, 8, 10, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128)
ONE_DECIMAL = tuple(Fraction(k, 10) for k in range(1, 10))


# Pleasant numbers ---------------------------------------------------------------------------------
def small_vector(rng: random.Random, bound: int = 4) -> tuple[Fraction, ...]:
    """Integer components in [−bound, bound], not all zero."""
    while True:
        v = tuple(Fraction(rng.randint(-bound, bound)) for _ in range(3))
        if any(v):
            return v


def reduced(v) -> tuple[Fraction, ...]:
    """An integer vector divided by the gcd of its components."""
    g = 0
    for x in v:
        g = gcd(g, int(x))
    return tuple(Fraction(int(x) // g) for x in v) if g > 1 else tuple(v)


def mirror_of(N, L) -> tuple[Fraction, ...]:
    """An integer vector along R̂ = 2N̂(N̂·L̂) − L̂ (plan's exact r, divided by its common factor)."""
    return reduced(mirror_direction(N, L))


def pleasant_colour(rng: random.Random, c, choices) -> tuple[Fraction, ...]:
    """A colour like ``c``: zero channels stay zero; equal channels stay equal (grey)."""
    lit = [x for x in c if x != 0]
    if not lit:
        return tuple(c)
    if all(x == lit[0] for x in lit):
        x = rng.choice(choices)
        return tuple(x if y != 0 else Fraction(0) for y in c)
    return tuple(rng.choice(choices) if y != 0 else Fraction(0) for y in c)


def light_choices(c) -> tuple[Fraction, ...]:
    top = max(c)
    scale = max(1, int(-(-top // 1)))  # ⌈max I_L⌉: a light brighter than 1 stays bright
    return tuple(Fraction(k, 10) * scale for k in range(5, 11))


def shininess(rng: random.Random, n: Fraction) -> Fraction:
    if n == 0:
        return n
    near = [m for m in SHININESS if n / Fraction(3) <= m <= n * 3] or list(SHININESS)
    return Fraction(rng.choice(near))


# One variant ----------------------------------------------------------------------------------
def candidate(problem: Problem, rng: random.Random, mirror: list[bool]) -> Problem:
    """New numbers in the shape of ``problem`` (not yet checked)."""
    N = small_vector(rng)
    P = small_vector(rng, 3) if problem.P is not None else None
    lights = []
    Ls = []
    for light in problem.lights:
        L = small_vector(rng)
        Ls.append(L)
        colour = pleasant_colour(rng, light.I_L, light_choices(light.I_L))
        if light.position is not None:
            position = tuple(p + x for p, x in zip(P, L, strict=True))
            lights.append(replace(light, I_L=colour, position=position))
        else:
            lights.append(replace(light, I_L=colour, L=L))
    mirrored = [i for i, m in enumerate(mirror) if m]
    if mirrored and dot(N, Ls[mirrored[0]]) != 0:
        V = mirror_of(N, Ls[mirrored[0]])
    else:
        V = small_vector(rng)
    eye = tuple(p + v for p, v in zip(P, V, strict=True)) if problem.eye is not None else None
    return replace(
        problem,
        I_a=pleasant_colour(rng, problem.I_a, tuple(Fraction(k, 10) for k in range(1, 6))),
        k_a=pleasant_colour(rng, problem.k_a, ONE_DECIMAL),
        k_d=pleasant_colour(rng, problem.k_d, ONE_DECIMAL),
        k_s=pleasant_colour(rng, problem.k_s, ONE_DECIMAL),
        n=shininess(rng, problem.n),
        N=N,
        V=V,
        P=P,
        eye=eye,
        lights=tuple(lights),
        expected=None,
    )


def signature(problem: Problem):
    """What a variant must keep: the plan's effects and every light's exact facts."""
    plan = plan_scene(problem)
    return (
        plan.effects,
        plan.channels,
        tuple(
            (
                lp.included,
                lp.diffuse,
                lp.specular,
                lp.gated,
                lp.gate_changes,
                lp.zero_power_zero,
                lp.facts,
            )
            for lp in plan.lights
        ),
    )


def clamped(problem: Problem) -> tuple[bool, ...]:
    from .engine import shade

    return tuple(bool(x > 1) for x in shade(problem, "float64").I_unclamped)


def variant(problem: Problem, seed: int, k: int) -> Problem:
    """Variant ``k`` of ``problem`` for ``seed``: new numbers, the same question.

    >>> from phongcalc.load import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> variant(p, 7, 1) == variant(p, 7, 1), variant(p, 7, 1) == variant(p, 7, 2)
    (True, False)
    """
    for section in ("sphere", "sweep"):
        if section in problem.extra:
            raise ProblemError(
                f"{problem.path}: [{section}] problems cannot be varied; give a one-point "
                "problem file."
            )
    rng = random.Random(f"phongcalc {problem.title} {seed} {k}")
    want = signature(problem)
    want_clamped = any(clamped(problem))
    mirror = [bool(lp[-1] and lp[-1].mirror) for lp in want[2]]
    for _ in range(ATTEMPTS):
        c = candidate(problem, rng, mirror)
        if c.N == problem.N and c.V == problem.V and c.lights == problem.lights:
            continue
        if max(abs(x) for x in c.V) > LARGEST:
            continue
        try:
            if signature(c) != want:
                continue
        except (ZeroDivisionError, ProblemError):  # a zero vector: draw again
            continue
        if any(clamped(c)) != want_clamped:
            continue
        return c
    raise ProblemError(
        f"{problem.path}: no variant with the same facts (light in front, highlight, clamp) "
        f"in {ATTEMPTS} draws; vary this problem by hand."
    )


# Writing problem files --------------------------------------------------------------------------
def number(q: Fraction) -> int | Decimal:
    """A Fraction with a finite decimal expansion as a TOML number: 0.6, 50, -2."""
    if q.denominator == 1:
        return int(q.numerator)
    d = Decimal(q.numerator) / Decimal(q.denominator)
    return Decimal(format(d.normalize(), "f"))


def triple(v) -> list:
    return [number(x) for x in v]


def colour(c):
    return number(c[0]) if c[0] == c[1] == c[2] else triple(c)


def key_number(x) -> Decimal:
    return Decimal(f"{float(x):.4f}".rstrip("0").rstrip("."))


# tomli-w puts every array on lines of its own; a vector reads better on one. Its strings never
# hold a raw newline, so only an array of numbers can match.
NUMBER_ARRAY = re.compile(r"\[\n((?: +[-+0-9.eE]+,\n)+)\]")


def compact_arrays(text: str) -> str:
    return NUMBER_ARRAY.sub(lambda m: "[" + " ".join(m.group(1).split()).rstrip(",") + "]", text)


def problem_toml(problem: Problem, source: str) -> str:
    r"""The problem as a problem file, with its answer key under ``[expected]``.

    Written with tomli-w, so any title (quotes, backslashes, newlines, control characters)
    becomes a TOML string that reads back as the same text.

    >>> import tomllib
    >>> from phongcalc.load import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> text = problem_toml(replace(p, title='a "b" \\ c\nd'), "s")
    >>> tomllib.loads(text)["problem"]["title"] == 'a "b" \\ c\nd'
    True
    """
    import tomli_w

    from .engine import shade

    head: dict = {"title": problem.title, "source": source}
    if problem.model != "phong":
        head["model"] = problem.model
    if not problem.gate_specular:
        head["gate_specular"] = False
    doc: dict = {"problem": head, "ambient": {"I_a": colour(problem.I_a)}}
    doc["material"] = {
        "k_a": colour(problem.k_a),
        "k_d": colour(problem.k_d),
        "k_s": colour(problem.k_s),
        "n": number(problem.n),
    }
    lights = []
    for light in problem.lights:
        entry: dict = {"I_L": colour(light.I_L)}
        if light.position is not None:
            entry["position"] = triple(light.position)
        else:
            entry["L"] = triple(light.L)
        if light.attenuation is not None:
            entry["attenuation"] = triple(light.attenuation)
        if light.spot_direction is not None:
            entry["spot_direction"] = triple(light.spot_direction)
            entry["spot_cutoff"] = number(light.spot_cutoff)
            entry["spot_exponent"] = number(light.spot_exponent)
        if light.in_shadow:
            entry["in_shadow"] = True
        lights.append(entry)
    doc["lights"] = lights
    geometry: dict = {"N": triple(problem.N)}
    if problem.eye is not None:
        geometry |= {"P": triple(problem.P), "eye": triple(problem.eye)}
    else:
        if problem.P is not None:
            geometry["P"] = triple(problem.P)
        geometry["V"] = triple(problem.V)
    doc["geometry"] = geometry
    s = shade(problem, "mp:30")
    doc["expected"] = {  # the answer key, to 4 decimals
        "I": [key_number(x) for x in s.arith.to_float(s.I)],
        "I_unclamped": [key_number(x) for x in s.arith.to_float(s.I_unclamped)],
        "tolerance": Decimal("0.005"),
    }
    comment = "# Written by phongcalc generate; [expected] is the answer key, to 4 decimals.\n"
    return comment + compact_arrays(tomli_w.dumps(doc))


def same_problem(a: Problem, b: Problem) -> bool:
    """The fields a variant file carries, equal in both (the read-back check)."""
    fields = ("title", "I_a", "k_a", "k_d", "k_s", "n", "N", "V", "P", "eye", "lights")
    fields += ("model", "gate_specular")
    return all(getattr(a, f) == getattr(b, f) for f in fields)


def write_variants(
    problem: Problem, count: int, seed: int, out: str | Path, outputs=None
) -> list[Path]:
    """Write variants 1..count of ``problem`` into ``out``: ``STEM-vK.toml`` and ``STEM-vK.md``.

    Every file goes through the output policy (:mod:`phongcalc.output`): all names are checked
    before the first is written (no existing file is replaced without ``--force``, no link is
    followed out of ``out``), and each is written atomically. Each problem file is read back
    before it is kept, by tomllib and by phongcalc's loader, and solved exactly: a variant
    that does not read back as the same problem, or whose key does not replay, is never kept.
    """
    import tomllib

    from .engine import shade
    from .load import load_problem
    from .output import current
    from .render import render_markdown
    from .steps import derive

    outputs = outputs or current()
    out = Path(out)
    variant(problem, seed, 1)  # a problem that cannot be varied fails before the folder is made
    stem = Path(problem.path).stem if problem.path != "<flags>" else "problem"
    names = [f"{stem}-v{k:02d}{ext}" for k in range(1, count + 1) for ext in (".toml", ".md")]
    outputs.plan([out / name for name in names], folder=out)  # all refused before any is written
    outputs.folder(out)
    written = []
    for k in range(1, count + 1):
        v = variant(problem, seed, k)
        v = replace(v, title=f"{problem.title} (variant {k})")
        source = f"phongcalc generate {Path(problem.path).name} --seed {seed}: variant {k}"
        toml_path = out / f"{stem}-v{k:02d}.toml"
        text = problem_toml(v, source)
        solved = []

        def read_back(tmp: Path, v=v, text=text, solved=solved) -> None:
            tmp.write_text(text, encoding="utf-8")
            try:
                tomllib.loads(tmp.read_text(encoding="utf-8"))
                loaded = load_problem(tmp)
            except (tomllib.TOMLDecodeError, ProblemError) as exc:  # pragma: no cover - a bug
                raise ProblemError(
                    f"{tmp}: phongcalc wrote a problem file it cannot read back ({exc}); "
                    "not kept; report this bug."
                ) from None
            if not same_problem(loaded, v):  # pragma: no cover - a bug
                raise ProblemError(f"{tmp}: reads back as another problem; not kept; report it.")
            solved.append(derive(shade(loaded, "exact")))
            if not all(solved[0].checks.values()):  # pragma: no cover - the key is the engine's
                raise ProblemError(f"{tmp}: the answer key does not replay; report this bug.")

        outputs.write_with(toml_path, read_back, folder=out)
        written.append(toml_path)
        md_path = out / f"{stem}-v{k:02d}.md"
        md = render_markdown([replace(solved[0], file=str(toml_path))])
        written.append(outputs.write_text(md_path, md, folder=out))
    return written
