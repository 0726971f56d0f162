"""Write the meshes that ship with phongcalc (``render FILE --mesh teapot``): src/phongcalc/meshes/.

    python tools/make_meshes.py      # rewrites teapot.obj and torus.obj; the output is stable

* ``teapot.obj``: the Utah teapot, Martin Newell's 32 bicubic Bézier patches (1975) as Eric
  Haines's Standard Procedural Databases carry them (the rim, body, handle, spout, lid and
  bottom; the same control points as three.js's ``TeapotGeometry``, MIT licence), each patch
  cut into SEGMENTS × SEGMENTS quads of two triangles. Normals are exact: ∂P/∂t × ∂P/∂s of the
  patch, pointing out of the pot (up or down at the lid's and the bottom's cusps, where the
  patch degenerates); triangles that collapse at a cusp are left out. y is up, as three.js has
  it: (x, y, z) of the data becomes (x, z − 1.575, −y).
* ``torus.obj``: a torus around the y axis, R = 1, r = 0.4, 36 × 18 quads, exact normals.

References: M. Newell, the Utah teapot (1975); E. Haines, "A Proposal for Standard Graphics
Environments", IEEE CG&A 7(11), 1987 (SPD); three.js ``examples/jsm/geometries/TeapotGeometry.js``.
"""

from __future__ import annotations

import math
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "src" / "phongcalc" / "meshes"
SEGMENTS = 8

# 32 patches of 16 control-point indices (4 rows of 4), into VERTICES.
PATCHES = """
0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15
3, 16, 17, 18, 7, 19, 20, 21, 11, 22, 23, 24, 15, 25, 26, 27
18, 28, 29, 30, 21, 31, 32, 33, 24, 34, 35, 36, 27, 37, 38, 39
30, 40, 41, 0, 33, 42, 43, 4, 36, 44, 45, 8, 39, 46, 47, 12
12, 13, 14, 15, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59
15, 25, 26, 27, 51, 60, 61, 62, 55, 63, 64, 65, 59, 66, 67, 68
27, 37, 38, 39, 62, 69, 70, 71, 65, 72, 73, 74, 68, 75, 76, 77
39, 46, 47, 12, 71, 78, 79, 48, 74, 80, 81, 52, 77, 82, 83, 56
56, 57, 58, 59, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95
59, 66, 67, 68, 87, 96, 97, 98, 91, 99, 100, 101, 95, 102, 103, 104
68, 75, 76, 77, 98, 105, 106, 107, 101, 108, 109, 110, 104, 111, 112, 113
77, 82, 83, 56, 107, 114, 115, 84, 110, 116, 117, 88, 113, 118, 119, 92
120, 121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135
123, 136, 137, 120, 127, 138, 139, 124, 131, 140, 141, 128, 135, 142, 143, 132
132, 133, 134, 135, 144, 145, 146, 147, 148, 149, 150, 151, 68, 152, 153, 154
135, 142, 143, 132, 147, 155, 156, 144, 151, 157, 158, 148, 154, 159, 160, 68
161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176
164, 177, 178, 161, 168, 179, 180, 165, 172, 181, 182, 169, 176, 183, 184, 173
173, 174, 175, 176, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196
176, 183, 184, 173, 188, 197, 198, 185, 192, 199, 200, 189, 196, 201, 202, 193
203, 203, 203, 203, 204, 205, 206, 207, 208, 208, 208, 208, 209, 210, 211, 212
203, 203, 203, 203, 207, 213, 214, 215, 208, 208, 208, 208, 212, 216, 217, 218
203, 203, 203, 203, 215, 219, 220, 221, 208, 208, 208, 208, 218, 222, 223, 224
203, 203, 203, 203, 221, 225, 226, 204, 208, 208, 208, 208, 224, 227, 228, 209
209, 210, 211, 212, 229, 230, 231, 232, 233, 234, 235, 236, 237, 238, 239, 240
212, 216, 217, 218, 232, 241, 242, 243, 236, 244, 245, 246, 240, 247, 248, 249
218, 222, 223, 224, 243, 250, 251, 252, 246, 253, 254, 255, 249, 256, 257, 258
224, 227, 228, 209, 252, 259, 260, 229, 255, 261, 262, 233, 258, 263, 264, 237
265, 265, 265, 265, 266, 267, 268, 269, 270, 271, 272, 273, 92, 119, 118, 113
265, 265, 265, 265, 269, 274, 275, 276, 273, 277, 278, 279, 113, 112, 111, 104
265, 265, 265, 265, 276, 280, 281, 282, 279, 283, 284, 285, 104, 103, 102, 95
265, 265, 265, 265, 282, 286, 287, 266, 285, 288, 289, 270, 95, 94, 93, 92
"""

# The control points, x y z (z up), Blinn's proportions.
VERTICES = """
1.4 0 2.4  1.4 -0.784 2.4  0.784 -1.4 2.4  0 -1.4 2.4  1.3375 0 2.53125  1.3375 -0.749 2.53125
0.749 -1.3375 2.53125  0 -1.3375 2.53125  1.4375 0 2.53125  1.4375 -0.805 2.53125
0.805 -1.4375 2.53125  0 -1.4375 2.53125  1.5 0 2.4  1.5 -0.84 2.4  0.84 -1.5 2.4  0 -1.5 2.4
-0.784 -1.4 2.4  -1.4 -0.784 2.4  -1.4 0 2.4  -0.749 -1.3375 2.53125  -1.3375 -0.749 2.53125
-1.3375 0 2.53125  -0.805 -1.4375 2.53125  -1.4375 -0.805 2.53125  -1.4375 0 2.53125
-0.84 -1.5 2.4  -1.5 -0.84 2.4  -1.5 0 2.4  -1.4 0.784 2.4  -0.784 1.4 2.4  0 1.4 2.4
-1.3375 0.749 2.53125  -0.749 1.3375 2.53125  0 1.3375 2.53125  -1.4375 0.805 2.53125
-0.805 1.4375 2.53125  0 1.4375 2.53125  -1.5 0.84 2.4  -0.84 1.5 2.4  0 1.5 2.4  0.784 1.4 2.4
1.4 0.784 2.4  0.749 1.3375 2.53125  1.3375 0.749 2.53125  0.805 1.4375 2.53125
1.4375 0.805 2.53125  0.84 1.5 2.4  1.5 0.84 2.4  1.75 0 1.875  1.75 -0.98 1.875  0.98 -1.75 1.875
0 -1.75 1.875  2 0 1.35  2 -1.12 1.35  1.12 -2 1.35  0 -2 1.35  2 0 0.9  2 -1.12 0.9  1.12 -2 0.9
0 -2 0.9  -0.98 -1.75 1.875  -1.75 -0.98 1.875  -1.75 0 1.875  -1.12 -2 1.35  -2 -1.12 1.35
-2 0 1.35  -1.12 -2 0.9  -2 -1.12 0.9  -2 0 0.9  -1.75 0.98 1.875  -0.98 1.75 1.875  0 1.75 1.875
-2 1.12 1.35  -1.12 2 1.35  0 2 1.35  -2 1.12 0.9  -1.12 2 0.9  0 2 0.9  0.98 1.75 1.875
1.75 0.98 1.875  1.12 2 1.35  2 1.12 1.35  1.12 2 0.9  2 1.12 0.9  2 0 0.45  2 -1.12 0.45
1.12 -2 0.45  0 -2 0.45  1.5 0 0.225  1.5 -0.84 0.225  0.84 -1.5 0.225  0 -1.5 0.225  1.5 0 0.15
1.5 -0.84 0.15  0.84 -1.5 0.15  0 -1.5 0.15  -1.12 -2 0.45  -2 -1.12 0.45  -2 0 0.45
-0.84 -1.5 0.225  -1.5 -0.84 0.225  -1.5 0 0.225  -0.84 -1.5 0.15  -1.5 -0.84 0.15  -1.5 0 0.15
-2 1.12 0.45  -1.12 2 0.45  0 2 0.45  -1.5 0.84 0.225  -0.84 1.5 0.225  0 1.5 0.225
-1.5 0.84 0.15  -0.84 1.5 0.15  0 1.5 0.15  1.12 2 0.45  2 1.12 0.45  0.84 1.5 0.225
1.5 0.84 0.225  0.84 1.5 0.15  1.5 0.84 0.15  -1.6 0 2.025  -1.6 -0.3 2.025  -1.5 -0.3 2.25
-1.5 0 2.25  -2.3 0 2.025  -2.3 -0.3 2.025  -2.5 -0.3 2.25  -2.5 0 2.25  -2.7 0 2.025
-2.7 -0.3 2.025  -3 -0.3 2.25  -3 0 2.25  -2.7 0 1.8  -2.7 -0.3 1.8  -3 -0.3 1.8  -3 0 1.8
-1.5 0.3 2.25  -1.6 0.3 2.025  -2.5 0.3 2.25  -2.3 0.3 2.025  -3 0.3 2.25  -2.7 0.3 2.025
-3 0.3 1.8  -2.7 0.3 1.8  -2.7 0 1.575  -2.7 -0.3 1.575  -3 -0.3 1.35  -3 0 1.35  -2.5 0 1.125
-2.5 -0.3 1.125  -2.65 -0.3 0.9375  -2.65 0 0.9375  -2 -0.3 0.9  -1.9 -0.3 0.6  -1.9 0 0.6
-3 0.3 1.35  -2.7 0.3 1.575  -2.65 0.3 0.9375  -2.5 0.3 1.125  -1.9 0.3 0.6  -2 0.3 0.9
1.7 0 1.425  1.7 -0.66 1.425  1.7 -0.66 0.6  1.7 0 0.6  2.6 0 1.425  2.6 -0.66 1.425
3.1 -0.66 0.825  3.1 0 0.825  2.3 0 2.1  2.3 -0.25 2.1  2.4 -0.25 2.025  2.4 0 2.025  2.7 0 2.4
2.7 -0.25 2.4  3.3 -0.25 2.4  3.3 0 2.4  1.7 0.66 0.6  1.7 0.66 1.425  3.1 0.66 0.825
2.6 0.66 1.425  2.4 0.25 2.025  2.3 0.25 2.1  3.3 0.25 2.4  2.7 0.25 2.4  2.8 0 2.475
2.8 -0.25 2.475  3.525 -0.25 2.49375  3.525 0 2.49375  2.9 0 2.475  2.9 -0.15 2.475
3.45 -0.15 2.5125  3.45 0 2.5125  2.8 0 2.4  2.8 -0.15 2.4  3.2 -0.15 2.4  3.2 0 2.4
3.525 0.25 2.49375  2.8 0.25 2.475  3.45 0.15 2.5125  2.9 0.15 2.475  3.2 0.15 2.4  2.8 0.15 2.4
0 0 3.15  0.8 0 3.15  0.8 -0.45 3.15  0.45 -0.8 3.15  0 -0.8 3.15  0 0 2.85  0.2 0 2.7
0.2 -0.112 2.7  0.112 -0.2 2.7  0 -0.2 2.7  -0.45 -0.8 3.15  -0.8 -0.45 3.15  -0.8 0 3.15
-0.112 -0.2 2.7  -0.2 -0.112 2.7  -0.2 0 2.7  -0.8 0.45 3.15  -0.45 0.8 3.15  0 0.8 3.15
-0.2 0.112 2.7  -0.112 0.2 2.7  0 0.2 2.7  0.45 0.8 3.15  0.8 0.45 3.15  0.112 0.2 2.7
0.2 0.112 2.7  0.4 0 2.55  0.4 -0.224 2.55  0.224 -0.4 2.55  0 -0.4 2.55  1.3 0 2.55
1.3 -0.728 2.55  0.728 -1.3 2.55  0 -1.3 2.55  1.3 0 2.4  1.3 -0.728 2.4  0.728 -1.3 2.4
0 -1.3 2.4  -0.224 -0.4 2.55  -0.4 -0.224 2.55  -0.4 0 2.55  -0.728 -1.3 2.55  -1.3 -0.728 2.55
-1.3 0 2.55  -0.728 -1.3 2.4  -1.3 -0.728 2.4  -1.3 0 2.4  -0.4 0.224 2.55  -0.224 0.4 2.55
0 0.4 2.55  -1.3 0.728 2.55  -0.728 1.3 2.55  0 1.3 2.55  -1.3 0.728 2.4  -0.728 1.3 2.4
0 1.3 2.4  0.224 0.4 2.55  0.4 0.224 2.55  0.728 1.3 2.55  1.3 0.728 2.55  0.728 1.3 2.4
1.3 0.728 2.4  0 0 0  1.425 0 0  1.425 0.798 0  0.798 1.425 0  0 1.425 0  1.5 0 0.075
1.5 0.84 0.075  0.84 1.5 0.075  0 1.5 0.075  -0.798 1.425 0  -1.425 0.798 0  -1.425 0 0
-0.84 1.5 0.075  -1.5 0.84 0.075  -1.5 0 0.075  -1.425 -0.798 0  -0.798 -1.425 0  0 -1.425 0
-1.5 -0.84 0.075  -0.84 -1.5 0.075  0 -1.5 0.075  0.798 -1.425 0  1.425 -0.798 0  0.84 -1.5 0.075
1.5 -0.84 0.075
"""


def bernstein(t: float) -> tuple[list[float], list[float]]:
    """The cubic Bernstein polynomials at t and their derivatives."""
    s = 1 - t
    return [s**3, 3 * t * s**2, 3 * t**2 * s, t**3], [
        -3 * s**2,
        3 * s**2 - 6 * t * s,
        6 * t * s - 3 * t**2,
        3 * t**2,
    ]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def teapot(segments: int = SEGMENTS):
    """``(points, normals, triangles)``: the patches evaluated on a grid, y up."""
    numbers = [float(x) for x in VERTICES.split()]
    control = [numbers[k : k + 3] for k in range(0, len(numbers), 3)]
    patches = [[int(i) for i in line.split(",")] for line in PATCHES.strip().splitlines()]
    assert len(patches) == 32 and all(len(p) == 16 for p in patches)
    middle = 3.15 / 2  # half the height: the cusps above it are the lid's, below the bottom's
    points, normals, triangles = [], [], []
    for patch in patches:
        cp = [control[i] for i in patch]
        base = len(points)
        for a in range(segments + 1):
            Bs, dBs = bernstein(a / segments)
            for b in range(segments + 1):
                Bt, dBt = bernstein(b / segments)
                P, Ps, Pt = [0.0] * 3, [0.0] * 3, [0.0] * 3
                for r in range(4):
                    for c in range(4):
                        x = cp[4 * r + c]
                        for i in range(3):
                            P[i] += Bs[r] * Bt[c] * x[i]
                            Ps[i] += dBs[r] * Bt[c] * x[i]
                            Pt[i] += Bs[r] * dBt[c] * x[i]
                n = cross(Pt, Ps)  # outward for Newell's orientation of every patch
                length = math.sqrt(sum(v * v for v in n))
                if math.hypot(P[0], P[1]) < 1e-12 or length < 1e-12:  # a cusp on the z axis
                    n, length = [0.0, 0.0, 1.0 if P[2] > middle else -1.0], 1.0
                n = [v / length for v in n]
                points.append((P[0], P[2] - middle, -P[1]))
                normals.append((n[0], n[2], -n[1]))
        row = segments + 1
        for a in range(segments):
            for b in range(segments):
                v1 = base + a * row + b
                v2, v3, v4 = v1 + 1, v1 + 1 + row, v1 + row
                for tri in ((v1, v2, v3), (v1, v3, v4)):
                    corners = {tuple(round(c, 12) for c in points[k]) for k in tri}
                    if len(corners) == 3:  # a triangle collapsed at a cusp draws nothing
                        triangles.append(tri)
    return points, normals, triangles


def torus(R: float = 1.0, r: float = 0.4, around: int = 36, tube: int = 18):
    """``(points, normals, triangles)`` of a torus around the y axis."""
    points, normals, triangles = [], [], []
    for i in range(around):
        u = 2 * math.pi * i / around
        for j in range(tube):
            v = 2 * math.pi * j / tube
            n = (math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u))
            c = (R * math.cos(u), 0.0, R * math.sin(u))
            points.append(tuple(c[k] + r * n[k] for k in range(3)))
            normals.append(n)
    for i in range(around):
        for j in range(tube):
            a, b = i * tube + j, i * tube + (j + 1) % tube
            c, d = ((i + 1) % around) * tube + (j + 1) % tube, ((i + 1) % around) * tube + j
            triangles += [(a, b, c), (a, c, d)]
    return points, normals, triangles


def obj_text(title: str, points, normals, triangles) -> str:
    """OBJ text: v and vn per vertex, faces v//vn (1-based), counter-clockwise from outside."""
    lines = [f"# {title}", "# written by tools/make_meshes.py; phongcalc render FILE --mesh NAME"]
    lines += ["v {:.5f} {:.5f} {:.5f}".format(*p) for p in points]
    lines += ["vn {:.5f} {:.5f} {:.5f}".format(*n) for n in normals]
    lines += ["f " + " ".join(f"{k + 1}//{k + 1}" for k in t) for t in triangles]
    return "\n".join(lines).replace("-0.00000", "0.00000") + "\n"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    title = "The Utah teapot (Newell 1975; 32 Bézier patches, {} segments each), y up"
    (OUT / "teapot.obj").write_text(obj_text(title.format(SEGMENTS), *teapot()), "utf-8")
    (OUT / "torus.obj").write_text(obj_text("A torus: R = 1, r = 0.4, y axis", *torus()), "utf-8")
    for name in ("teapot.obj", "torus.obj"):
        print(OUT / name)


if __name__ == "__main__":
    main()
