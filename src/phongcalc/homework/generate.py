"""Variants of a problem: the same question with other, pleasant numbers, one per student.

A variant keeps what the question is about and changes only its numbers: small integers for
vectors, one decimal for coefficients; the same channels absorbed, the same lights in front of
or behind the surface, the highlight visible or not as before (the exact facts of
:mod:`phongcalc.model.plan` must agree), the mirror direction kept where the original looks along
it. What a student writes (the answer at the problem's rounding, and every step the sheet asks
for) differs from every earlier variant's and from the original's wherever the facts allow: a
clamped answer is varied so that some channels clamp and others not (a grey one so that most
do not clamp), and the sheet asks for the sum before the clamp too. A question whose point fixes
the answer (a blue light on a yellow surface is black) varies which colours it asks about, and
its sheet says why every variant has that answer. The eye stays on its side of the surface (no
back-face variant of a front-facing question). Sphere and sweep problems keep their geometry
and vary their colours, coefficients and exponent.

Candidates are scored from their float64 shading (:func:`shading_answers`), never from a whole
derivation: a variant is chosen among hundreds. Each variant is written as a problem file with
its ``[expected]`` answer key from its exact shading, read back, checked to be the same
problem field by field and derived from that shading; beside it a question sheet without the
answer (Markdown and LaTeX), the worked solution (Markdown), and for the class one answer key
(CSV and JSON) that ``phongcalc check KEY --answers class.csv`` grades against. The
candidates' pleasant numbers are drawn by :mod:`~phongcalc.homework.pleasant`, the file's TOML
numbers come from :mod:`~phongcalc.homework.problem_file`, and the sheets and the key are
records (:mod:`~phongcalc.homework.sheets`) that the printers write. Variant k depends only on
the problem, the seed and k (not on how many are written), so the same seed gives the same
files, byte for byte, wherever they are written.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.homework.pleasant import Draws, eye_side, light_signs, never_clamps, signature
from phongcalc.homework.problem_file import (  # noqa: F401 (compact_arrays: explore's too)
    colour,
    compact_arrays,
    key_number,
    number,
    picture_sections,
    same_problem,
    tolerance_of,
    triple,
)
from phongcalc.input.bundled import file_name
from phongcalc.model.plan import plan_scene
from phongcalc.printers.numbers import half_up_text, numbered, written_text
from phongcalc.problem import Problem

ATTEMPTS = 20000
VALID = 400  # candidates with the right facts looked at before settling for a repeated answer
VALID_EXHAUSTED = 10  # the same, once a draw has found no new answer (Seen.exhausted)
LARGEST = 9  # no vector component beyond ±9 (a mirror direction can grow large)


def clamped(problem: Problem) -> tuple[bool, ...]:
    return tuple(bool(x > 1) for x in float64_shading(problem).I_unclamped)


# Channel permutations, for a question whose point fixes the answer ----------------------------
PERMUTATIONS = ((0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (2, 1, 0), (1, 0, 2))
CHANNEL_NAMES = ("red", "green", "blue")


def permuted(problem: Problem, order: tuple[int, int, int]) -> Problem:
    """The problem with its colour channels taken in ``order`` (a blue light becomes red, …)."""

    def p(c):
        return tuple(c[i] for i in order)

    lights = tuple(replace(light, I_L=p(light.I_L)) for light in problem.lights)
    return replace(
        problem, I_a=p(problem.I_a), k_a=p(problem.k_a), k_d=p(problem.k_d),
        k_s=p(problem.k_s), lights=lights,
    )


def fixed_answer(problem: Problem) -> str | None:
    """Why every variant has the same answer, or None: with no term left, the answer is black."""
    plan = plan_scene(problem)
    if plan.effects:
        return None
    return (
        "The material reflects none of the colours in the light that reaches it (no ambient "
        "term, every light absorbed), so every variant has the same answer; the variants differ "
        "in which colours of light and material the question asks about."
    )


# The answer a student writes ------------------------------------------------------------------
def places(problem: Problem) -> int:
    """The decimals of the problem's rounding: the fewest whose half unit is within its
    tolerance (0.005 → 2, 0.001 → 3).

    >>> from phongcalc.input.toml import load_problem
    >>> places(load_problem("problems/q08-point-p.toml"))
    2
    """
    tol = problem.expected.tolerance if problem.expected is not None else Fraction(1, 200)
    d = 0
    while Fraction(1, 2) / 10**d > tol and d < 12:
        d += 1
    return d


rounded = half_up_text  # x to d decimals, half up, as written: 1.0443 → "1.04"
shown = written_text  # a step's value as a student writes it: one number, or "r g b"


# The steps a question sheet asks for, by the JSON keys of the derivation.
ASKED = ("N_dot_L", "R_dot_V", "N_dot_H", "I_unclamped", "I")
PICTURE_ASKED = {"sphere": ("darkest", "brightest"), "sweep": ("I_unclamped", "I")}


def column(key: str, light: int | None) -> str:
    """The key file's column of a step: ``N_dot_L`` for light 1, ``N_dot_L_light2`` for 2."""
    return key if not light else f"{key}_light{light + 1}"


@dataclass(frozen=True)
class Answers:
    """The answers of one variant: every step's value, and those the sheet asks for."""

    steps: dict[str, object]  # column → value (float or tuple of floats)
    asked: tuple[str, ...]  # the columns the sheet asks for, in order
    point: bool = True  # one point's derivation (False: a sphere's or a sweep's answers)

    def shown(self, d: int) -> tuple[str, ...]:
        return tuple(written(self.steps[c], d) for c in self.asked)

    def final(self, d: int) -> str:
        """The answer itself: I for one point; every asked colour for a sphere or sweep."""
        if self.point:
            return written(self.steps["I"], d)
        return " | ".join(self.shown(d))


@lru_cache(maxsize=1 << 16)
def written(value, d: int) -> str:
    """:func:`shown` of a step's value (a float or a tuple of floats), kept: the candidates of
    a class's variants answer a few hundred numbers between them (a clamped 1, a 0, …).
    (−0.0 and 0.0, one key, are both written 0.)"""
    return shown(value, d)


def point_answers(derivation) -> Answers:
    """Every step of a one-point derivation with a value; the sheet asks the scalars and I."""
    steps, asked = {}, []
    for step in derivation.steps:
        if step.value is None:
            continue
        name = column(step.key, step.light)
        steps[name] = step.value.decimal
        if step.key in ASKED:
            asked.append(name)
    return Answers(steps, tuple(asked))


def picture_expected(problem: Problem) -> tuple[str, ...]:
    """The answers a sphere or sweep question asks for: those its original file expects."""
    kind = "sphere" if problem.sphere is not None else "sweep"
    keys = PICTURE_ASKED[kind]
    if problem.expected is not None:
        if kind == "sphere":
            have = tuple(k for k in keys if k in problem.expected.values)
        else:
            have = tuple(k for k in keys if getattr(problem.expected, k) is not None)
        if have:
            return have
    return keys


def picture_answers(problem: Problem, asked: tuple[str, ...], quick: bool = False) -> Answers:
    """A sphere's darkest and brightest pixel, or a sweep's peak (``quick``: a sphere's analytic
    extremes, for choosing among candidates without rendering each)."""
    from phongcalc.answers.sphere import analytic_extremes, solve_sphere
    from phongcalc.answers.sweep import solve_sweep

    if problem.sweep is not None:
        _, unclamped, final = solve_sweep(problem, "float64").peak()
        steps = {"I_unclamped": tuple(map(float, unclamped)), "I": tuple(map(float, final))}
    elif quick:
        dark, bright = analytic_extremes(problem, "float64")
        steps = {
            "darkest": tuple(float(x) for x in dark.arith.to_float(dark.I)),
            "brightest": tuple(float(x) for x in bright.arith.to_float(bright.I)),
        }
    else:
        answer = solve_sphere(problem, "float64")
        steps = {"darkest": answer.darkest.I, "brightest": answer.brightest.I}
    return Answers(steps, asked, point=False)


def answers(problem: Problem, quick: bool = False) -> Answers:
    """What a student of this variant writes (in float64: it is rounded for the sheet)."""
    if not problem.is_point:
        return picture_answers(problem, picture_expected(problem), quick)
    from phongcalc.explain.steps import derive

    return point_answers(derive(float64_shading(problem)))


def float64_shading(problem: Problem):
    """The point's float64 shading (Python floats: a variant is chosen among hundreds of
    candidates)."""
    from phongcalc.model.engine import shade

    return shade(problem, "float64")


def clamp_policy(problem: Problem) -> str:
    """How a variant may clamp: "none" where the original does not, "some" (some lit channels
    clamp, others not) where the original does and its colours can differ by channel, else
    "any" (a grey answer: clamped or not)."""
    if not problem.is_point or not any(clamped(problem)):
        return "none" if problem.is_point else "any"
    colours = [problem.I_a, problem.k_a, problem.k_d, problem.k_s]
    colours += [light.I_L for light in problem.lights]
    lit = sum(1 for on in plan_scene(problem).channels if on)
    mixable = any(
        len([x for x in c if x]) in (1, 2) for c in colours
    )  # a coloured input gets a number per channel (pleasant_colour)
    return "some" if lit >= 2 and mixable else "any"


def clamp_ok(problem: Problem, policy: str, s=None) -> bool:
    """Whether the variant clamps as ``policy`` asks (``s``: its float64 shading, if made)."""
    if policy == "any":
        return True
    s = s or float64_shading(problem)
    lit = [x for x, on in zip(s.I_unclamped, s.plan.channels, strict=True) if on]
    over = [float(x) > 1 for x in lit]
    if policy == "none":
        return not any(over)
    return any(over) and not all(over)


def shading_answers(s) -> Answers:
    """The asked steps of a point's float64 shading, read from it as :func:`derive` reads them
    (the same values, without the derivation's texts: a variant is chosen among hundreds of
    candidates; tests/test_generate.py holds the two equal)."""
    from phongcalc.explain.values import plain_floats

    ar, steps = s.arith, {}
    key = "R_dot_V" if s.problem.model == "phong" else "N_dot_H"
    for rec in s.lights:
        if not rec.plan.included:
            continue
        steps[column("N_dot_L", rec.index)] = plain_floats(ar, rec.N_dot_L_raw)[0]
        if rec.plan.specular:
            steps[column(key, rec.index)] = plain_floats(ar, rec.spec_dot_raw)[0]
    steps["I_unclamped"] = plain_floats(ar, s.I_unclamped)
    steps["I"] = plain_floats(ar, s.I)
    return Answers(steps, tuple(steps))


@dataclass
class Seen:
    """What the variants drawn so far answer: their displayed answers and their asked steps.

    ``exhausted`` once a draw found no new displayed answer among :data:`VALID` candidates with
    the question's facts: the pleasant numbers have few or none left (point P's clamped answer
    [1, x, 0] has about 200), so later draws look at :data:`VALID_EXHAUSTED` only."""

    final: set
    shown: set
    exhausted: bool = False


def variants(problem: Problem, seed: int, count: int, tick=None) -> list[Problem]:
    """Variants 1..count of ``problem`` for ``seed``; each answers differently from those before
    it and from the original, where the question's facts allow (``tick``: advanced by one for
    each variant drawn, :mod:`phongcalc.progress`).

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> len({answers(v).final(2) for v in variants(p, 2026, 5)})
    5
    """
    section = "transform" if problem.transform is not None else (
        "triangle" if problem.triangle is not None else None)
    if section is not None:  # its variants would be plain points: the question lost
        raise ProblemError(
            f"{problem.path}: [{section}] problems have no variants yet (a variant would be the "
            "bare point in eye space, without the question); generate from a point, sweep or "
            "sphere problem."
        )
    d = places(problem)
    fixed = fixed_answer(problem)
    policy = clamp_policy(problem)
    original = answers(problem, quick=True)
    seen = Seen({original.final(d)}, {original.shown(d)})
    out = []
    for k in range(1, count + 1):
        base = permuted(problem, PERMUTATIONS[k % 6]) if fixed else problem
        v, mine = draw(base, seed, k, d, policy, seen, bool(fixed))
        seen.final.add(mine.final(d))
        seen.shown.add(mine.shown(d))
        out.append(v)
        if tick is not None:
            tick.advance()
    return out


def draw(problem: Problem, seed: int, k: int, d: int, policy, seen: Seen, fixed=False):
    """The first candidate with the problem's facts whose answer is new; failing that within
    :data:`VALID` such candidates, the best one seen (a new step, then any). Where the facts
    fix the answer (``fixed``), the first candidate with them. The variant and its answers."""
    rng = random.Random(f"phongcalc {problem.title} {seed} {k}")
    want = signature(problem)
    mirror = [bool(lp[-1] and lp[-1].mirror) for lp in want[3]]
    signs = light_signs(problem) if problem.is_point else None
    eye = eye_side(problem)
    draws = Draws(problem, mirror, signs, eye, LARGEST)
    best, best_score, valid = None, (-1,), 0
    for _ in range(ATTEMPTS):
        c = draws.candidate(rng)
        if c is None:
            continue
        if problem.is_point and (
            c.N == problem.N and c.V == problem.V and c.lights == problem.lights
        ):
            continue
        try:
            plan = plan_scene(c) if c.is_point else None
            if signature(c, plan, eye) != want:  # (c's eye side is eye: Draws)
                continue
            # Behind a best that clamps right, one that must clamp and cannot needs no shading.
            behind = (policy == "some" and best_score[0] == 1 and plan is not None
                      and never_clamps(c, plan))
            s = float64_shading(c) if c.is_point and not behind else None
        except (ZeroDivisionError, ProblemError):  # a zero vector: draw again
            continue
        valid += 1
        # The score, (clamps right, new answer, new steps), made only as far as it can beat the
        # best so far: a candidate behind it in its first places needs none of its texts.
        score = (0,) if behind else (int(clamp_ok(c, policy, s)),)
        if score >= best_score[:1]:
            mine = shading_answers(s) if s is not None else answers(c, quick=True)
            score += (int(mine.final(d) not in seen.final),)
            if score >= best_score[:2]:
                score += (int(mine.shown(d) not in seen.shown),)
        if score > best_score:
            best, best_score = (c, mine), score
        if score == (1, 1, 1) or valid >= VALID or fixed:
            break
        if seen.exhausted and valid >= VALID_EXHAUSTED and best_score[0] and best_score[2]:
            break  # no new answer looked for beyond VALID_EXHAUSTED: it clamps right, steps new
    if best is None or best_score[0] == 0 and policy == "none":
        raise ProblemError(
            f"{problem.path}: no variant with the same facts (light in front, highlight, clamp) "
            f"in {ATTEMPTS} draws; vary this problem by hand."
        )
    if not fixed and best_score[1] == 0:
        seen.exhausted = True
    return best


def variant(problem: Problem, seed: int, k: int) -> Problem:
    """Variant ``k`` of ``problem`` for ``seed``: new numbers, the same question.

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> variant(p, 7, 1) == variant(p, 7, 1), variant(p, 7, 1) == variant(p, 7, 2)
    (True, False)
    """
    return variants(problem, seed, k)[-1]


# Writing problem files --------------------------------------------------------------------------
def problem_toml(problem: Problem, source: str, shading=None) -> str:
    r"""The problem as a problem file, with its answer key under ``[expected]`` (from
    ``shading``, the point's exact shading, where it is already made).

    Written with tomli-w, so any title (quotes, backslashes, newlines, control characters)
    becomes a TOML string that reads back as the same text.

    >>> import tomllib
    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> text = problem_toml(replace(p, title='a "b" \\ c\nd'), "s")
    >>> tomllib.loads(text)["problem"]["title"] == 'a "b" \\ c\nd'
    True
    """
    import tomli_w

    from phongcalc.model.engine import shade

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
    if lights:
        doc["lights"] = lights
    geometry: dict = {}
    if problem.sphere is None:
        geometry["N"] = triple(problem.N)
    if problem.P is not None and problem.is_point:
        geometry["P"] = triple(problem.P)
    if problem.eye is not None:
        geometry["eye"] = triple(problem.eye)
    else:
        geometry["V"] = triple(problem.V)
    doc["geometry"] = geometry
    if not problem.is_point:
        doc |= picture_sections(problem, answers(problem))
    else:
        s = shading or shade(problem, "exact")
        doc["expected"] = {
            "I": [key_number(x) for x in s.arith.to_float(s.I)],
            "I_unclamped": [key_number(x) for x in s.arith.to_float(s.I_unclamped)],
        }
    doc["expected"]["tolerance"] = number(tolerance_of(problem))
    comment = "# Written by phongcalc generate; [expected] is the answer key, to 4 decimals.\n"
    return comment + compact_arrays(tomli_w.dumps(doc))



def file_stem(problem: Problem) -> str:
    """What a variant's files are named after: the original's file name without ``.toml``
    (``q08-point-p``, bundled or not)."""
    return Path(file_name(problem.path)).stem if problem.path != "<flags>" else "problem"


def origin(problem: Problem) -> str:
    """The original as a written file names it: ``q08-point-p (bundled)`` for a problem that
    ships with phongcalc (as the loader names it), else its file's name (never its folder:
    the files name no path)."""
    return Path(problem.path).name


PER_VARIANT = (".toml", "-question.md", "-question.tex", ".md")  # the files of variant K


def write_variants(
    problem: Problem,
    count: int,
    seed: int,
    out: str | Path,
    roster: list[str] | None = None,
    outputs=None,
) -> list[Path]:
    """Write variants 1..count of ``problem`` into ``out``.

    Per variant ``STEM-vK.toml`` (the problem with its answer key), ``STEM-vK-question.md`` and
    ``.tex`` (the sheet to hand out, no answer), ``STEM-vK.md`` (the worked solution); for the
    class ``STEM-key.csv`` and ``STEM-key.json``. With a ``roster`` of student ids, student i
    gets variant (i mod count) + 1 and the key names them. The same problem, seed and count
    give the same bytes in every file wherever they are written: no written file names a
    folder, a temporary file or the time.

    Every file goes through the output policy (:mod:`phongcalc.output`): all names are checked
    before the first is written (no existing file is replaced without ``--force``, no link is
    followed out of ``out``), and each is written atomically. Each problem file's text is read
    by phongcalc's loader before any file of its variant is written: a variant that does not
    read back as the same problem, or whose key does not replay, is never written. Where
    standard error is not a terminal, a line per 10 % says how far it is
    (:mod:`phongcalc.progress`).
    """
    from phongcalc.homework.sheets import AnswerKey, KeyRow
    from phongcalc.output import current
    from phongcalc.printers.numbers import count_text
    from phongcalc.progress import working

    outputs = outputs or current()
    out = Path(out)
    stem = file_stem(problem)
    names = [f"{stem}-v{numbered(k)}{ext}" for k in range(1, count + 1) for ext in PER_VARIANT]
    names += [f"{stem}-key.csv", f"{stem}-key.json"]
    what = f"generate {origin(problem)}, {count_text(count)} variant{'s' if count > 1 else ''}"
    with working(what, total=2 * count, lines=True) as tick:
        all_variants = variants(problem, seed, count, tick)  # fails before the folder is made
        outputs.plan([out / name for name in names], folder=out)  # all refused before any write
        outputs.folder(out)  # after the plan: an interrupt can name every file not written
        d = places(problem)
        note = fixed_answer(problem)
        written, rows = [], []
        for k, v in enumerate(all_variants, start=1):
            name = f"{stem}-v{numbered(k)}"
            v = replace(v, title=f"{problem.title} (variant {k})")
            source = f"variant {k} of {origin(problem)}, seed {seed} (phongcalc generate)"
            key, paths = write_variant(v, source, out / name, d, note, outputs)
            written += paths
            rows.append(
                KeyRow(f"v{numbered(k)}", k, paths[0].name, paths[1].name, key.steps, key.asked)
            )
            tick.advance()
    if roster:
        rows = [replace(rows[i % len(rows)], id=student) for i, student in enumerate(roster)]
    answer_key = AnswerKey(file_name(problem.path), seed, d, float(tolerance_of(problem)), note,
                           tuple(rows))
    from phongcalc.printers.base import printer_for

    csv_path, json_path = out / f"{stem}-key.csv", out / f"{stem}-key.json"
    outputs.write_text(csv_path, printer_for("csv").doprint(answer_key), folder=out)
    outputs.write_text(json_path, printer_for("json").doprint(answer_key), folder=out)
    return [*written, csv_path, json_path]


def write_variant(v: Problem, source: str, base: Path, d: int, note, outputs):
    """One variant's four files (``base`` + :data:`PER_VARIANT`): its problem file's text, read
    by phongcalc's loader and solved before anything of it is written, then its question
    sheets and its worked solution. Its answers and the paths."""
    from phongcalc.answers.outcomes import Outcomes
    from phongcalc.homework.sheets import QuestionSheet
    from phongcalc.model.engine import shade
    from phongcalc.printers.base import printer_for

    folder = base.parent
    paths = [base.with_name(base.name + ext) for ext in PER_VARIANT]
    shading = shade(v, "exact") if v.is_point else None
    text = problem_toml(v, source, shading)
    solved, key = solve_written(text, paths[0].name, v, shading)
    solution = printer_for("markdown").doprint(Outcomes((solved,)))
    if note:
        solution += f"\n> {note}\n"
    sheet = QuestionSheet(v, key.asked, d, note)
    texts = (text, printer_for("markdown").doprint(sheet), printer_for("latex").doprint(sheet),
             solution)
    for path, body in zip(paths, texts, strict=True):
        outputs.write_text(path, body, folder=folder)
    return key, paths


def solve_written(text: str, name: str, v: Problem, shading) -> list:
    """The problem file ``name`` (its ``text``, as written) read by phongcalc's loader and
    solved: its derivation (or picture's answer) and its :class:`Answers`; an error where it
    does not read back as ``v`` or its key does not replay. A point's ``shading`` (exact, of
    ``v``) is the loaded problem's too once the two are the same problem field by field."""
    from phongcalc.explain.steps import derive
    from phongcalc.input.toml import Where, parse_toml, problem_from_mapping

    try:
        loaded = problem_from_mapping(parse_toml(text, name), Where(name))
    except ProblemError as exc:  # pragma: no cover - a bug
        raise ProblemError(
            f"{name}: phongcalc made a problem file it cannot read back ({exc}); "
            "not written; report this bug."
        ) from None
    if not same_problem(loaded, v):  # pragma: no cover - a bug
        raise ProblemError(f"{name}: reads back as another problem; not written; report it.")
    loaded = replace(loaded, path=name)  # the files name no folder
    if not loaded.is_point:
        from phongcalc.api import solve_extension

        solved = solve_extension(loaded, "float64")
        key = picture_answers(loaded, picture_expected(loaded))
    else:
        solved = derive(replace(shading, problem=loaded))
        key = point_answers(solved)
    if not all(solved.checks.values()):  # pragma: no cover - the key is the engine's own
        raise ProblemError(f"{name}: the answer key does not replay; report this bug.")
    return [solved, key]
