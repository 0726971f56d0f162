"""The text printer's methods for the pictures' records: a pixel's explanation.

``render --explain ROW,COL`` prints a :class:`~phongcalc.pictures.explain.PixelExplanation`: a
header (the pixel, what it shows, its shading), the derivation of each point it is derived at
(the text printer's own), and for Gouraud shading the interpolation. The numbers of the header
and of the interpolation are written as their shortest round trip (:func:`round_trip`), so that
w₁·I₁ + w₂·I₂ + w₃·I₃ of the numbers shown gives the colour shown to within the last digit.
"""

from __future__ import annotations

from phongcalc.printers.numbers import join, round_trip

MODES = {
    "sphere": "the sphere's own normal at the point the pixel sees",
    "phong": "Phong shading: the point and the normal interpolated with the pixel's weights, "
             "the normal renormalized (step 1), the full model there",
    "flat": "flat shading: the face normal (p₁ − p₀) × (p₂ − p₀), turned to the side of the "
            "vertex normals' sum, lit at the face's centroid; one colour for the whole face",
    "gouraud": "Gouraud shading: the full model at each of the triangle's vertices, their "
               "unclamped colours interpolated with the pixel's weights, then clamped",
}


def exact_floats(xs, kind: str) -> str:
    """Floats as their shortest round trip, in ⟨…⟩ (a vector) or […] (a colour, weights)."""
    return join([round_trip(x) for x in xs], kind)


class PicturesText:
    """``TextPrinter``'s methods for the pictures' records."""

    def _print_PixelExplanation(self, out):
        from rich.console import Group
        from rich.text import Text

        parts = [Text(f"Pixel (row {out.row}, col {out.col}) of {out.subject}", style="bold")]
        parts.append(Text(MODES[out.shading] + ".", style="cyan"))
        if out.triangle is not None:
            parts.append(Text(f"It sees triangle {out.triangle + 1} of the mesh, barycentric "
                              f"weights w = {exact_floats(out.weights, 'colour')}."))
        point = "interpolated point" if out.shading == "gouraud" else "point"
        parts.append(Text(f"The {point} P = {exact_floats(out.P, 'vector')}, "
                          f"normal N = {exact_floats(out.N, 'vector')}."))
        for label, derivation in out.parts:
            parts.append(Text(""))
            parts.append(Text(f"At {label}:", style="bold"))
            parts.append(self.renderable(derivation))
        if out.interpolation is not None:
            parts.extend(self.interpolation(out.interpolation))
        return Group(*parts)

    def interpolation(self, it) -> list:
        from rich.text import Text

        lines = [Text(""), Text("Interpolated at the pixel:", style="bold")]
        terms = " + ".join(f"w{k + 1}·I{k + 1}" for k in range(3))
        for k, (w, c) in enumerate(zip(it.weights, it.colours, strict=True)):
            lines.append(Text(f"    w{k + 1} = {round_trip(w)},  I{k + 1} = "
                              f"{exact_floats(c, 'colour')} (vertex {k + 1}'s I unclamped)"))
        lines.append(Text(f"    I unclamped = {terms} = {exact_floats(it.I_unclamped, 'colour')}"))
        lines.append(Text(f"    I = clamp(I unclamped, 0, 1) = {exact_floats(it.I, 'colour')}",
                          style="bold"))
        return lines
