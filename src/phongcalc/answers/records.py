"""The answers ``solve`` gives for a sweep and for a sphere, and their handouts.

A sweep's answer (:class:`SweepAnswer`) holds its samples, their key points (where each term
peaks, the mirror point, where the total clamps) and the full derivation at the diffuse peak and
at the mirror point; a sphere's (:class:`SphereAnswer`) its darkest and brightest pixel beside
the lecture's analytic answers, with the full derivation at each. Both are records: the
printers of :mod:`phongcalc.printers.render` present them in every format, and they show themselves
in
Jupyter. Every number comes from the one engine (:mod:`phongcalc.model.scene` for the samples).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.lazy import lazy_module
from phongcalc.model.samples import (
    KeyPoint,
    SweepSamples,
    batch_precision,
    brightest_reachable,
    key_points,
    light_arrays,
    shade_sweep,
    shadow_masks,
)
from phongcalc.problem import POINT, Light, Problem, Sphere, Sweep, sub

np = lazy_module("numpy", globals(), "np")


# Answers for solve: a sweep's key points, a sphere's darkest and brightest pixel -------------
def point_derivation(problem: Problem, precision: str):
    """The derivation of the point the file stands for (its keys keep the JSON contract)."""
    from dataclasses import replace

    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    point = replace(problem, expected=None)  # the file's [expected] is about the sweep/sphere
    reference = None if precision == "exact" else shade(point, "mp:50")
    return derive(shade(point, precision), reference)


def colour_list(c) -> list[float]:
    return [float(x) for x in c]


def colour_text(c) -> str:
    """A triple as shown: given fractions exactly, computed floats to 4 digits."""
    from phongcalc.printers.numbers import floats_text, fraction_text

    if all(isinstance(x, Fraction) for x in c):
        return "[" + ", ".join(fraction_text(x) for x in c) + "]"
    return floats_text(c)


def equals(c) -> str:
    """``= [0.12, 0.12, 0]``, or ``≈ [1.153, …]`` when the four digits round."""
    from phongcalc.printers.numbers import rounds, shows_exactly

    if all(isinstance(x, Fraction) for x in c):  # given fractions: exact unless cut short
        return ("= " if all(shows_exactly(x) for x in c) else "≈ ") + colour_text(c)
    return ("≈ " if rounds(c) else "= ") + colour_text(c)


def matches(got, want, tolerance) -> bool:
    return bool(np.all(np.abs(np.asarray(got, float) - np.asarray(want, float)) <= tolerance))


class Shows:
    """What a sweep's and a sphere's answer share: their handout around the table of key points
    or pixels, and Jupyter and print() through the command line's printers."""

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def handout_markdown(self, table: list[str], figure: str | None) -> str:
        """Title, meta, reading, scene, plan, figure, ``table``, each key point's derivation."""
        from phongcalc.printers.escape import markdown_url
        from phongcalc.printers.render import derivation_markdown, markdown_text

        p = self.problem
        lines = [f"## {markdown_text(p.title)}", ""]
        lines += [handout_meta(p, f"{self.picture_precision} (the batch path)"), ""]
        if p.reading:
            lines += [f"> **Reading.** {markdown_text(p.reading)}", ""]
        lines += ["**Scene.** " + markdown_text(" ".join(self.scene_lines())), ""]
        lines += ["**Plan.** " + markdown_text(" ".join(plan_sentences(p))), ""]
        if figure:
            lines += [f"![{markdown_text(p.title)}]({markdown_url(figure)})", ""]
        lines += [*table, ""]
        for label, d in self.derivations():
            lines += [f"### At {markdown_text(label)}", ""]
            lines += [derivation_markdown(d, heading=False)]
        lines += check_markdown(self.checks, self.expected)
        return "\n".join(lines).rstrip() + "\n"

    def handout_latex(self, table: list[str], figure: str | None) -> str:
        """The same as LaTeX body text."""
        from phongcalc.printers.render import derivation_latex, latex_text

        p = self.problem
        body = [rf"\section*{{{latex_text(p.title)}}}"]
        meta = handout_meta(p, self.picture_precision, md=False)
        body.append(r"\noindent " + latex_text(meta) + r"\par")
        if p.reading:
            body.append(r"\begin{quote}\textit{Reading.} " + latex_text(p.reading) + r"\end{quote}")
        scene = latex_text(" ".join(self.scene_lines()))
        body.append(r"\noindent\textbf{Scene.} " + scene + r"\par")
        plan = latex_text(" ".join(plan_sentences(p)))
        body.append(r"\noindent\textbf{Plan.} " + plan + r"\par")
        if figure:
            body.append(latex_figure(figure))
        body += table
        for label, d in self.derivations():
            body.append(rf"\subsection*{{At {latex_text(label)}}}")
            body.append(derivation_latex(d, heading=False))
        body += check_latex(self.checks, self.expected)
        return "\n".join(body)

    def __str__(self) -> str:
        from phongcalc.printers.render import plain_text

        return plain_text([self])


@dataclass
class SweepAnswer(Shows):
    """``solve`` on a sweep: the samples, their key points and the point derivation."""

    run: SweepSamples
    points: list[KeyPoint]
    precision_asked: str  # for the point derivation, made only when JSON asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    @property
    def problem(self) -> Problem:
        return self.run.problem

    @property
    def picture_precision(self) -> str:
        return self.run.precision

    def peak(self) -> tuple[int, np.ndarray, np.ndarray]:
        """The sample where the total (largest channel, before clamping) is largest."""
        k = int(np.argmax(self.run.I_unclamped.max(axis=-1)))
        return k, self.run.I_unclamped[k], self.run.I[k]

    def json_object(self) -> dict:
        from phongcalc.printers.render import json_object

        point = point_derivation(self.problem, self.precision_asked)
        obj = with_shadows(json_object(point), self.problem)
        k, unclamped, clamped = self.peak()
        obj["kind"] = "sweep"
        obj["sweep"] = {
            "precision": self.run.precision,
            "from": colour_list(self.problem.sweep.start),
            "to": colour_list(self.problem.sweep.stop),
            "steps": len(self.run.s),
            "axis": self.run.axis,
            "key_points": [
                {
                    "name": p.name,
                    "x": p.x,
                    "value": p.value,
                    "until": p.until,
                    "text": p.text,
                }
                for p in self.points
            ],
            "peak": {
                "x": float(self.run.x[k]),
                "P": colour_list(self.run.P[k]),
                "I_unclamped": colour_list(unclamped),
                "I": colour_list(clamped),
            },
        }
        obj["derivations"] = [{"at": label, **json_object(d)} for label, d in self.derivations()]
        return with_checks(obj, self.checks, self.expected)

    def rich_text(self):
        from rich.console import Group
        from rich.text import Text

        from phongcalc.pictures.plot import chart_sweep
        from phongcalc.printers.escape import terminal

        p, run = self.problem, self.run
        parts = [Text(terminal(p.title), style="bold underline")]
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {run.precision} (the batch path)"]
        parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
        if p.reading:
            parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
        sweep: Sweep = p.sweep
        parts.append(
            Text(
                f"The point moves from {colour_text(sweep.start)} to {colour_text(sweep.stop)} in "
                f"{sweep.steps} steps; N = {colour_text(p.N)} stays fixed.",
                style="cyan",
            )
        )
        parts.append(chart_sweep(run))
        axis = run.axis or "s"
        for point in self.points:
            line = Text(f"  {point.name:<24}", style="bold")
            if point.until is not None:
                line.append(f"{axis} = {point.x:.4g} … {point.until:.4g}")
            else:
                line.append(f"{axis} = {point.x:.4g}")
            if point.value is not None and not point.text.startswith(("R̂", "N̂", "largest")):
                line.append(f", {point.value:.4g}")
            if point.text:
                line.append(f"  ({point.text})", style="dim")
            parts.append(line)
        parts.extend(check_lines(self.checks, self.expected))
        return Group(*parts)

    def sample_points(self) -> list[tuple[str, int]]:
        """(label, sample) of the places a handout derives in full: the diffuse peak and each
        light's mirror point (the sample nearest it)."""
        run, out = self.run, []
        size = run.diffuse.max(axis=-1)
        if size.max() > 0:
            k = int(np.argmax(size))
            out.append((f"the diffuse peak ({run.axis or 's'} = {run.x[k]:.4g})", k))
        for i, dots in enumerate(run.R_dot_V):
            if dots is None:
                continue
            k = int(np.argmax(dots))
            which = f", light {i + 1}" if len(run.R_dot_V) > 1 else ""
            label = f"the mirror point{which} ({run.axis or 's'} = {run.x[k]:.4g})"
            if all(k != j for _, j in out):
                out.append((label, k))
        return out

    def derivations(self):
        """(label, Derivation) at each of :meth:`sample_points`, in the asked precision."""
        return [
            (label, point_derivation(sweep_sample(self.problem, k), self.precision_asked))
            for label, k in self.sample_points()
        ]

    def scene_lines(self) -> list[str]:
        p, sweep = self.problem, self.problem.sweep
        lines = [
            f"The point moves from {colour_text(sweep.start)} to {colour_text(sweep.stop)} in "
            f"{sweep.steps} samples; N = {colour_text(p.N)} stays fixed."
        ]
        return lines + scene_description(p)

    def markdown(self, figure: str | None = None) -> str:
        from phongcalc.printers.render import markdown_text

        axis = self.run.axis or "s"
        lines = [f"| key point | {axis} | value | note |", "|---|---|---|---|"]
        for kp in self.points:
            where = f"{kp.x:.4g}" + (f" … {kp.until:.4g}" if kp.until is not None else "")
            value = "" if kp.value is None else f"{kp.value:.4g}"
            lines.append(f"| {kp.name} | {where} | {value} | {markdown_text(kp.text)} |")
        return self.handout_markdown(lines, figure)

    def latex(self, figure: str | None = None) -> str:
        from phongcalc.printers.render import latex_text

        axis = self.run.axis or "s"
        rows = [
            rf"{latex_text(kp.name)} & {kp.x:.4g}"
            + (f" -- {kp.until:.4g}" if kp.until is not None else "")
            + (rf" & {kp.value:.4g} \\" if kp.value is not None else r" & \\")
            for kp in self.points
        ]
        table = [
            r"\begin{tabular}{lll}",
            rf"key point & ${axis}$ & value \\ \hline",
            *rows,
            r"\end{tabular}",
        ]
        return self.handout_latex(table, figure)


def sweep_sample(problem: Problem, k: int) -> Problem:
    """The point problem at sample k of a sweep, exactly: P = from + (to − from)·k/(steps − 1)."""
    sweep: Sweep = problem.sweep
    t = Fraction(k, sweep.steps - 1)
    P = tuple(a + (b - a) * t for a, b in zip(sweep.start, sweep.stop, strict=True))
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    title = f"{problem.title}, at P = {colour_text(P)}"
    return replace(problem, P=P, V=V, title=title, **POINT, expected=None)


def scene_description(p: Problem) -> list[str]:
    """The lights and the eye, in words, for a handout."""
    lines = []
    for i, light in enumerate(p.lights):
        where = (
            f"toward L = {colour_text(light.L)}"
            if light.position is None
            else f"at {colour_text(light.position)}"
        )
        extra = []
        if light.attenuation is not None:
            extra.append("attenuation (a, b, c) = " + colour_text(light.attenuation))
        if light.spot_direction is not None:
            extra.append(
                f"a spotlight along D = {colour_text(light.spot_direction)}, cutoff "
                f"{float(light.spot_cutoff):g}°, exponent {float(light.spot_exponent):g}"
            )
        if light.in_shadow:
            extra.append("in shadow")
        tail = f" ({'; '.join(extra)})" if extra else ""
        lines.append(f"Light {i + 1}: I_L = {colour_text(light.I_L)} {where}{tail}.")
    if p.eye is not None:
        lines.append(f"The eye is at {colour_text(p.eye)}.")
    else:
        lines.append(f"The eye looks along −V, V = {colour_text(p.V)} (orthographic).")
    lines.append(
        f"Material: k_a = {colour_text(p.k_a)}, k_d = {colour_text(p.k_d)}, "
        f"k_s = {colour_text(p.k_s)}, n = {float(p.n):g}; I_a = {colour_text(p.I_a)}; "
        f"model {p.model}."
    )
    return lines


def plan_sentences(p: Problem) -> tuple[str, ...]:
    """The scene's effect plan (for every point, not the one the file stands for)."""
    from phongcalc.model.plan import plan_scene

    sentences = plan_scene(p, point=False).sentences
    if p.occluders:
        sentences += (f"{len(p.occluders)} occluder(s) cast shadows.",)
    return sentences


def handout_meta(p: Problem, precision: str, md: bool = True) -> str:
    from phongcalc.printers.escape import markdown_code
    from phongcalc.printers.render import markdown_text

    meta = [markdown_code(p.path) if md else p.path]
    meta += [markdown_text(p.source) if md else p.source] if p.source else []
    return " · ".join(meta + [f"model: {p.model}", f"precision: {precision}"])


def latex_figure(figure: str) -> str:
    from phongcalc.printers.render import latex_path

    return "\n".join(
        [
            r"\begin{center}",
            rf"\includegraphics[width=0.8\linewidth]{{{latex_path(figure)}}}",
            r"\end{center}",
        ]
    )


def check_markdown(checks: dict, expected: dict) -> list[str]:
    out = [""] if checks else []
    for key, ok in checks.items():
        mark = "✓ matches" if ok else "✗ differs from"
        out.append(f"- {mark} the expected {key} = {colour_text(expected[key])}")
    return out


def check_latex(checks: dict, expected: dict) -> list[str]:
    from phongcalc.printers.render import latex_text

    return [
        r"\noindent "
        + latex_text(f"{'matches' if ok else 'differs from'} the expected {key} = "
                     f"{colour_text(expected[key])}")
        + r"\par"
        for key, ok in checks.items()
    ]


def with_shadows(obj: dict, problem: Problem) -> dict:
    """The point's plan knows no occluders; a picture with them calls for shadows."""
    if problem.occluders and "shadow" not in obj.get("effects", []):
        obj["effects"] = [*obj.get("effects", []), "shadow"]
        obj.get("skipped", {}).pop("shadow", None)
    return obj


def with_checks(obj: dict, checks: dict, expected: dict) -> dict:
    """The picture's [expected] checks (peak, darkest, brightest) in place of the point's."""
    obj.pop("expected", None)
    obj.pop("matches_expected", None)
    if checks:
        obj["expected"] = expected
        obj["matches_expected"] = all(checks.values())
    return obj


def check_lines(checks: dict, expected: dict):
    from rich.text import Text

    out = []
    for key, ok in checks.items():
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        out.append(Text(f"{mark} the expected {key} = {colour_text(expected[key])}", style=style))
    return out


def solve_sweep(problem: Problem, precision: str) -> SweepAnswer:
    """Shade the sweep; its ``[expected]`` I and I_unclamped are those of its brightest sample."""
    run = shade_sweep(problem, batch_precision(precision))
    answer = SweepAnswer(run, key_points(run), precision)
    if problem.expected is not None:
        k, unclamped, clamped = answer.peak()
        tol = float(problem.expected.tolerance)
        for key, got in (("I", clamped), ("I_unclamped", unclamped)):
            want = getattr(problem.expected, key)
            if want is not None:
                answer.expected[key] = colour_list(want)
                answer.checks[key] = matches(got, answer.expected[key], tol)
    return answer


@dataclass(frozen=True)
class Pixel:
    """One pixel of a rendered sphere, with the values that explain its colour."""

    row: int
    col: int
    P: tuple[float, ...]
    N_hat: tuple[float, ...]
    I_unclamped: tuple[float, ...]
    I: tuple[float, ...]
    N_dot_L: tuple  # per light, raw (before max(0, ·)); None for a light the plan drops
    R_dot_V: tuple  # per light, raw; N̂·Ĥ for Blinn-Phong

    def json_object(self, model: str) -> dict:
        spec = "R_dot_V" if model == "phong" else "N_dot_H"
        return {
            "pixel": [self.row, self.col],
            "P": list(self.P),
            "N_hat": list(self.N_hat),
            "N_dot_L": list(self.N_dot_L),
            spec: list(self.R_dot_V),
            "I_unclamped": list(self.I_unclamped),
            "I": list(self.I),
        }


@dataclass(frozen=True)
class Analytic:
    """The lecture's analytic answer and whether this scene's image reaches it."""

    I_unclamped: tuple[float, ...]
    I: tuple[float, ...]
    reachable: bool
    reached: bool
    why: str

    @property
    def verdict(self) -> str:
        if self.reached:
            return "reached"
        return "not reached" if self.reachable else "cannot be reached with this light and eye"


@dataclass
class SphereAnswer(Shows):
    """``solve`` on a sphere: the darkest and brightest pixel beside the analytic answers."""

    problem: Problem
    precision: str
    size: int
    darkest: Pixel
    brightest: Pixel
    analytic_darkest: Analytic
    analytic_brightest: Analytic
    precision_asked: str  # for the point derivation, made only when JSON asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    def json_object(self) -> dict:
        from phongcalc.printers.render import json_object

        point = point_derivation(self.problem, self.precision_asked)
        obj = with_shadows(json_object(point), self.problem)
        obj["kind"] = "sphere"
        sphere: Sphere = self.problem.sphere
        obj["sphere"] = {
            "center": colour_list(sphere.center),
            "radius": float(sphere.radius),
            "size": self.size,
            "precision": self.precision,
            "view": "orthographic" if self.problem.eye is None else "perspective",
        }
        obj["darkest"] = self.darkest.json_object(self.problem.model)
        obj["brightest"] = self.brightest.json_object(self.problem.model)
        obj["analytic"] = {
            name: {
                "I_unclamped": list(a.I_unclamped),
                "I": list(a.I),
                "reachable": a.reachable,
                "reached": a.reached,
                "why": a.why,
            }
            for name, _, a in self.rows()
        }
        obj["derivations"] = [{"at": label, **json_object(d)} for label, d in self.derivations()]
        return with_checks(obj, self.checks, self.expected)

    @property
    def picture_precision(self) -> str:
        return self.precision

    def rows(self):
        """(name, pixel, analytic) for the darkest and the brightest pixel."""
        return (
            ("darkest", self.darkest, self.analytic_darkest),
            ("brightest", self.brightest, self.analytic_brightest),
        )

    def pixel_text(self, px: Pixel) -> str:
        spec = "R̂·V̂" if self.problem.model == "phong" else "N̂·Ĥ"

        def dots(values):
            return ", ".join("dropped" if v is None else f"{v:.4g}" for v in values) or "no light"

        return (
            f"pixel (row {px.row}, col {px.col}), N̂·L̂ = {dots(px.N_dot_L)}, "
            f"{spec} = {dots(px.R_dot_V)}"
        )

    def rich_text(self):
        from rich.console import Group
        from rich.text import Text

        from phongcalc.printers.escape import terminal

        p = self.problem
        parts = [Text(terminal(p.title), style="bold underline")]
        view = "orthographic along −V" if p.eye is None else "perspective from the eye"
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {self.precision} (the batch path)"]
        parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
        if p.reading:
            parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
        parts.append(
            Text(f"Rendered {self.size}×{self.size}, {view}; row 0 is the top.", style="cyan")
        )
        for name, px, analytic in self.rows():
            r, g, b = (round(255 * x) for x in px.I)
            line = Text(f"{name.capitalize():<10} ", style="bold")
            line.append("    ", style=f"on rgb({r},{g},{b})")
            line.append(f" I {equals(px.I_unclamped)}", style="bold")
            if px.I_unclamped != px.I:
                line.append(f" → {colour_text(px.I)}", style="bold")
            line.append(f"  at {self.pixel_text(px)}")
            parts.append(line)
            what = "ambient only" if name == "darkest" else "every term at its maximum"
            verdict = analytic.verdict
            style = "green" if analytic.reached else "yellow"
            note = Text(f"{'':<11}analytic ({what}): {colour_text(analytic.I_unclamped)}")
            if analytic.I_unclamped != analytic.I:
                note.append(f" → {colour_text(analytic.I)}")
            note.append(f"; {verdict}: {analytic.why}.", style=style)
            parts.append(note)
        parts.extend(check_lines(self.checks, self.expected))
        return Group(*parts)

    def derivations(self):
        """(label, Derivation) at the darkest and the brightest pixel, from the pixel's point."""
        out = []
        for name, px, _ in self.rows():
            label = f"the {name} pixel (row {px.row}, col {px.col})"
            precision = "float64" if self.precision_asked == "exact" else self.precision_asked
            out.append((label, point_derivation(pixel_problem(self.problem, px), precision)))
        return out

    def scene_lines(self) -> list[str]:
        p, sphere = self.problem, self.problem.sphere
        view = "orthographic along −V" if p.eye is None else "perspective from the eye"
        lines = [
            f"A sphere of radius {float(sphere.radius):g} around {colour_text(sphere.center)}, "
            f"rendered {self.size}×{self.size}, {view}; row 0 is the top."
        ]
        return lines + scene_description(p)

    def markdown(self, figure: str | None = None) -> str:
        lines = ["| pixel | I | where | analytic |", "|---|---|---|---|"]
        for name, px, a in self.rows():
            lines.append(
                f"| {name} | {colour_text(px.I_unclamped)} | {self.pixel_text(px)} | "
                f"{colour_text(a.I_unclamped)} ({a.verdict}: "
                f"{a.why}) |"
            )
        return self.handout_markdown(lines, figure)

    def latex(self, figure: str | None = None) -> str:
        from phongcalc.printers.render import latex_text

        body = [r"\begin{itemize}"]
        for name, px, a in self.rows():
            body.append(
                rf"\item {name}: "
                + latex_text(f"I = {colour_text(px.I_unclamped)} at {self.pixel_text(px)}")
                + "; analytic "
                + latex_text(f"{colour_text(a.I_unclamped)}, {a.why}.")
            )
        body.append(r"\end{itemize}")
        return self.handout_latex(body, figure)


def pixel_problem(problem: Problem, px: Pixel) -> Problem:
    """The point problem a pixel shows: its float64 point P and the normal N̂ of the sphere it
    sees there (the main one or an occluder), each light in shadow there marked so."""
    P = tuple(Fraction(x) for x in px.P)
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    Pa = np.array([px.P])
    Ls, _ = light_arrays(problem, Pa)
    lit = shadow_masks(problem, Pa, Ls)
    lights = tuple(
        replace(light, in_shadow=True) if lit is not None and not lit[i][0] else light
        for i, light in enumerate(problem.lights)
    )
    title = f"{problem.title}, at pixel (row {px.row}, col {px.col})"
    N = tuple(Fraction(x) for x in px.N_hat)
    return replace(problem, P=P, N=N, V=V, lights=lights, title=title, **POINT, expected=None)


def sphere_pixel(k: int, mask, P, shading) -> Pixel:
    """Pixel k of the mask's pixels with the engine's values there (N̂ of the sphere it sees)."""
    rows, cols = np.nonzero(mask)

    def at(values):
        return tuple(None if v is None else float(np.asarray(v)[k]) for v in values)

    return Pixel(
        int(rows[k]),
        int(cols[k]),
        tuple(float(x) for x in P[k]),
        tuple(float(x) for x in np.asarray(shading.N_hat)[k]),
        tuple(float(x) for x in np.asarray(shading.I_unclamped)[k]),
        tuple(float(x) for x in np.asarray(shading.I)[k]),
        at([rec.N_dot_L_raw for rec in shading.lights]),
        at([rec.spec_dot_raw for rec in shading.lights]),
    )


def analytic_extremes(problem: Problem, precision: str = "mp:50"):
    """Ambient only, and every term at its maximum: the lecture's Q3 and Q4 (0.12 and 1.22).

    Both are Shadings of the one engine (in 50-digit mpmath) at a point chosen for them: with no
    light at all, I = I_a·k_a; with N̂ = L̂ = V̂ for every light (N̂·L̂ = R̂·V̂ = N̂·Ĥ = 1),
    I = I_a·k_a + Σ I_L·(k_d + k_s). Attenuation and spotlights can only lower the second, so
    they are left out; a light in shadow stays out.
    """
    from phongcalc.model.engine import shade

    toward = (Fraction(0), Fraction(0), Fraction(1))
    dark = replace(problem, lights=(), **POINT)
    lights = tuple(Light(I_L=light.I_L, L=toward, in_shadow=light.in_shadow)
                   for light in problem.lights)
    bright = replace(problem, N=toward, V=toward, P=None, lights=lights, **POINT)
    return shade(dark, precision), shade(bright, precision)


def solve_sphere(problem: Problem, precision: str) -> SphereAnswer:
    """Render the sphere at its ``size`` and find its darkest and brightest pixel.

    A pixel's brightness is the sum of its channels before clamping; ties go to the first pixel
    in reading order (row by row from the top).
    """
    from phongcalc.pictures.image import shade_sphere

    sphere: Sphere = problem.sphere
    mask, P, shading = shade_sphere(problem, sphere.size, batch_precision(precision))
    if not np.any(mask):
        raise ProblemError(
            f"{problem.path}: [sphere] covers no pixel centre at size {sphere.size}; "
            "give a larger size."
        )
    score = np.asarray(shading.I_unclamped, dtype=np.float64).sum(axis=-1)
    darkest = sphere_pixel(int(np.argmin(score)), mask, P, shading)
    brightest = sphere_pixel(int(np.argmax(score)), mask, P, shading)
    dark, bright = analytic_extremes(problem)
    low, high = dark.I_unclamped, bright.I_unclamped
    eps = 1e-6 if batch_precision(precision) == "float64" else 1e-3
    reached_low = matches(darkest.I_unclamped, colour_list(low), eps)
    reached_high = matches(brightest.I_unclamped, colour_list(high), eps)
    if reached_low:
        why_low = "where every light is behind the surface (N̂·L̂ ≤ 0)"
        if low == high:
            why_low = "every pixel has this colour"
    else:
        why_low = "every visible pixel gets some direct light"
    reachable, why_high = brightest_reachable(problem)
    if low == high:
        reachable, why_high = True, "every pixel has this colour"
    elif reachable and not reached_high:
        why_high += "; no pixel centre falls exactly there (an odd size puts one on the axis)"
    answer = SphereAnswer(
        problem,
        shading.precision,
        sphere.size,
        darkest,
        brightest,
        Analytic(tuple(map(float, low)), tuple(map(float, dark.I)), True, reached_low, why_low),
        Analytic(
            tuple(map(float, high)), tuple(map(float, bright.I)), reachable, reached_high, why_high
        ),
        precision,
    )
    if problem.expected is not None:
        tol = float(problem.expected.tolerance)
        for key in ("darkest", "brightest"):
            want = problem.expected.values.get(key)
            if want is not None:
                got = getattr(answer, key).I
                answer.expected[key] = colour_list(want)
                answer.checks[key] = matches(got, answer.expected[key], tol)
    return answer


def solve_extension(problem: Problem, precision: str):
    """The answer ``solve`` gives for a sweep or a sphere problem."""
    if problem.sweep is not None:
        return solve_sweep(problem, precision)
    return solve_sphere(problem, precision)
