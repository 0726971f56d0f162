"""The formula of every derivation step, as text and as LaTeX: one table keyed by step key.

A :class:`~phongcalc.explain.steps.Step` holds its key, its inputs (:attr:`Step.args`, values
by name) and the variant of its formula (:attr:`Step.form`: the specular cosine a Blinn-Phong
step uses, a spotlight's case); the printers turn that into symbols here, so a new format is a
new column of this table, not an edit of the derivation. Each entry is (formula, fill): the
formula in symbols and the same formula with ``{name}`` where the number of the step's
argument ``name`` goes. An entry reads only the step's key, form and its arguments' names, so
the two are made once for each such shape of step (:func:`shape`: a derivation of 10,000
lights has a dozen shapes), and the numbers put in by position.

>>> from phongcalc.explain.steps import Step
>>> formula(Step("N_hat", "Normalize the surface normal")), formula(Step("I", "Clamp"), latex=True)
('N̂ = N / ‖N‖', 'I = \\\\min(1, I)')
"""

from __future__ import annotations

from string import Formatter

# The specular cosine of each model: (text, LaTeX).
SPEC_SYMBOLS = {
    "R_dot_V": ("R̂·V̂", r"\hat{R} \cdot \hat{V}"),
    "N_dot_H": ("N̂·Ĥ", r"\hat{N} \cdot \hat{H}"),
}
# The factors that scale a light's diffuse and specular term: (text, LaTeX) after the formula.
FACTOR_SYMBOLS = {"f_att": ("·f_att", r" f_{att}"), "f_spot": ("·f_spot", r" f_{spot}")}


def spec_symbol(step, latex: bool) -> str:
    """R̂·V̂ (Phong) or N̂·Ĥ (Blinn-Phong): the step's form names the one it uses."""
    key = next((f for f in step.form if f in SPEC_SYMBOLS), "R_dot_V")
    return SPEC_SYMBOLS[key][latex]


def factors(step, latex: bool) -> str:
    """·f_att·f_spot: the factors among the step's arguments, in their order."""
    return "".join(FACTOR_SYMBOLS[a.name][latex] for a in step.args if a.name in FACTOR_SYMBOLS)


def scale(step, latex: bool) -> str:
    """`` · {f_att} · {f_spot}``: where the factors' numbers go."""
    op = r" \cdot " if latex else " · "
    return "".join(op + "{" + a.name + "}" for a in step.args if a.name in FACTOR_SYMBOLS)


def spot_fill(step, latex: bool) -> str:
    case = step.form[0] if step.form else "inside"
    if case == "no_cone":  # OpenGL 2.1 §2.14.1: a cutoff of 180° is no spotlight at all
        return (r"1 \ (\cos 180^\circ = {cos_cutoff}\text{{: no cone}})" if latex
                else "1 (cos 180° = {cos_cutoff}: no cone)")
    if case == "outside":
        return (r"0 \ (\text{{outside: }} {spot_cos} < {cos_cutoff})" if latex
                else "0 (outside: {spot_cos} < {cos_cutoff})")
    return r"\max(0, {spot_cos})^{{{e}}}" if latex else "max(0, {spot_cos})^{e}"


def pair_fill(step, latex: bool) -> str:
    """``{R_hat} · {V_hat}``: the dot product of the step's two arguments."""
    a, b = (arg.name for arg in step.args[:2])
    return "{" + a + "}" + (r" \cdot " if latex else " · ") + "{" + b + "}"


def constant(text: str, latex: str | None = None):
    """A table entry that is the same for every step of its key."""
    return lambda step, as_latex: latex if as_latex and latex is not None else text


# key → (formula, fill); each a function of (step, latex).
FORMULAS = {
    "N_hat": (constant("N̂ = N / ‖N‖", r"\hat{N} = N / \lVert N \rVert"),
              constant("{N} / {norm_N}")),
    "V_hat": (constant("V̂ = V / ‖V‖", r"\hat{V} = V / \lVert V \rVert"),
              constant("{V} / {norm_V}")),
    "ambient": (constant("I_a·k_a", r"I_a k_a"), constant("{I_a} ⊙ {k_a}", r"{I_a} \odot {k_a}")),
    "light": (constant("—"), constant("")),
    "L": (constant("L = position − P", r"L = \text{position} - P"),
          constant("{position} − {P}", "{position} - {P}")),
    "L_hat": (constant("L̂ = L / ‖L‖", r"\hat{L} = L / \lVert L \rVert"),
              constant("{L} / {norm_L}")),
    "N_dot_L": (constant("N̂·L̂", r"\hat{N} \cdot \hat{L}"), pair_fill),
    "distance": (constant("d = ‖L‖", r"d = \lVert L \rVert"),
                 constant("‖{L}‖", r"\lVert {L} \rVert")),
    "attenuation": (
        constant("f_att = 1/(a + b·d + c·d²)", r"f_{att} = 1/(a + b d + c d^2)"),
        constant("1/({a} + {b}·{d} + {c}·({d})²)", r"1/({a} + {b} \cdot {d} + {c} \cdot ({d})^2)"),
    ),
    "spot_cos": (
        constant("−L̂·D̂ = −L̂·D / ‖D‖",
                 r"-\hat{L} \cdot \hat{D} = -\hat{L} \cdot D / \lVert D \rVert"),
        constant("−{L_hat} · {D} / {norm_D}", r"-{L_hat} \cdot {D} / {norm_D}"),
    ),
    "spot": (
        constant("f_spot = max(0, −L̂·D̂)^e if −L̂·D̂ ≥ cos(cutoff), else 0",
                 r"f_{spot} = \max(0, -\hat{L} \cdot \hat{D})^{e} \text{ if } "
                 r"-\hat{L} \cdot \hat{D} \ge \cos(\text{cutoff}) \text{, else } 0"),
        spot_fill,
    ),
    "diffuse": (
        lambda s, latex: (r"I_L k_d \max(0, \hat{N} \cdot \hat{L})" if latex
                          else "I_L·k_d·max(0, N̂·L̂)") + factors(s, latex),
        lambda s, latex: (r"{I_L} \odot {k_d} \cdot \max(0, {N_dot_L})" if latex
                          else "{I_L} ⊙ {k_d} · max(0, {N_dot_L})") + scale(s, latex),
    ),
    "R_hat": (
        constant("R̂ = 2N̂(N̂·L̂) − L̂", r"\hat{R} = 2\hat{N}(\hat{N} \cdot \hat{L}) - \hat{L}"),
        constant("2·{N_hat}·({N_dot_L}) − {L_hat}", r"2 \cdot {N_hat} \cdot ({N_dot_L}) - {L_hat}"),
    ),
    "H_hat": (
        constant("Ĥ = (L̂ + V̂) / ‖L̂ + V̂‖",
                 r"\hat{H} = (\hat{L} + \hat{V}) / \lVert \hat{L} + \hat{V} \rVert"),
        constant("({L_hat} + {V_hat}) / ‖{L_hat} + {V_hat}‖",
                 r"({L_hat} + {V_hat}) / \lVert {L_hat} + {V_hat} \rVert"),
    ),
    "R_dot_V": (constant(*SPEC_SYMBOLS["R_dot_V"]), pair_fill),
    "N_dot_H": (constant(*SPEC_SYMBOLS["N_dot_H"]), pair_fill),
    "spec_factor": (
        lambda s, latex: (rf"\max(0, {spec_symbol(s, True)})^{{n}}" if latex
                          else f"max(0, {spec_symbol(s, False)})^n"),
        lambda s, latex: (r"\max(0, {" + s.args[0].name + "})^{{{n}}}" if latex
                          else "max(0, {" + s.args[0].name + "})^{n}"),
    ),
    "specular": (
        lambda s, latex: (rf"I_L k_s \max(0, {spec_symbol(s, True)})^{{n}}" if latex
                          else f"I_L·k_s·max(0, {spec_symbol(s, False)})^n") + factors(s, latex),
        lambda s, latex: (r"{I_L} \odot {k_s} \cdot {spec_factor}" if latex
                          else "{I_L} ⊙ {k_s} · {spec_factor}") + scale(s, latex),
    ),
    "I_unclamped": (
        constant("I = ambient + Σ diffuse + Σ specular",
                 r"I = I_a k_a + \sum_L \left( \text{diffuse} + \text{specular} \right)"),
        lambda s, latex: " + ".join("{" + a.name + "}" for a in s.args) or "0",
    ),
    "I": (constant("I = min(1, I)", r"I = \min(1, I)"),
          constant("min(1, {I_unclamped})", r"\min(1, {I_unclamped})")),
}


# Eye space and the triangle's shading modes (explain/transform.py, explain/triangle.py) ------
def light_eye_fill(step, latex: bool) -> str:
    """V·position for a point light, V₃ₓ₃·L for a direction."""
    other = "position" if "position" in step.form else "L"
    return "{view} " + (r"\cdot " if latex else "· ") + "{" + other + "}"


FORMULAS.update({
    "model_view": (constant("M = V·M_model", r"M = V M_{model}"),
                   constant("{view} · {model}", r"{view} \cdot {model}")),
    "P_eye": (constant("P_eye = M·P", r"P_{eye} = M P"),
              constant("{model_view} · {P}", r"{model_view} \cdot {P}")),
    "normal_matrix": (constant("(M₃ₓ₃⁻¹)ᵀ = cof(M₃ₓ₃) / det M₃ₓ₃",
                               r"(M_{3\times3}^{-1})^T = \operatorname{cof}(M_{3\times3}) / "
                               r"\det M_{3\times3}"),
                      constant("cof({M3}) / {det}", r"\operatorname{{cof}}({M3}) / {det}")),
    "N_eye": (constant("N_eye = (M₃ₓ₃⁻¹)ᵀ·N", r"N_{eye} = (M_{3\times3}^{-1})^T N"),
              constant("{normal_matrix} · {N}", r"{normal_matrix} \cdot {N}")),
    "L_eye": (lambda s, latex: (r"L_{eye} = V \cdot \text{position}" if latex
                                else "L_eye = V·position") if "position" in s.form
              else (r"L_{eye} = V_{3\times3} L" if latex else "L_eye = V₃ₓ₃·L"),
              light_eye_fill),
    "V_eye": (constant("V = −P_eye", r"V = -P_{eye}"), constant("−{P_eye}", "-{P_eye}")),
    "N_by_M": (constant("N′ = M₃ₓ₃·N", r"N' = M_{3\times3} N"),
               constant("{M3} · {N}", r"{M3} \cdot {N}")),
    "I_by_M": (constant("I′ = min(1, ambient + Σ diffuse′ + Σ specular′)",
                        r"I' = \min(1, I_a k_a + \sum_L (\text{diffuse}' + \text{specular}'))"),
               lambda s, latex: (r"\min(1, " if latex else "min(1, ")
               + " + ".join("{" + a.name + "}" for a in s.args) + ")"),
    "face_normal": (constant("N_face = ±(p1 − p0) × (p2 − p0)",
                             r"N_{face} = \pm (p_1 - p_0) \times (p_2 - p_0)"),
                    constant("±({p1} − {p0}) × ({p2} − {p0})",
                             r"\pm ({p1} - {p0}) \times ({p2} - {p0})")),
    "centroid": (constant("P = (p0 + p1 + p2) / 3", r"P = (p_0 + p_1 + p_2) / 3"),
                 constant("({p0} + {p1} + {p2}) / 3")),
    "P_interp": (constant("P = w0·p0 + w1·p1 + w2·p2", r"P = w_0 p_0 + w_1 p_1 + w_2 p_2"),
                 constant("{w0}·{p0} + {w1}·{p1} + {w2}·{p2}",
                          r"{w0} {p0} + {w1} {p1} + {w2} {p2}")),
    "N_interp": (constant("N = w0·n0 + w1·n1 + w2·n2", r"N = w_0 n_0 + w_1 n_1 + w_2 n_2"),
                 constant("{w0}·{n0} + {w1}·{n1} + {w2}·{n2}",
                          r"{w0} {n0} + {w1} {n1} + {w2} {n2}")),
    "gouraud": (constant("I = w0·I0 + w1·I1 + w2·I2 (unclamped)",
                         r"I = w_0 I_0 + w_1 I_1 + w_2 I_2"),
                constant("{w0}·{I0} + {w1}·{I1} + {w2}·{I2}",
                         r"{w0} {I0} + {w1} {I1} + {w2} {I2}")),
})


SHAPES: tuple[dict, dict] = ({}, {})  # text, LaTeX: (key, form, *argument names) → [formula, fill]
SHAPES_KEPT = 4096  # shapes kept at once (a long session of many problems starts again)
UNMADE = object()  # a shape's fill not yet asked for (a skipped step has none to make)


def shape(step, latex: bool = False, filled: bool = True) -> list:
    """``[formula, fill]``: the step's formula and, where ``filled``, its fill with each
    ``{name}`` numbered by the argument's place (``{0} / {1}``; None where nothing is filled
    in), each made once per shape of step."""
    shapes = SHAPES[latex]
    key = (step.key, step.form, *[a.name for a in step.args])
    found = shapes.get(key)
    if found is None:
        if len(shapes) >= SHAPES_KEPT:
            shapes.clear()
        found = shapes[key] = [FORMULAS[step.key][0](step, latex), UNMADE]
    if filled and found[1] is UNMADE:
        fill = FORMULAS[step.key][1](step, latex)
        found[1] = by_place(fill, key[2:]) if fill else None
    return found


def by_place(fill: str, names: tuple) -> str:
    """``fill`` with each ``{name}`` as ``{k}``, the place of the (last) argument so named,
    its text kept (a name no argument has stays, and str.format says so)."""
    place = {name: k for k, name in enumerate(names)}
    out = []
    for text, field, spec, conversion in Formatter().parse(fill):
        out.append(text.replace("{", "{{").replace("}", "}}"))
        if field is not None:
            out.append("{" + str(place.get(field, field)) + ("!" + conversion if conversion else "")
                       + (":" + spec if spec else "") + "}")
    return "".join(out)


def formula(step, latex: bool = False) -> str:
    """The step's formula in symbols: ``N̂ = N / ‖N‖``."""
    return shape(step, latex, filled=False)[0]


def inputs(step, latex: bool = False) -> str:
    """The formula with the step's numbers put in; an input shown rounded says so where it is
    put in (``⟨1, 0, 1⟩ / ≈ 1.41421356237310``). Empty for a skipped step."""
    return "" if step.skipped is not None else written(step, latex)[1]


def written(step, latex: bool = False) -> tuple[str, str]:
    """The formula of a step (not skipped) and :func:`inputs`: its fill with the numbers of its
    arguments put in by place, an input shown rounded with ``≈`` before it (one loop over the
    arguments, for the shape's key and the numbers: a derivation of 10,000 lights fills 70,000
    steps)."""
    key = [step.key, step.form]
    numbers = []
    mark = r"\approx " if latex else "≈ "
    for arg in step.args:
        key.append(arg.name)
        value = arg.value
        number = value.latex if latex else value.text
        numbers.append(mark + number if value.rounded else number)
    found = SHAPES[latex].get(tuple(key))
    if found is None or found[1] is UNMADE:
        found = shape(step, latex)
    return found[0], "" if found[1] is None else found[1].format(*numbers)
