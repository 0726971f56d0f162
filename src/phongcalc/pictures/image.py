"""Pictures of a sphere problem: the camera, each pixel's geometry, the shaded image, a preview.

Pixels are numbered as images are: row 0 at the top, column 0 at the left; a pixel's centre is
at ``(col + 0.5, row + 0.5)``. Its screen coordinates, both in [−1, 1],

    x = (col + 0.5)/size·2 − 1   (left to right),    y = 1 − (row + 0.5)/size·2   (bottom to top),

are mapped into the scene by the camera (:class:`Camera`):

- **orthographic** (``[geometry] V``): the view runs along −V̂; the image is the square
  [−r, r]² around the centre (wider where ``[[occluders]]`` must fit in: :func:`camera_for`),
  so the pixel looks at C + r·x·right + r·y·up and sees the sphere
  point P = C + r·x·right + r·y·up + √(r² − r²x² − r²y²)·V̂; V is the same at every pixel.
- **perspective** (``[geometry] eye``): a pinhole at the eye E looks at the centre C; the field of
  view is the cone that just holds the sphere (half-angle α, sin α = r/‖C − E‖), so the
  silhouette touches the image's edges. The pixel's ray leaves E along
  forward + tan α·(x·right + y·up) and meets the sphere first at P; V = E − P.

right = forward × ŷ and up = right × forward, with forward = −V̂ or normalize(C − E); looking
straight along ±y, −ẑ takes ŷ's place. With V = ⟨0, 0, 1⟩ (or the eye on the +z axis), right is +x
and up is +y, as in view coordinates. N = P − C; L = light position − P (or the light's L).
Every pixel inside the silhouette is shaded by the batch path
(:func:`phongcalc.model.batch.shade_image`). ``[[occluders]]`` are drawn too (each pixel sees the
nearest sphere) and cast shadows through ``lit_masks``
(:func:`phongcalc.model.samples.shadow_masks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.model.samples import (
    float_direction,
    light_arrays,
    ray_sphere,
    shade_batch,
    shade_colours,
    shadow_masks,
)
from phongcalc.printers.numbers import fixed
from phongcalc.problem import Problem, Sphere


@dataclass(frozen=True)
class Camera:
    """Where the pixels look: an orthographic view along −V̂ or a pinhole at the eye."""

    center: np.ndarray  # the sphere's centre C
    radius: float
    forward: np.ndarray  # unit, into the scene
    right: np.ndarray
    up: np.ndarray
    eye: np.ndarray | None = None  # None: orthographic
    tan_half: float = 0.0  # tan α of the perspective view's half-angle
    eye_offset: np.ndarray | None = None  # E − C, rounded once from the exact decimals
    frame: float | None = None  # the orthographic image's half-width, if not the radius

    @property
    def half_width(self) -> float:
        """Half the orthographic image's side: r, or more where occluders must fit in."""
        return self.radius if self.frame is None else self.frame

    @property
    def perspective(self) -> bool:
        return self.eye is not None

    def view(self, P: np.ndarray) -> np.ndarray:
        """V (toward the eye) at points P (k, 3): E − P, or −forward at every point."""
        return self.eye - P if self.perspective else np.broadcast_to(-self.forward, P.shape)


def camera_for(problem: Problem, sphere: Sphere | None = None, occluders: bool = True) -> Camera:
    """The camera of a sphere problem (see the module docstring for the mapping).

    With ``[[occluders]]`` (and ``occluders`` True) the frame widens, about the same centre, to
    hold every occluder too: the square's half-width (orthographic) or the field of view
    (perspective) is the least that holds every sphere.
    """
    sphere = sphere or problem.sphere
    C = np.array([float(x) for x in sphere.center])
    r = float(sphere.radius)
    if problem.eye is None:
        V = float_direction(problem.V)
        forward = -V / np.linalg.norm(V)
        eye, tan_half = None, 0.0
    else:
        eye = np.array([float(x) for x in problem.eye])
        # E − C from the exact decimals: a sphere of radius 1e-8 at 1e8 is smaller than the
        # rounding of E and C themselves.
        eye_offset = np.array([float(e - c) for e, c in zip(problem.eye, sphere.center,
                                                              strict=True)])
        D = float(np.linalg.norm(eye_offset))
        forward = -eye_offset / D
        tan_half = r / math.sqrt(max(D * D - r * r, 1e-300))
    world_up = np.array([0.0, 1.0, 0.0])
    if abs(forward[1]) > 1 - 1e-12:
        world_up = np.array([0.0, 0.0, -1.0])
    right = np.cross(forward, world_up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    frame = None
    if occluders and problem.occluders and sphere is problem.sphere:
        balls = [(np.array([float(x) for x in o.center]), float(o.radius))
                 for o in problem.occluders]
        if eye is None:
            reach = [math.hypot(float((c - C) @ right), float((c - C) @ up)) + rho
                     for c, rho in balls]
            frame = max([r, *reach])
        else:
            half = math.atan(tan_half)
            for c, rho in balls:
                to = c - eye
                dist = float(np.linalg.norm(to))
                off = math.acos(max(-1.0, min(1.0, float(to @ forward) / dist)))
                half = max(half, off + math.asin(min(1.0, rho / dist)))
            tan_half = math.tan(min(half, math.radians(80)))  # no wider than 160°
    return Camera(C, r, forward, right, up, eye, tan_half,
                  eye_offset if problem.eye is not None else None, frame)


def screen_coordinates(size: int) -> tuple[np.ndarray, np.ndarray]:
    """x (size, size) from left to right and y from bottom to top, pixel centres in (−1, 1).

    >>> x, y = screen_coordinates(3)
    >>> x[0].tolist(), y[:, 0].tolist()
    ([-0.6666666666666667, 0.0, 0.6666666666666667], [0.6666666666666667, 0.0, -0.6666666666666667])
    """
    centres = (np.arange(size) + 0.5) / size * 2 - 1
    y = 0.0 - centres[:, None]  # 0 − c, not −c: no negative zero on the middle row
    return np.broadcast_to(centres, (size, size)), np.broadcast_to(y, (size, size))


def sphere_points(camera: Camera, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """mask (size, size) of the pixels that see the sphere, the points P (k, 3) they see and
    P − C, computed relative to the centre (not as P − C: for a sphere of radius 1e-8 at 1e8
    that difference is rounding alone)."""
    x, y = screen_coordinates(size)
    C, r = camera.center, camera.radius
    if not camera.perspective:
        # The pixel's line of sight C + r·x·right + r·y·up − t·V̂ meets the sphere where
        # t = √(r² − (r·x)² − (r·y)²) on the side facing the eye.
        # x depends on the column only and y on the row only: square each once.
        uc, vr = r * x[0], r * y[:, 0]
        h2 = (r * r - uc * uc)[None, :] - (vr * vr)[:, None]
        mask = h2 > 0
        u = np.broadcast_to(uc, mask.shape)[mask]  # boolean gathers, in row-major order
        v = np.broadcast_to(vr[:, None], mask.shape)[mask]
        h = np.sqrt(h2[mask])
        towards_eye = -camera.forward
        offset = np.empty((u.size, 3))
        for c in range(3):
            offset[:, c] = u * camera.right[c] + v * camera.up[c] + h * towards_eye[c]
        return mask, C + offset, offset
    # The ray E + t·d̂ meets |X − C| = r where t² + 2t·(d̂·(E − C)) + |E − C|² − r² = 0.
    d = [
        camera.forward[c] + camera.tan_half * (x * camera.right[c] + y * camera.up[c])
        for c in range(3)
    ]
    length = np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
    EC = camera.eye_offset
    b = (d[0] * EC[0] + d[1] * EC[1] + d[2] * EC[2]) / length
    c = float(EC @ EC) - r * r
    disc = b * b - c
    mask = disc > 0
    # The nearer root, written as c/q to avoid cancellation (q = −b + √disc > 0).
    t = c / (-b[mask] + np.sqrt(disc[mask])) / length[mask]
    P, offset = np.empty((t.size, 3)), np.empty((t.size, 3))
    for k in range(3):
        P[:, k] = camera.eye[k] + t * d[k][mask]
        offset[:, k] = EC[k] + t * d[k][mask]
    return mask, P, offset


MEMORY_BOUND = 3 << 30  # bytes an image's arrays may take at their peak (docs/numerics.md)
BYTES_PER_PIXEL = {"render": 128, "solve": 320}  # peaks measured at 512² and 1024², rounded up
BYTES_PER_EXTRA = 48  # each further light or occluder: its L, distance, mask or ray hits


def check_memory(problem: Problem | None, size: int, what: str = "render", place: str = "") -> None:
    """Refuse up front an image whose arrays would pass :data:`MEMORY_BOUND`, saying how much
    it would need and the largest size that fits (``what``: "render" for a picture, "solve"
    for the pixel records of ``phongcalc solve`` and bench's whole-array runs)."""
    extra = 0
    if problem is not None:
        extra = max(0, len(problem.lights) - 1) + len(problem.occluders)
    per_pixel = BYTES_PER_PIXEL[what] + BYTES_PER_EXTRA * extra
    need = size * size * per_pixel
    if need > MEMORY_BOUND:
        fits = math.isqrt(MEMORY_BOUND // per_pixel)
        raise PhongError(
            f"{place or 'size ' + str(size)} needs about {fixed(need / 2**30, 1)} GiB "
            f"({size}² pixels × {per_pixel} bytes), more than phongcalc's bound of "
            f"{MEMORY_BOUND >> 30} GiB; choose a size of at most {fits}."
        )


def sphere_geometry(problem: Problem, size: int):
    """Each visible pixel's geometry: ``(mask, P, N, V, Ls, distances)``.

    ``mask`` (size, size) is True where the pixel sees the sphere (row 0 at the top, column 0 at
    the left; the mapping is in the module docstring), or an occluder where the file has some.
    For the k pixels inside, in row-major order, ``P``, ``N = P − C`` (C the centre of the
    sphere seen), ``V`` (toward the eye) and each light's ``L`` (toward the light)
    are float64 arrays of shape (k, 3); ``distances[i]`` (k,) is light i's distance where it
    declares attenuation, else None. Used by :func:`render_sphere` and by the browser
    cross-check.

    >>> from phongcalc.input.toml import load_problem
    >>> problem = load_problem("problems/s04-sphere-brightest.toml")
    >>> mask, P, N, V, Ls, d = sphere_geometry(problem, 5)
    >>> mask.astype(int).tolist()
    [[0, 1, 1, 1, 0], [1, 1, 1, 1, 1], [1, 1, 1, 1, 1], [1, 1, 1, 1, 1], [0, 1, 1, 1, 0]]
    >>> centre = int(np.flatnonzero(mask.ravel() == 1).tolist().index(2 * 5 + 2))
    >>> P[centre].tolist(), N[centre].tolist(), V[centre].tolist()
    ([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0])
    """
    camera = camera_for(problem)
    if problem.occluders:
        mask, P, N = scene_points(camera, size, problem.occluders)
    else:
        mask, P, N = sphere_points(camera, size)  # N = P − C, relative to the centre
    V = camera.view(P)
    Ls, distances = light_arrays(problem, P)
    return mask, P, N, V, Ls, distances


def pixel_rays(camera: Camera, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Each pixel's ray (origins and unit directions, (size², 3), row-major), as in the docstring.

    An orthographic ray starts on the plane through the centre, across the view; the caller
    moves it toward the eye until no sphere of the scene lies behind it.
    """
    x, y = (a.reshape(-1, 1) for a in screen_coordinates(size))
    if camera.perspective:
        d = camera.forward + camera.tan_half * (x * camera.right + y * camera.up)
        d = d / np.linalg.norm(d, axis=-1, keepdims=True)
        return np.broadcast_to(camera.eye, d.shape), d
    r = camera.half_width
    O = camera.center + r * (x * camera.right + y * camera.up)
    return O, np.broadcast_to(camera.forward, O.shape)


def scene_points(camera: Camera, size: int, occluders) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sphere and its occluders: each pixel sees the nearest of them (mask, P, N = P − C)."""
    O, d = pixel_rays(camera, size)
    spheres = [(camera.center, camera.radius)] + [
        (np.array([float(x) for x in o.center]), float(o.radius)) for o in occluders
    ]
    if not camera.perspective:
        # Start every orthographic ray in front of every sphere.
        back = max(float((c - camera.center) @ -camera.forward) + r for c, r in spheres) + 1
        O = O - back * camera.forward
    hits = np.stack([ray_sphere(O, d, c, r) for c, r in spheres])
    which = np.argmin(hits, axis=0)
    t = hits[which, np.arange(len(which))]
    inside = np.isfinite(t)
    P = O[inside] + t[inside, None] * d[inside]
    centres = np.stack([c for c, _ in spheres])
    return inside.reshape(size, size), P, P - centres[which[inside]]


def shade_sphere(problem: Problem, size: int, precision: str = "float32"):
    """``(mask, P, shading)``: the batch path's Shading of every visible pixel."""
    check_memory(problem, size, "solve", f'{problem.path}: [sphere] "size" = {size}')
    mask, P, N, V, Ls, distances = sphere_geometry(problem, size)
    lit = shadow_masks(problem, P, Ls)
    return mask, P, shade_batch(problem, precision, N, V, Ls, distances, lit)


def render_sphere(problem: Problem, size: int, precision="float32", background=(0, 0, 0)):
    """The shaded sphere as an rgb float array (size, size, 3), colours clamped to [0, 1].

    >>> from phongcalc.input.toml import load_problem
    >>> rgb = render_sphere(load_problem("problems/s04-sphere-brightest.toml"), 5, "float64")
    >>> rgb[2, 2].tolist(), rgb[0, 0].tolist()  # lecture Q4: [1.22, 1.22, 0] shown as [1, 1, 0]
    ([1.0, 1.0, 0.0], [0.0, 0.0, 0.0])
    """
    check_memory(problem, size, "render")
    mask, P, N, V, Ls, distances = sphere_geometry(problem, size)
    lit = shadow_masks(problem, P, Ls)
    colours = shade_colours(problem, precision, N, V, Ls, distances, lit)
    return compose(mask, np.asarray(colours, dtype=np.float64), background)


def colours_at(problem: Problem, precision: str, P, N, V, unclamped: bool = False):
    """The batch path's colour (k, 3) at points P with normals N and V toward the eye, each
    light's L, distance and shadow there: ``I``, or ``I_unclamped`` (float64 arrays)."""
    from phongcalc.model.batch import shade_image
    from phongcalc.model.samples import batch_precision

    Ls, distances = light_arrays(problem, P)
    lit = shadow_masks(problem, P, Ls)

    def one(a):  # a broadcast vector goes in as one vector: no array of copies
        broadcast = a is not None and a.ndim == 2 and len(a) and a.strides[0] == 0
        return a[0] if broadcast else a

    return np.asarray(
        shade_image(problem, batch_precision(precision), N, one(V), [one(L) for L in Ls],
                    distances, lit, unclamped=unclamped),
        dtype=np.float64,
    )


def compose(mask: np.ndarray, colours: np.ndarray, background=(0, 0, 0)) -> np.ndarray:
    """An image: ``colours`` (k, 3) at the mask's pixels, the background elsewhere."""
    rgb = np.empty(mask.shape + (3,), dtype=np.float64)
    rgb[...] = np.asarray(background, dtype=np.float64)
    rgb[mask] = colours
    return rgb


def write_png(rgb: np.ndarray, path) -> None:
    """Write an rgb float image in [0, 1] as an 8-bit PNG (matplotlib's imsave), each channel
    rounded to the nearest of the 256 levels, as the hex colour of ``solve`` and the terminal
    preview round it (imsave itself truncates a float image: 0.6117 · 255 = 155.99 → 155)."""
    from matplotlib.image import imsave

    try:
        imsave(str(path), levels(rgb), format="png")
    except OSError as exc:
        raise PhongError(f"{path}: cannot be written ({exc.strerror}); check the folder.") from None


def levels(rgb: np.ndarray) -> np.ndarray:
    """An rgb float image as 8-bit levels, each channel rounded to the nearest."""
    return np.rint(np.clip(rgb, 0, 1) * 255).astype(np.uint8)


PREVIEW_COLUMNS = 256


def preview(rgb: np.ndarray):
    """A true-colour terminal preview: one character per pixel column and two pixel rows.

    The upper half block ▀ takes the upper pixel as its colour and the lower as its background.
    An image wider than :data:`PREVIEW_COLUMNS` is shown every k-th pixel (a terminal has no
    more columns, and 2000² cells took 40 s to build).
    """
    from rich.text import Text

    step = -(-rgb.shape[1] // PREVIEW_COLUMNS)
    if step > 1:
        rgb = rgb[::step, ::step]

    rows = rgb.shape[0] + rgb.shape[0] % 2
    padded = np.zeros((rows,) + rgb.shape[1:])
    padded[: rgb.shape[0]] = rgb
    ints = np.rint(np.clip(padded, 0, 1) * 255).astype(int)
    text = Text()
    for r in range(0, rows, 2):
        for top, bottom in zip(ints[r], ints[r + 1], strict=True):
            upper, lower = ",".join(map(str, top)), ",".join(map(str, bottom))
            text.append("▀", style=f"rgb({upper}) on rgb({lower})")
        if r + 2 < rows:
            text.append("\n")
    return text


RAMP = " .:-=+*#%@"  # dark to bright, for terminals without colour (NO_COLOR, TERM=dumb)


def preview_ramp(rgb: np.ndarray) -> str:
    """A colourless terminal preview: one character per pixel column and two pixel rows.

    Each character is the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (ITU-R BT.709) of the
    mean of its two pixels, clamped to [0, 1], on the ramp :data:`RAMP`.

    >>> preview_ramp(np.array([[[0, 0, 0], [1, 1, 1]], [[0, 0, 0], [1, 1, 1]]]))
    ' @'
    """
    rows = rgb.shape[0] + rgb.shape[0] % 2
    padded = np.zeros((rows,) + rgb.shape[1:])
    padded[: rgb.shape[0]] = np.clip(rgb, 0, 1)
    pairs = (padded[0::2] + padded[1::2]) / 2
    Y = pairs @ np.array([0.2126, 0.7152, 0.0722])
    index = np.clip(np.rint(Y * (len(RAMP) - 1)).astype(int), 0, len(RAMP) - 1)
    return "\n".join("".join(RAMP[k] for k in row) for row in index)
