"""``phongcalc eval``: one point given entirely as flags, solved as ``solve`` solves a file."""

from __future__ import annotations

from typing import Annotated

import typer

from phongcalc.cli.base import app, fail
from phongcalc.cli.solve import Format, FormatOption, PrecisionOption, check_precision, emit
from phongcalc.cli.solve import solve_problem as solve_point
from phongcalc.errors import PhongError


def option(flag: str, help: str, metavar: str = "R,G,B"):
    return typer.Option(flag, help=help, metavar=metavar)


@app.command("eval")
def eval_(
    I_a: Annotated[str, option("--I-a", "Ambient light I_a: r,g,b or one number for grey.")],
    k_a: Annotated[str, option("--k-a", "Ambient coefficient k_a: r,g,b or one number.")],
    k_d: Annotated[str, option("--k-d", "Diffuse coefficient k_d: r,g,b or one number.")],
    k_s: Annotated[str, option("--k-s", "Specular coefficient k_s: r,g,b or one number.")],
    n: Annotated[str, option("--n", "Shininess exponent n ≥ 0.", "N")],
    N: Annotated[str, option("--N", "Surface normal x,y,z (any nonzero length).", "X,Y,Z")],
    V: Annotated[str | None, option("--V", "Direction toward the eye x,y,z.", "X,Y,Z")] = None,
    P: Annotated[
        str | None, option("--P", "Surface point x,y,z (with --eye, position=).", "X,Y,Z")
    ] = None,
    eye: Annotated[
        str | None, option("--eye", "Eye position x,y,z (V = eye − P).", "X,Y,Z")
    ] = None,
    light: Annotated[
        list[str] | None,
        option(
            "--light",
            'A light, repeatable: "I_L=r,g,b L=x,y,z" or "I_L=… position=x,y,z"; '
            "also attenuation=a,b,c, spot_direction=…, spot_cutoff=…, spot_exponent=…, "
            "in_shadow=true.",
            "LIGHT",
        ),
    ] = None,
    model: Annotated[str, option("--model", "phong or blinn-phong.", "MODEL")] = "phong",
    gate_specular: Annotated[
        bool,
        typer.Option(
            "--gate-specular/--no-gate-specular", help="No specular where N̂·L̂ ≤ 0."
        ),
    ] = True,
    title: Annotated[str | None, option("--title", "A title for the output.", "TEXT")] = None,
    format: FormatOption = Format.text,
    precision: PrecisionOption = "exact",
) -> None:
    """Solve one point given entirely as flags (the same keys as a problem file).

    Examples:

    \b
      phongcalc eval --I-a 0.2 --k-a 1 --k-d 0.6 --k-s 0.4 --n 10 --N 0,0,1 --V 0,0,1 \\
          --light "I_L=1 L=0,1,1"
      phongcalc eval --I-a 0 --k-a 0 --k-d 1 --k-s 0 --n 1 --N 0,1,0 --P 0,0,0 --eye 0,2,2 \\
          --light "I_L=1,0.5,0 position=1,3,0" -f json
    """
    from phongcalc.input.flags import problem_from_flags

    check_precision(precision)
    flags = dict(
        I_a=I_a,
        k_a=k_a,
        k_d=k_d,
        k_s=k_s,
        n=n,
        N=N,
        V=V,
        P=P,
        eye=eye,
        lights=light,
        model=model,
        gate_specular=gate_specular,
        title=title,
    )
    if precision == "all":  # one table of every precision (cli/bench.py)
        from phongcalc.cli.bench import show_all_precisions

        try:
            return show_all_precisions([problem_from_flags(flags)], format.value)
        except PhongError as exc:
            raise fail(exc) from None
    try:
        outcome = solve_point(problem_from_flags(flags), precision)
    except PhongError as exc:
        raise fail(exc) from None
    emit([outcome], format)
