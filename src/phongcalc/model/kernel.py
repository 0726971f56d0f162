"""The batch path's fused kernel: the engine's model for a chunk of points, colour only.

:func:`~phongcalc.model.engine.shade_points` records every value of every step, which costs about
130
numpy passes per point. An image needs the colour alone. This kernel computes the same model,
from the same effect plan, in about 20 passes over buffers that stay in the CPU cache:

- N̂ is never formed: N̂·L̂ = (N·L̂)/‖N‖; a normal of unit length to within 4u (a sphere's, a
  mesh's normalized ones) is not divided at all, as OpenGL without GL_NORMALIZE: that moves
  N̂·L̂ by at most 2u and 1 − R̂·V̂ by a relative 4u, inside the engine's error model.
- 1 − R̂·V̂ without cancellation. With L̂ and V̂ constants (a directional light, a distant eye)
  it is (N·√2p̂)² + (N·√2h·q̂)² over ‖N‖², in the frame of the mirror direction
  (:func:`mirror_frame`); one matrix product gives N·L̂, those two and N·V̂. Otherwise it is
  the engine's ‖R − V̂‖²/2 = 2‖t·N − S‖², t = (N·L̂)/‖N‖² (one rounding), S = (L̂ + V̂)/2; R is
  not renormalized (its length is 1 + O(u), which moves 1 − R̂·V̂ by a relative O(u)). Blinn-
  Phong: ‖N̂ − Ĥ‖²/2.
- N̂·L̂ is a plain dot product, within 16u (u the unit roundoff) of the engine's compensated
  one. Its sign decides the gate; where it is in doubt (|N̂·L̂| < 16u) those points take the
  engine's cosine. When L̂ and V̂ are constants with L̂·V̂ ≥ 64u, no highlight is visible near
  N̂·L̂ = 0 (R̂·V̂ ≈ −L̂·V̂ < 0 there), so no decision there can change the colour and the check
  is skipped; and where every point of a chunk faces the eye, R̂·V̂ < 0 wherever N̂·L̂ ≤ 0, so
  the gate itself is idle.
- (1 − d)^n = exp(n·log1p(−d)), the engine's ``power_one_minus``. Where d ≥ 1 the factor is 0:
  for n large enough that u^n underflows (n ≥ 7 in float32, n ≥ 21 in float64), d is clamped
  to 1 − u (the largest float below 1) and exp gives exactly 0; for smaller n a 0/1 mask
  multiplies. No −∞ or NaN reaches log1p or exp, whose fast numpy loops would give way to slow
  ones.
- The colour is one matrix product C·[1, diffuse, specular, ...] into the output planes. A light
  that reaches no point of a chunk, or whose highlight no point of it sees, costs that chunk
  nothing more.

A chunk that needs what the kernel does not do (a sum of squares outside the range where the
engine's prescaling changes nothing, a zero vector, a half vector L̂ + V̂ = 0, a constant vector
that is zero or not finite) is refused, and the caller shades it with the engine. Attenuation
and the spot factor are the engine's own functions, called on the chunk. tests/test_kernel.py
checks the kernel against the 60-digit reference's error model and against the engine.
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal, localcontext

import numpy as np

from phongcalc.model.arith.numpy import FloatArith
from phongcalc.model.engine import attenuation, spot
from phongcalc.model.plan import LightPlan, Plan
from phongcalc.problem import Light, Problem, cross, dot

BUFFER_BYTES = 1 << 21  # the working set of one chunk: about the L2 cache of one core


def mirror_frame(L, V):
    """Rows √2·p̂ and √2·h·q̂ with 1 − R̂·V̂ = (N̂·√2p̂)² + (N̂·√2h·q̂)² for every unit N̂.

    With Ĥ the half vector, p̂ ⟂ Ĥ in the plane of L̂ and V̂, q̂ = Ĥ × p̂ normal to it and
    h = ‖L̂ + V̂‖/2 = Ĥ·L̂: writing N̂ = cos φ·Ĥ + sin φ·(α p̂ + β q̂) gives
    R̂·V̂ = 2(N̂·L̂)(N̂·V̂) − L̂·V̂ = 1 − 2(N̂·p̂)² − 2h²(N̂·q̂)². Both terms are squares of dot
    products that vanish at the mirror direction, so there is no cancellation: the accuracy of
    ‖R̂ − V̂‖²/2, in five passes after one matrix product. Where L̂ = V̂ any p̂ ⟂ Ĥ serves (h = 1);
    where L̂ = −V̂, p̂ = L̂ (h = 0).

    The frame comes from the directions of L and V (float arrays, any length) in 60-digit decimal
    arithmetic, then rounded once: in floats Ĥ = (L̂ + V̂)/‖L̂ + V̂‖ is off by u/h, which tilts p̂
    and costs 1/h ulps where L̂ is nearly −V̂ (a rim light); exact vectors have no such error.
    """
    with localcontext() as ctx:
        ctx.prec = 60

        def unit(v):
            norm = dot(v, v).sqrt()
            return [x / norm for x in v]

        def perpendicular(v):  # a unit vector ⟂ v
            axis = [Decimal(0)] * 3
            axis[min(range(3), key=lambda i: abs(v[i]))] = Decimal(1)
            return unit(cross(v, axis))

        L_hat, V_hat = (unit([Decimal(float(x)) for x in v]) for v in (L, V))
        S = [a + b for a, b in zip(L_hat, V_hat, strict=True)]
        h = dot(S, S).sqrt() / 2
        # Below 1e-40 h is the decimals' own rounding of exactly opposite directions (or a true
        # angle too small to move d by more than h): take L̂ = −V̂ exactly.
        if h > Decimal("1e-40"):
            H = [x / (2 * h) for x in S]
            w = [a - b for a, b in zip(L_hat, V_hat, strict=True)]
            along = dot(w, H)
            w = [a - along * b for a, b in zip(w, H, strict=True)]
            p = unit(w) if any(w) else perpendicular(H)
        else:  # L̂ = −V̂: Ĥ undefined, 1 − R̂·V̂ = 2(N̂·L̂)²
            H, p = perpendicular(L_hat), L_hat
        q = cross(H, p)
        root2 = Decimal(2).sqrt()
        rows = [[root2 * x for x in p], [root2 * h * x for x in q]]
        return np.array([[float(x) for x in row] for row in rows]).astype(np.asarray(L).dtype)


def column(v):
    """A constant vector (3,) as (3, 1), so that it broadcasts against planes (3, k)."""
    return v[:, None] if v.ndim == 1 else v


@dataclass
class LightTerm:
    """One included light: its constants, and its factors for the current chunk."""

    plan: LightPlan
    light: Light
    L_hat: np.ndarray | None  # L̂ where one L serves every point, else None
    S: np.ndarray | None  # (L̂ + V̂)/2 (Phong) or Ĥ (Blinn-Phong) where both are constants
    kd: np.ndarray  # I_L ⊙ k_d per channel, in the working dtype (the engine's products)
    ks: np.ndarray
    G: np.ndarray | None = None  # Phong with L̂, V̂ constant: rows L̂, √2·p̂, √2·h·q̂, V̂
    front_gate: bool = False  # the gate is idle where every point faces the eye (L̂·V̂ > 0)
    sign_matters: bool = True  # the sign of N̂·L̂ near 0 can change the colour
    diffuse_row: int | None = None  # its rows of F (None: the plan computes no such factor)
    specular_row: int | None = None
    diffuse: np.ndarray | None = None  # this chunk's max(0, N̂·L̂)·scale, or None: all 0
    specular: np.ndarray | None = None  # this chunk's specular factor·scale, or None: all 0


class Kernel:
    """The model of one scene in one float arithmetic, ready for chunks of points as planes.

    Built once per image from the effect plan: a term the plan leaves out has no buffer and no
    pass. ``V`` and each of ``Ls`` are a constant vector (3,), planes (3, count) or None.
    """

    def __init__(self, problem: Problem, ar: FloatArith, plan: Plan, V, Ls, unclamped=False):
        self.problem, self.ar, self.plan, self.unclamped = problem, ar, plan, unclamped
        dt = self.dt = ar.dtype.type
        self.bound = dt(8 * ar.eps)  # 16u: |plain cosine − careful cosine| stays below this
        self.one_low, self.one_high = dt(1 - 2 * ar.eps), dt(1 + 2 * ar.eps)  # ‖N‖² = 1 ± 4u
        self.unit_length = self.unit_squares = False
        self.phong = problem.model == "phong"
        self.gate = problem.gate_specular
        # Below 1 − u (the largest float under 1) every d < 1 is unchanged; at it, u^n underflows
        # to exactly 0 for large n, which then needs no mask.
        if plan.needs_V:
            ar.scalar(problem.n, "the exponent n")  # a precision that cannot hold n says so
        self.n = float(problem.n) if plan.needs_V else 0.0  # (only specular uses it)
        self.d_max = dt(1) - dt(ar.eps / 2)
        with np.errstate(under="ignore"):
            self.clamp_is_zero = bool(
                self.n > 0 and np.exp(dt(self.n) * np.log1p(-self.d_max)) == 0
            )
        # A constant vector that is zero or not finite is the engine's to report: every chunk
        # goes there (shade() refuses).
        constants = [v for v in (V if plan.needs_V else None, *Ls) if v is not None and v.ndim == 1]
        self.usable = all(np.isfinite(v).all() and v.any() for v in constants)
        # 0 < n < 1: far from the highlight (R̂·V̂ tiny, 1 − R̂·V̂ rounding to 1) the factor is
        # still near 1; the kernel's 1 − d loses R̂·V̂ there, the engine takes the dot product.
        self.usable = self.usable and not (plan.needs_V and 0 < self.n < 1)
        self.V_hat = ar.normalize(V) if plan.needs_V and V.ndim == 1 else None
        channels = plan.channels
        self.ambient = (
            ar.color_product(ar.color(problem.I_a), ar.color(problem.k_a, "k_a"), channels)
            if plan.ambient
            else np.zeros(3, ar.dtype)
        )
        k_d, k_s = ar.color(problem.k_d, "k_d"), ar.color(problem.k_s, "k_s")
        zero = np.zeros(3, ar.dtype)
        self.terms: list[LightTerm] = []
        for lp, light, L in zip(plan.lights, problem.lights, Ls, strict=True):
            if not lp.included:
                continue
            I_L = ar.color(light.I_L, "I_L")
            kd = ar.color_product(I_L, k_d, channels) if lp.diffuse else zero
            ks = ar.color_product(I_L, k_s, channels) if lp.specular else zero
            term = LightTerm(lp, light, ar.normalize(L) if L.ndim == 1 else None, None, kd, ks)
            term.sign_matters = lp.specular and self.gate
            if lp.specular and term.L_hat is not None and self.V_hat is not None:
                if self.phong:
                    term.S = (term.L_hat + self.V_hat) * dt(0.5)
                    # With L̂·V̂ clear of 0, R̂·V̂ ≈ −L̂·V̂ < 0 near the terminator: no highlight.
                    d0 = dt(2) * np.sum(np.square(term.S), dtype=ar.dtype)  # 1 + L̂·V̂
                    far = self.n > 0 and bool(d0 >= 1 + 4 * self.bound)
                    term.sign_matters = self.gate and not far
                    if self.usable:  # (a zero or non-finite vector has no frame)
                        frame = mirror_frame(L, V)  # from the given directions, exactly
                        term.G = np.vstack([term.L_hat, frame, self.V_hat])
                        term.front_gate = self.gate and far
                else:
                    term.S = ar.half_vector(term.L_hat, self.V_hat)  # zero where L̂ = −V̂
                    if not term.S.any():  # Ĥ undefined at every point: the engine says so
                        self.usable = False
            self.terms.append(term)
        # 1/‖N‖ is needed even for unit normals where a sign is settled by the engine's cosine
        # and for Blinn-Phong's ‖N̂ − Ĥ‖²/2.
        self.needs_inv = any(t.sign_matters for t in self.terms) or (
            not self.phong and any(t.plan.specular for t in self.terms)
        )
        # The colour is one matrix product: rows r, g, b (the planned span) of
        # C = [I_a·k_a, I_L·k_d, I_L·k_s, ...] times F = [1, diffuse, specular, ...] per point.
        # Only the factors the plan computes have a row of F and a column of C.
        planned = [ch for ch in range(3) if channels[ch]]
        self.rows = slice(planned[0], planned[-1] + 1) if planned else None
        columns = [self.ambient]
        for t in self.terms:
            if t.plan.diffuse:
                t.diffuse_row = len(columns)
                columns.append(t.kd)
            if t.plan.specular:
                t.specular_row = len(columns)
                columns.append(t.ks)
        self.factors = len(columns)
        self.C = np.stack(columns, axis=1)[self.rows] if planned else None
        # Every factor is at most 1 without attenuation, so the colour is bounded and cannot
        # overflow; with attenuation each chunk's colour is checked.
        bound = float(np.abs(self.C).sum(axis=1).max()) if planned else 0.0
        self.check_colour = any(t.plan.attenuation for t in self.terms) or bound > ar.max / 4
        # Below 0 only from a negative coefficient or a negative attenuation (API input the
        # loader refuses): then the clamp has a lower end too.
        self.negative = bool(planned) and (
            bool((self.C < 0).any()) or any(t.plan.attenuation for t in self.terms)
        )
        self.size = self.length = 0

    def chunk_size(self, per_point_vectors: bool = False) -> int:
        """Points per chunk: the largest power of two (4096 to 32768) whose working set fits.

        Per point: N and the colour (3 + 3 numbers), 7 scratch numbers, F (1 + the factors)
        and, where V or L differs from point to point, 9 more for V̂, L̂ and S.
        """
        rows = 13 + self.factors + (9 if per_point_vectors else 0)
        per_point = rows * self.ar.dtype.itemsize
        size = 1 << max(12, (BUFFER_BYTES // per_point).bit_length() - 1)
        return min(size, 1 << 15)

    def allocate(self, size: int):
        """Buffers for chunks of up to ``size`` points."""
        dtype, rows = self.ar.dtype, self.factors
        scratch = ("inv", "ss", "t", "tmp", "c", "e", "mask", "lit")
        self.full = {
            **dict(zip(scratch, np.empty((len(scratch), size), dtype), strict=True)),
            **dict(zip(("V3", "L3", "S3"), np.empty((3, 3, size), dtype), strict=True)),
            "doubt": np.empty(size, bool),
            "P": np.empty((4, size), dtype),  # N·L̂, the mirror frame's x, y, and N·V̂
            "F": np.empty((rows, size), dtype),  # 1, then the lights' factors: the colour's
        }
        self.full["F"][0] = 1
        self.size = size

    def set_length(self, k: int):
        """Make the buffers views of length k (once per chunk length, not per chunk)."""
        if k > self.size:
            self.allocate(k)
        for name, a in self.full.items():
            setattr(self, name, a[..., :k])
        self.length = k

    # The passes ---------------------------------------------------------------------------
    def squares(self, v, out):
        """‖v‖² per point into ``out``, or None where the engine's prescaling would matter."""
        tmp = self.tmp
        np.square(v[0], out=out)
        np.square(v[1], out=tmp)
        out += tmp
        np.square(v[2], out=tmp)
        out += tmp
        # The engine's prescaling changes nothing where every sum lies in [safe_lo², safe_hi²]
        # (NaN fails the test too). The ufuncs' own reductions: ndarray.min() costs more.
        ar = self.ar
        lo, hi = np.minimum.reduce(out), np.maximum.reduce(out)
        if not (ar.safe_lo2 <= lo and hi <= ar.safe_hi2):
            return None
        # Normals of unit length to within 4u (a sphere's, a mesh's normalized ones) are used
        # as they are, as OpenGL does without GL_NORMALIZE: dividing by ‖N‖ would move N̂·L̂ by
        # at most 2u and 1 − R̂·V̂ by a relative 4u, inside the engine's error model.
        self.unit_squares = bool(self.one_low <= lo and hi <= self.one_high)
        return out

    def inverse_length(self, ss, out):
        """1/‖v‖ = 1/√(‖v‖²) into ``out``."""
        np.sqrt(ss, out=out)
        return np.divide(self.dt(1), out, out=out)

    def unit(self, v, out3, scratch):
        """v̂ = v·(1/‖v‖) into ``out3``, or None (see :meth:`squares`)."""
        ss = self.squares(v, scratch)
        if ss is None:
            return None
        return np.multiply(v, self.inverse_length(ss, ss), out=out3)

    def dot(self, N, L_hat, out):
        """N·L̂ (N of any length) into ``out``."""
        if L_hat.ndim == 1:  # one L̂ for all: a matrix-vector product, one pass
            return np.matmul(L_hat, N, out=out)
        tmp = self.tmp
        np.multiply(N[0], L_hat[0], out=out)
        np.multiply(N[1], L_hat[1], out=tmp)
        out += tmp
        np.multiply(N[2], L_hat[2], out=tmp)
        out += tmp
        return out

    def settle_signs(self, N, inv, L, N_dot_L):
        """Where |N̂·L̂| < 16u its computed sign is in doubt: take the engine's cosine there."""
        tmp = np.multiply(N_dot_L, inv, out=self.tmp)
        np.abs(tmp, out=tmp)
        doubt = np.less(tmp, self.bound, out=self.doubt)
        if doubt.any():
            at = np.flatnonzero(doubt)
            cos = self.ar.cosine(N[:, at].T, L if L.ndim == 1 else L[:, at].T)
            N_dot_L[at] = cos / inv[at]  # N·L̂ = cos·‖N‖, the careful sign

    def gap(self, N, inv, ss, t, S, out, term):
        """−d = −(1 − R̂·V̂) (Phong) or −(1 − N̂·Ĥ) (Blinn-Phong) into ``out``.

        With ``term.G`` (Phong, L̂ and V̂ constant) from the frame of the mirror direction:
        1 − R̂·V̂ = (x² + y²)/‖N‖² with x = N·√2p̂, y = N·√2h·q̂ (see :func:`mirror_frame`),
        already in ``self.P``. Else the long form ‖R − V̂‖²/2 (t = N·L̂/‖N‖²).
        """
        if term.G is None:
            return self.long_gap(N, inv, t, S, out)
        _, x, y, _ = self.P
        np.square(x, out=x)
        np.square(y, out=y)
        np.add(x, y, out=out)
        if not self.unit_length:
            np.divide(out, ss, out=out)
        return np.negative(out, out=out)

    def long_gap(self, N, inv, t, S, out):
        """−d from ‖R − V̂‖²/2 = 2‖t·N − S‖² (Phong, S = (L̂ + V̂)/2) or ‖N̂ − Ĥ‖²/2."""
        e = self.e
        if self.phong:
            scale = self.dt(-2)  # R − V̂ = 2(t·N − S)
        else:
            t, scale = inv, self.dt(-0.5)  # N̂ − Ĥ = N/‖N‖ − Ĥ
        for i in range(3):
            target = out if i == 0 else e
            np.multiply(N[i], t, out=target)
            target -= S[i]
            target *= target
            if i:
                out += e
        out *= scale
        return out

    def specular(self, N, inv, ss, t, S, lit, shadow, out, term):
        """max(0, R̂·V̂)^n (or N̂·Ĥ), gated and shadowed, into ``out``; None where all 0."""
        if self.n == 0:  # 0^0 = 1, as in the engine: the factor is 1 wherever light arrives
            out.fill(1)
        else:
            self.gap(N, inv, ss, t, S, out, term)
            if self.clamp_is_zero:
                if np.maximum.reduce(out) <= -self.d_max:
                    return None  # no point of this chunk sees the highlight
                np.maximum(out, -self.d_max, out=out)  # d ≥ 1 → u^n = 0 exactly
                mask = None
            else:
                mask = np.greater(out, self.dt(-1), out=self.mask)  # d < 1
                out *= mask  # d → 0 where the factor is 0: no −∞ in log1p, no NaN
            np.log1p(out, out=out)
            out *= self.n
            np.exp(out, out=out)
            if mask is not None:
                out *= mask
        if lit is not None:
            out *= lit
        if shadow is not None:
            out *= shadow
        return out

    def shade(self, N, V, Ls, distances, shadows, out) -> bool:
        """The colour of one chunk into ``out`` (3, k); False where the engine must do it.

        N is planes (3, k); V and each L a constant (3,) or planes (3, k); distances and
        shadows per included light an array (k,) or None. ``out`` starts as zeros.
        """
        if not self.usable:
            return False
        if not self.terms:  # ambient only: N, V and L do not enter the colour (N may be None)
            if self.rows is not None:
                ambient = self.C[:, :1]
                np.copyto(out[self.rows], ambient if self.unclamped else np.clip(ambient, 0, 1))
            return True
        ar, dt = self.ar, self.dt
        k = N.shape[1]
        if k != self.length:
            self.set_length(k)
        # The first matrix product reads N's three planes at once from memory (the squares
        # that follow then find them in the cache).
        first = self.terms[0] if self.terms else None
        if first is not None and first.G is not None:
            np.matmul(first.G, N, out=self.P)
        ss = self.squares(N, self.ss)
        if ss is None:
            return False
        self.unit_length = self.unit_squares  # of N (unit() below may square V and L too)
        # 1/‖N‖, for the diffuse factor and the careful paths; not needed for unit normals
        # where no sign is in doubt and the gap takes the mirror frame.
        inv = None
        if not self.unit_length or self.needs_inv:
            inv = self.inverse_length(ss, self.inv)
        V_hat = self.V_hat
        if self.plan.needs_V and V_hat is None:
            V_hat = self.unit(V, self.V3, self.mask)
            if V_hat is None:
                return False
        for term, L, d, shadow in zip(self.terms, Ls, distances, shadows, strict=True):
            lp = term.plan
            term.diffuse = term.specular = None
            L_hat = term.L_hat
            if L_hat is None:
                L_hat = self.unit(L, self.L3, self.mask)
                if L_hat is None:
                    return False
            if term.G is not None:  # N·L̂ and the mirror frame's x, y in one matrix product
                if term is not first:
                    np.matmul(term.G, N, out=self.P)
                N_dot_L = self.P[0]
            else:
                N_dot_L = self.dot(N, L_hat, self.c)
            if term.sign_matters:
                self.settle_signs(N, inv, L, N_dot_L)
            scale = None
            if lp.attenuation:  # first: it reports distances it cannot use, lit or not
                scale = attenuation(ar, term.light, d)
            lit = np.maximum.reduce(N_dot_L) > 0
            if not lit and (self.gate or not lp.specular):
                continue  # this light reaches no point of the chunk (or only unseen ones)
            if lp.spotlight:
                s = spot(ar, term.light, L if L.ndim == 1 else L.T, None)[1]
                scale = s if scale is None else scale * s
            if lp.specular:
                S, t = term.S, None
                if S is None:
                    S = self.S3
                    np.add(column(L_hat), column(V_hat), out=S)
                    if self.phong:
                        S *= dt(0.5)
                    elif self.unit(S, S, self.e) is None:
                        return False  # L̂ + V̂ = 0 somewhere (Ĥ undefined) or out of range
                gate = None
                if self.phong and term.G is None:
                    t = np.divide(N_dot_L, ss, out=self.t)  # before max(0, ·) below
                # The gate: no highlight where N̂·L̂ ≤ 0. Where every point faces the eye and
                # L̂·V̂ > 0, R̂·V̂ = 2(N̂·L̂)(N̂·V̂) − L̂·V̂ < 0 wherever N̂·L̂ ≤ 0: the factor is 0
                # there already and the gate changes nothing.
                if self.gate and not (term.front_gate and np.minimum.reduce(self.P[3]) >= 0):
                    gate = np.greater(N_dot_L, 0, out=self.lit)
            if lp.specular:
                term.specular = self.specular(
                    N, inv, ss, t, S, gate, shadow, self.F[term.specular_row], term
                )
                if term.specular is not None and scale is not None:
                    np.multiply(term.specular, scale, out=term.specular)
            if lp.diffuse and lit:
                fd = np.maximum(N_dot_L, 0, out=self.F[term.diffuse_row])  # max(0, N·L̂)
                if inv is not None:  # ... /‖N‖ (a unit normal needs no division)
                    fd *= inv
                if shadow is not None:
                    fd *= shadow
                if scale is not None:
                    np.multiply(fd, scale, out=fd)
                term.diffuse = fd
        self.colour(out, k)
        return True

    def colour(self, out, k):
        """I = I_a·k_a + Σ diffuse + Σ specular per channel, clamped unless asked not to."""
        if self.rows is None:
            return  # no channel is planned: out stays zero
        F = self.F
        for term in self.terms:  # a factor this chunk skipped is 0
            if term.diffuse is None and term.diffuse_row is not None:
                F[term.diffuse_row].fill(0)
            if term.specular is None and term.specular_row is not None:
                F[term.specular_row].fill(0)
        o = np.matmul(self.C, F, out=out[self.rows])
        if self.check_colour:
            self.ar.check_finite(o, "the colour")
        if not self.unclamped:
            if np.maximum.reduce(o, axis=None) > 1:
                np.minimum(o, 1, out=o)
            if self.negative:
                np.maximum(o, 0, out=o)
