"""The eye-space steps of a problem with ``[transform]``: the way from object space to eye space.

    M = V·M_model,  P_eye = M·P,  (M₃ₓ₃⁻¹)ᵀ,  N_eye = (M₃ₓ₃⁻¹)ᵀ·N,  L_eye = V·position (V₃ₓ₃·L),
    V = −P_eye

The matrices are shown exactly (their entries are the file's fractions); the vectors as the
shading computed them: exact in exact arithmetic, and in a float precision its own numbers
(:func:`phongcalc.model.transform.eye_geometry` over its scalars, the vectors the engine then
lights) with their error against the exact ones. :func:`transform_steps` adds the steps before
the Phong derivation's first step, and
:func:`aside_steps` after its last: where M₃ₓ₃ is no similarity (it scales non-uniformly), the
normal M₃ₓ₃·N (the mistake of carrying normals by M itself) and the colour it would give.
"""

from __future__ import annotations

from dataclasses import replace

from phongcalc.explain.values import Arg, Formatter, Value
from phongcalc.model import transform as tf
from phongcalc.printers.numbers import fraction_text, latex_number


def matrix_value(fmt, M) -> Value:
    """A matrix as a value: its rows as [a, b, c, d], exact (its entries are fractions)."""
    rows = [fmt.given(tuple(row), "colour") for row in M]
    text = "[" + ", ".join(r.text for r in rows) + "]"
    cells = [" & ".join(latex_number(fraction_text(x)) for x in row) for row in M]
    latex = r"\begin{pmatrix} " + r" \\ ".join(cells) + r" \end{pmatrix}"
    exact = text if fmt.ar.exact else None
    return Value(
        tuple(r.decimal for r in rows), text, latex, exact, latex if exact else None,
        kind="matrix", exact_code=tuple(r.exact_code for r in rows),
        rounded=any(r.rounded for r in rows), beside="= " + text if exact else None,
        beside_latex="= " + latex if exact else None,
    )


def computed(shading):
    """The eye-space vectors as the shading computed them, each beside its exact value: a
    function (name, exact vector[, light]) → Value. Exact arithmetic shows the exact value; a
    float precision its own (:func:`phongcalc.model.transform.eye_geometry` in its scalars),
    with its error against the exact one."""
    ar, fmt = shading.arith, Formatter(shading, None)
    if ar.exact:
        return lambda name, exact, i=None: fmt.given(exact, "vector")
    g = tf.eye_geometry(shading.problem.transform, ar.scalar)

    def value(name, exact, i=None):
        x = g[name] if i is None else g[name][i]
        return fmt.value(ar.color_of(x), "vector", exact)  # its error against the exact one

    return value


def transform_steps(b, shading) -> None:
    """The steps from the file's object-space geometry to the eye space the model is lit in."""
    p, fmt = shading.problem, b.fmt
    t = p.transform
    eye = computed(shading)
    M, view = t.model_view, t.view
    rigid = tf.is_rigid(view)
    notes = [
        "The view is rigid (V₃ₓ₃ᵀV₃ₓ₃ = I): it keeps lengths and angles, so the colour in eye "
        "space equals the colour lit in world space."
        if rigid else
        "The view is not rigid (V₃ₓ₃ᵀV₃ₓ₃ ≠ I): it changes angles, so lighting in eye space "
        "differs in general from lighting in world space."
    ]
    if t.look_at is not None:
        notes.insert(0, "V is gluLookAt's: rows ŝ, û, −f̂ with f̂ = (target − eye)/‖target − eye‖, "
                        "ŝ = f̂ × up normalized, û = ŝ × f̂.")
    b.add("model_view", "The model-view matrix", matrix_value(fmt, M), "matrix",
          args=(Arg("view", "V", matrix_value(fmt, view)),
                Arg("model", "M_model", matrix_value(fmt, t.model))), notes=notes)
    b.add("P_eye", "The point in eye space", eye("P", p.P), "vector",
          args=(Arg("model_view", "M", b.value("model_view")),
                Arg("P", "P", fmt.given(t.P, "vector"))))
    A = tf.upper3(M)
    det = tf.det3(A)
    similar = tf.is_similarity(M)
    b.add("normal_matrix", "The normal matrix", matrix_value(fmt, t.normal_matrix), "matrix",
          args=(Arg("M3", "M₃ₓ₃", matrix_value(fmt, A)), Arg("det", "det M₃ₓ₃",
                                                             fmt.given(det, "scalar"))),
          notes=["M₃ₓ₃ keeps angles (a rotation, a mirror or a uniform scale): its inverse "
                 "transpose points normals as M₃ₓ₃ itself would." if similar else
                 "M₃ₓ₃ scales non-uniformly: M₃ₓ₃·N would no longer be perpendicular to the "
                 "surface, so normals take the inverse transpose."]
          + (["det M₃ₓ₃ < 0: M mirrors, and the inverse transpose keeps N on the outside."]
             if det < 0 else []))
    b.add("N_eye", "The normal in eye space", eye("N", p.N), "vector",
          args=(Arg("normal_matrix", "(M₃ₓ₃⁻¹)ᵀ", b.value("normal_matrix")),
                Arg("N", "N", fmt.given(t.N, "vector"))))
    for i, (world, light) in enumerate(zip(t.lights, p.lights, strict=True)):
        tag = f" (light {i + 1})" if len(p.lights) > 1 else ""
        if light.position is not None:
            b.add("L_eye", "The light's position in eye space" + tag,
                  eye("positions", light.position, i), "vector", light=i, form=("position",),
                  args=(Arg("view", "V", matrix_value(fmt, view)),
                        Arg("position", "position", fmt.given(world.position, "vector"))))
        else:
            b.add("L_eye", "The light's direction in eye space" + tag,
                  eye("L", light.L, i), "vector", light=i, form=("direction",),
                  args=(Arg("view", "V₃ₓ₃", matrix_value(fmt, tf.upper3(view))),
                        Arg("L", "L", fmt.given(world.L, "vector"))))
    b.add("V_eye", "The direction toward the eye (at the origin)", eye("V", p.V),
          "vector", args=(Arg("P_eye", "P", b.value("P_eye")),))


def aside_steps(b, shading) -> None:
    """Where M₃ₓ₃ scales non-uniformly: N carried by M₃ₓ₃ itself, and the colour it gives."""
    from phongcalc.model.engine import shade

    p, fmt = shading.problem, b.fmt
    t = p.transform
    if tf.is_similarity(t.model_view):
        return
    A = tf.upper3(t.model_view)
    wrong = tf.apply_vector(A, t.N)
    b.add("N_by_M", "Beside it: the normal carried by M₃ₓ₃ itself (a mistake)",
          fmt.given(wrong, "vector"), "vector",
          args=(Arg("M3", "M₃ₓ₃", matrix_value(fmt, A)), Arg("N", "N", fmt.given(t.N, "vector"))),
          notes=["M₃ₓ₃·N is not perpendicular to the scaled surface: the normal matrix's "
                 "N_eye is."])
    other = replace(p, N=wrong, transform=None, expected=None)
    precision = "exact" if shading.arith.exact else shading.precision
    aside = shade(other, precision)
    f2 = Formatter(aside, None)
    terms = [Arg("ambient", "I_a·k_a", f2.value(aside.ambient, "colour"))]
    for rec in aside.lights:
        for key in ("diffuse", "specular"):
            if getattr(rec, key) is not None:
                terms.append(Arg(f"{key}_{rec.index + 1}", f"{key} {rec.index + 1}",
                                 f2.value(getattr(rec, key), "colour")))
    b.add("I_by_M", "The colour that normal would give", f2.value(aside.I, "colour"), "colour",
          args=tuple(terms),
          notes=["The same derivation with M₃ₓ₃·N in place of N_eye; compare with I above."])
