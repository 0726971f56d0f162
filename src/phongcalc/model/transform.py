"""Eye space: the model-view matrix, the normal matrix and the geometry they carry.

    M = V·M_model,   P_eye = M·P,   N_eye = (M₃ₓ₃⁻¹)ᵀ·N,   L_eye = V·position (or V₃ₓ₃·L),
    V̂ = −P̂_eye (the eye at the origin of eye space)

Matrices are row-major and act on column vectors (OpenGL's and three.js's convention); a
4×4 matrix is affine (last row 0, 0, 0, 1). Every function here is written over the field
operations only (+, −, ×, ÷), so the same code runs on exact fractions, on floats and on
mpmath numbers; :func:`look_at` also takes the square root it needs (``sqrt``), which for
fractions is the exact one or None.

References: lecture, "lighting computations done in VCS"; three.js's ``modelViewMatrix`` and
``normalMatrix`` (the inverse transpose of its upper 3×3); gluLookAt (OpenGL Utility Library).

>>> from fractions import Fraction as F
>>> S = scale(F(2), F(1), F(1))
>>> normal_matrix(S)[0][0], apply_vector(S, (F(3), F(4), F(0)))
(Fraction(1, 2), (Fraction(6, 1), Fraction(4, 1), Fraction(0, 1)))
"""

from __future__ import annotations

from fractions import Fraction
from math import isqrt


def identity(size: int = 4, one=Fraction(1), zero=Fraction(0)):
    """The identity matrix."""
    return tuple(tuple(one if i == j else zero for j in range(size)) for i in range(size))


def scale(x, y, z):
    """diag(x, y, z, 1)."""
    one, zero = x / x, x - x
    return ((x, zero, zero, zero), (zero, y, zero, zero), (zero, zero, z, zero),
            (zero, zero, zero, one))


def matmul(A, B):
    """A·B."""
    return tuple(
        tuple(sum((A[i][k] * B[k][j] for k in range(1, len(B))), A[i][0] * B[0][j])
              for j in range(len(B[0])))
        for i in range(len(A))
    )


def upper3(M):
    """M₃ₓ₃, the linear part of an affine 4×4 matrix."""
    return tuple(tuple(M[i][j] for j in range(3)) for i in range(3))


def transpose(A):
    return tuple(tuple(A[j][i] for j in range(len(A))) for i in range(len(A[0])))


def det3(A):
    """det A of a 3×3 matrix (the rule of Sarrus)."""
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
            - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))


def cofactors3(A):
    """The matrix of cofactors of a 3×3 matrix: (A⁻¹)ᵀ = cofactors(A)/det A."""
    def c(i, j):
        r = [k for k in range(3) if k != i]
        s = [k for k in range(3) if k != j]
        minor = A[r[0]][s[0]] * A[r[1]][s[1]] - A[r[0]][s[1]] * A[r[1]][s[0]]
        return minor if (i + j) % 2 == 0 else -minor

    return tuple(tuple(c(i, j) for j in range(3)) for i in range(3))


def normal_matrix(M):
    """(M₃ₓ₃⁻¹)ᵀ, the matrix that carries normals (three.js's ``normalMatrix``); M₃ₓ₃ must be
    invertible (det ≠ 0)."""
    A = upper3(M)
    d = det3(A)
    return tuple(tuple(x / d for x in row) for row in cofactors3(A))


def apply_vector(A, v):
    """A₃ₓ₃·v: a direction (w = 0) or a normal under its own matrix."""
    return tuple(A[i][0] * v[0] + A[i][1] * v[1] + A[i][2] * v[2] for i in range(3))


def apply_point(M, p):
    """M·(p, 1) of an affine 4×4 matrix: a position (w = 1)."""
    return tuple(M[i][0] * p[0] + M[i][1] * p[1] + M[i][2] * p[2] + M[i][3] for i in range(3))


def is_affine(M) -> bool:
    """The last row is 0, 0, 0, 1: no projection (lighting is done before it)."""
    return tuple(M[3]) == (0, 0, 0, 1)


def gram(M):
    """M₃ₓ₃ᵀ·M₃ₓ₃: the identity for a rigid map, s²·I for a similarity."""
    A = upper3(M)
    return matmul(transpose(A), A)


def is_rigid(M) -> bool:
    """M₃ₓ₃ is orthogonal (a rotation, or a mirror): lengths and angles are kept."""
    return gram(M) == identity(3, 1, 0)


def is_similarity(M) -> bool:
    """M₃ₓ₃ is s·(orthogonal): angles are kept, so M·N points as the normal matrix's N does."""
    G = gram(M)
    return all(G[i][j] == (G[0][0] if i == j else 0) for i in range(3) for j in range(3))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b, strict=True))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def exact_sqrt(q: Fraction) -> Fraction | None:
    """√q as a fraction, or None where it is irrational."""
    q = Fraction(q)
    p, d = isqrt(q.numerator), isqrt(q.denominator)
    return Fraction(p, d) if p * p == q.numerator and d * d == q.denominator else None


def look_at(eye, target, up, sqrt=exact_sqrt):
    """The view matrix of a camera at ``eye`` looking at ``target`` (gluLookAt): rows ŝ, û, −f̂
    and the translation that puts the eye at the origin; f̂ = (target − eye)/‖·‖,
    ŝ = (f̂ × up)/‖·‖, û = ŝ × f̂. None where a root is not in the field (``sqrt`` gave None).
    """
    f = sub(target, eye)
    root = sqrt(dot(f, f))
    if root is None:
        return None
    f = tuple(x / root for x in f)
    s = cross(f, up)
    root = sqrt(dot(s, s))
    if root is None:
        return None
    s = tuple(x / root for x in s)
    u = cross(s, f)
    back = tuple(-x for x in f)
    zero, one = eye[0] - eye[0], root / root
    rows = [(*axis, -dot(axis, eye)) for axis in (s, u, back)]
    return (*(tuple(r) for r in rows), (zero, zero, zero, one))


def eye_geometry(t, s) -> dict:
    """M, (M₃ₓ₃⁻¹)ᵀ, P_eye, N_eye, V = −P_eye and each light's eye-space ``positions`` (None for
    a direction) and ``L`` (toward the light from P_eye), in the numbers ``s`` makes of the
    file's exact ones (``t`` a :class:`phongcalc.problem.Transform`): exact for fractions, a
    float precision's own rounding when ``s`` is its ``scalar``."""
    def m(A):
        return tuple(tuple(s(x) for x in row) for row in A)

    def v(u):
        return tuple(s(x) for x in u)

    view = m(t.view)
    M = matmul(view, m(t.model))
    normal = normal_matrix(M)
    P = apply_point(M, v(t.P))
    positions, Ls = [], []
    for world in t.lights:
        if world.position is not None:
            positions.append(apply_point(view, v(world.position)))
            Ls.append(sub(positions[-1], P))
        else:
            positions.append(None)
            Ls.append(apply_vector(view, v(world.L)))
    return {"M": M, "normal_matrix": normal, "P": P, "N": apply_vector(normal, v(t.N)),
            "V": tuple(-x for x in P), "positions": positions, "L": Ls}


def eye_vectors(problem, ar, plan):
    """N, V and the included lights' L of a ``[transform]`` problem, computed in the arithmetic
    ``ar`` by :func:`eye_geometry` (a float precision rounds the matrix products and the normal
    matrix as a vertex shader does), as vectors of ``ar``."""
    g = eye_geometry(problem.transform, ar.scalar)
    vec = ar.color_of  # a vector of ar from three of its scalars
    return (vec(g["N"]), vec(g["V"]) if plan.needs_V else None,
            [vec(L) if lp.included else None for L, lp in zip(g["L"], plan.lights, strict=True)])
