"""Plain scene data: what a problem file says, with every number an exact fraction.

Conventions, stated once: geometry is in view coordinates; ``L`` points from the surface point
toward the light, ``V`` from the surface point toward the eye, ``N`` away from the surface. None
of them needs unit length. Colours are ``(r, g, b)`` triples.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

Vec = tuple[Fraction, Fraction, Fraction]
Color = tuple[Fraction, Fraction, Fraction]

MODELS = ("phong", "blinn-phong")


@dataclass(frozen=True)
class Light:
    """One light: a colour ``I_L`` and either a direction ``L`` or a ``position``.

    ``attenuation = (a, b, c)`` scales a point light by 1/(a + b·d + c·d²) (OpenGL). A
    spotlight (``spot_direction`` from the light into the scene, ``spot_cutoff`` in degrees,
    ``spot_exponent``)
    scales it by max(0, −L̂·D̂)^exponent inside the cone and by 0 outside (OpenGL 1.x, §2.14.1).
    ``in_shadow`` leaves only the ambient term for this light (the Ray Tracer Challenge).
    """

    I_L: Color
    L: Vec | None = None
    position: Vec | None = None
    attenuation: tuple[Fraction, Fraction, Fraction] | None = None
    spot_direction: Vec | None = None
    spot_cutoff: Fraction | None = None
    spot_exponent: Fraction = Fraction(0)
    in_shadow: bool = False

    @property
    def is_point(self) -> bool:
        return self.position is not None


@dataclass(frozen=True)
class Expected:
    """The source's own answer, to replay against (``[expected]``)."""

    I: Color | None = None
    I_unclamped: Color | None = None
    tolerance: Fraction = Fraction(1, 200)
    values: dict[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class Sweep:
    """The point moves from ``start`` to ``stop`` in ``steps`` samples (both ends included)."""

    start: Vec
    stop: Vec
    steps: int = 201


@dataclass(frozen=True)
class Sphere:
    """A sphere of ``radius`` around ``center``; ``size`` pixels a side when solved."""

    center: Vec
    radius: Fraction
    size: int = 201


@dataclass(frozen=True)
class Occluder:
    """A sphere that casts shadows (and is drawn) in a sphere or sweep scene."""

    center: Vec
    radius: Fraction


Matrix = tuple[tuple[Fraction, ...], ...]  # 4×4 or 3×3, row-major, acting on column vectors


@dataclass(frozen=True)
class Transform:
    """``[transform]``: the geometry as given (object space, lights in world space) and the
    matrices that took it to eye space, where :class:`Problem`'s vectors are.

    ``model_view`` is M = V·M_model; ``normal_matrix`` is (M₃ₓ₃⁻¹)ᵀ. ``P`` and ``N`` are the
    object-space point and normal, ``lights`` the world-space lights (as the file gives them).
    """

    model: Matrix
    view: Matrix
    model_view: Matrix
    normal_matrix: Matrix
    P: Vec
    N: Vec
    lights: tuple[Light, ...] = ()
    look_at: tuple[Vec, Vec, Vec] | None = None  # (eye, target, up) the view was made from


SHADINGS = ("all", "flat", "gouraud", "phong")


@dataclass(frozen=True)
class Triangle:
    """``[triangle]``: three vertices, their normals (any length) and the barycentric weights
    ``at`` of the point asked (summing to 1); ``shading`` is one of :data:`SHADINGS`."""

    positions: tuple[Vec, Vec, Vec]
    normals: tuple[Vec, Vec, Vec]
    at: tuple[Fraction, Fraction, Fraction]
    shading: str = "all"

    @property
    def modes(self) -> tuple[str, ...]:
        """The shading modes asked, in the order they are derived."""
        return ("flat", "gouraud", "phong") if self.shading == "all" else (self.shading,)


@dataclass(frozen=True)
class Problem:
    """One lighting question: material, lights and the geometry of one surface point.

    ``V`` is resolved by :func:`phongcalc.input.toml.load_problem` (``V = eye − P``), so it is
    always
    set here; a point light keeps ``L = None`` and :meth:`light_vector` gives ``position − P``.
    """

    title: str
    I_a: Color
    k_a: Color
    k_d: Color
    k_s: Color
    n: Fraction
    N: Vec
    V: Vec
    lights: tuple[Light, ...] = ()
    P: Vec | None = None
    eye: Vec | None = None
    source: str | None = None
    reading: str | None = None
    model: str = "phong"
    gate_specular: bool = True
    expected: Expected | None = None
    path: str = "<flags>"
    warnings: tuple[str, ...] = ()
    sweep: Sweep | None = None  # [sweep]: the point moves along a line
    sphere: Sphere | None = None  # [sphere]: a picture of a whole sphere
    occluders: tuple[Occluder, ...] = ()  # [[occluders]]: spheres that cast shadows in a picture
    transform: Transform | None = None  # [transform]: the vectors above are in eye space
    triangle: Triangle | None = None  # [triangle]: the point is Phong shading's, at the weights

    @property
    def is_point(self) -> bool:
        """A question about one point (no sweep, no sphere; a triangle's point is its Phong
        shading's, at the weights asked)."""
        return self.sweep is None and self.sphere is None

    def light_vector(self, light: Light) -> Vec:
        """L for ``light``: its direction, or ``position − P`` for a point light."""
        if light.L is not None:
            return light.L
        assert light.position is not None and self.P is not None
        return sub(light.position, self.P)


# A point problem made from a picture's (a sweep's sample, a sphere's pixel): replace(p, **POINT).
POINT = {"sweep": None, "sphere": None, "occluders": (), "triangle": None}


def sub(a: Vec, b: Vec) -> Vec:
    """a − b, componentwise and exact."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a: Vec, b: Vec) -> Fraction:
    """a·b, exact: for Fractions in integers, over one common denominator (the Fraction that
    five Fraction operations give, in a fifth of the time: a derivation asks it of every
    light's ‖L‖)."""
    try:
        (x, y, z), (u, v, w) = a, b
        n0, d0 = x._numerator * u._numerator, x._denominator * u._denominator
        n1, d1 = y._numerator * v._numerator, y._denominator * v._denominator
        n2, d2 = z._numerator * w._numerator, z._denominator * w._denominator
    except AttributeError:  # ints or floats, in a Problem made by hand
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    return Fraction((n0 * d1 + n1 * d0) * d2 + n2 * d0 * d1, d0 * d1 * d2)


def cross(a: Vec, b: Vec) -> Vec:
    """a × b, exact."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
