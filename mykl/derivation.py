"""SymPy derivation of the Myklestad-Prohl transfer matrices (thesis Eqs. 9-32).

Everything numeric in mykl's transfer-matrix solver comes from the symbolic objects here:
they are derived once, on first use, then turned into NumPy functions with
``sympy.lambdify`` and cached. The notebooks display these same objects.

State vector and sign conventions
---------------------------------
At a station the flatwise state is ``X = [S, M, theta, Z]`` (shear, bending moment, slope,
deflection; edgewise ``[S, M, theta, X]``), with ``theta = dZ/dr`` and ``EI Z'' = M``.
Station ``n`` is inboard of station ``n+1`` (numbered from the tip, as in the thesis), and a
transfer matrix carries the state from ``n+1`` to ``n``:  ``X_n = P_n F_n X_{n+1}``, with

* ``F`` the *field* matrix of the massless segment of length ``l``, stiffness ``EI``,
  carrying the constant centrifugal tension ``T = T_{n+1}`` (Eq. 24);
* ``P`` the *point* matrix of the lumped mass ``m_n``: only the shear jumps, by the inertia
  force ``m w^2 Z_n`` flatwise (Eq. 25) or ``m (w^2 + Omega^2) X_n`` edgewise (Eq. 29).

Two field relations are derived:

``thesis``
    Eqs. 26-28 (and 30-32) as printed, with the segment flexibilities of Eqs. 9-14:
    ``v = l/EI``, ``u = l^2/(2EI)``, ``g = l^3/(3EI)``. The tension enters through the
    outboard slope only (``S - T theta_{n+1}`` acts as an effective tip load), which is
    first order in ``eps = T l^2 / EI``.

``exact``
    The exact solution of the massless segment under constant tension,
    ``EI w'''' - T w'' = 0``. Written as the first-order system ``dX/dx = A X`` (x running
    inboard from station n+1), the field matrix is ``exp(A l)``. Because
    ``A^4 = (T/EI) A^2``, the exponential has the closed form

        F = I + (A l) + (A l)^2 C2(eps) + (A l)^3 S3(eps),
        C2 = (cosh k l - 1)/(k l)^2,  S3 = (sinh k l - k l)/(k l)^3,  k^2 = T/EI,

    whose two entire functions of ``eps = (k l)^2`` are evaluated by their Taylor series
    for small ``eps`` (`phi_c2`, `phi_s3`): no 0/0 at T = 0 and no cancellation loss.

Coupled flatwise-edgewise (8x8, twisted blades)
-----------------------------------------------
A segment whose flatwise principal axis is at angle ``beta`` to the plane of rotation is
uncoupled in its principal axes. In rotor axes its exact field matrix is the block-diagonal
principal-axis matrix rotated by ``beta`` (``R^T diag(F_flat, F_edge) R``), which reproduces
the rotated flexibilities of Eqs. 15-23 (``v_zz = V sin^2 b + v cos^2 b`` and so on). The
thesis-convention coupled matrix is that same rotation applied to the thesis's Eqs. 26-28.
The coupled state is ``[S_F, M_F, theta_F, Z, S_E, M_E, theta_E, X]``.
"""

from __future__ import annotations

import ast
import inspect
import math
from collections.abc import Callable
from functools import cache, lru_cache

import numpy as np
import sympy as sp

from .errors import InputError

# --------------------------------------------------------------------- symbols
S1, M1, th1, Z1 = sp.symbols("S_{n+1} M_{n+1} theta_{n+1} Z_{n+1}")
Sn, Mn, thn, Zn = sp.symbols("S_n M_n theta_n Z_n")
m, w, Om, T, l, EI, x = sp.symbols("m_n omega Omega T l EI x", real=True)
beta = sp.symbols("beta", real=True)
eps = sp.symbols("epsilon", nonnegative=True)  # T l^2 / EI
c2, s3 = sp.symbols("C_2 S_3")  # the entire functions of eps (see module docstring)
lam = sp.symbols("lambda")  # inertia coefficient w^2 (flatwise) or w^2 + Omega^2 (edgewise)

STATE_OUT = sp.Matrix([S1, M1, th1, Z1])
STATE_IN = sp.Matrix([Sn, Mn, thn, Zn])

#: segment flexibilities, thesis Eqs. 9-14
v_flex = l / EI  # slope due to moment
u_flex = l**2 / (2 * EI)  # slope due to load = deflection due to moment
g_flex = l**3 / (3 * EI)  # deflection due to load


def thesis_relations(inertia: sp.Expr = m * w**2) -> list[sp.Eq]:
    """The station-to-station equilibrium relations as printed in the thesis.

    Eq. 25 (or 29 with ``inertia = m (w^2 + Omega^2)``): shear; Eq. 26 (30): moment;
    Eq. 27 (31): slope; Eq. 28 (32): deflection. ``T`` is the tension ``T_{n+1}`` of the
    segment (Eq. 24). Aerodynamic damping and loads (the full forms) are dropped: free
    vibration.
    """
    return [
        sp.Eq(Sn, S1 + inertia * Zn),  # (25) / (29)
        sp.Eq(Mn, M1 + S1 * l - T * (Z1 - Zn)),  # (26) / (30)
        sp.Eq(thn, th1 * (1 + T * u_flex) - M1 * v_flex - S1 * u_flex),  # (27) / (31)
        sp.Eq(Zn, Z1 - l * thn + T * th1 * g_flex - M1 * u_flex - S1 * g_flex),  # (28) / (32)
    ]


def _solve_linear(relations: list[sp.Eq]) -> sp.Matrix:
    """Solve linear relations for the inboard state, return the matrix of X_n = F X_{n+1}."""
    sol = sp.solve(relations, list(STATE_IN), dict=True)[0]
    rhs = sp.Matrix([sp.expand(sol[s]) for s in STATE_IN])
    return rhs.jacobian(STATE_OUT)


@cache
def thesis_station_matrix() -> sp.Matrix:
    """Thesis Appendix A's ``F_n = G^-1 A`` (point and field together), flatwise, from Eqs. 25-28."""
    return sp.simplify(_solve_linear(thesis_relations()))


@cache
def thesis_field_matrix() -> sp.Matrix:
    """The thesis's massless-segment relation (Eqs. 26-28 with m_n = 0)."""
    return sp.simplify(_solve_linear(thesis_relations(inertia=sp.Integer(0))))


def point_matrix(inertia: sp.Expr = lam) -> sp.Matrix:
    """Point matrix of a lumped mass (Eq. 25/29): ``S_n = S_n^+ + inertia * Z_n``."""
    P = sp.eye(4)
    P[0, 3] = inertia
    return P


@cache
def segment_ode_matrix() -> sp.Matrix:
    """``A`` of ``dX/dx = A X`` for a massless segment under tension T (x inboard from n+1).

    From differential equilibrium of the segment: shear constant (no mass), ``dM/dx = S - T theta``
    (the moment of Eq. 26 differentiated), ``dtheta/dx = -M/EI``, ``dZ/dx = -theta``.
    """
    S, M, th, Z = (sp.Function(name)(x) for name in ("S", "M", "theta", "Z"))
    # moment about the section at x of the outboard loads: Eq. 26 in the limit l -> dx
    M_of_x = M1 + S1 * x - T * (Z1 - Z)
    equations = {
        S: sp.Integer(0),
        M: sp.diff(M_of_x, x).subs(sp.Derivative(Z, x), -th).subs(S1, S),
        th: -M / EI,
        Z: -th,
    }
    state = [S, M, th, Z]
    return sp.Matrix([[sp.diff(equations[a], b) for b in state] for a in state])


@cache
def exact_field_matrix() -> sp.Matrix:
    """Exact field matrix ``exp(A l)`` in terms of ``C2(eps)`` and ``S3(eps)`` (see module doc)."""
    Al = segment_ode_matrix() * l
    return sp.expand(sp.eye(4) + Al + Al**2 * c2 + Al**3 * s3)


@cache
def exact_field_matrix_hyperbolic() -> sp.Matrix:
    """The exact field matrix with C2, S3 written out in cosh/sinh of ``k l``, ``k = sqrt(T/EI)``."""
    k = sp.sqrt(T / EI)
    return exact_field_matrix().subs({c2: (sp.cosh(k * l) - 1) / (k * l) ** 2,
                                      s3: (sp.sinh(k * l) - k * l) / (k * l) ** 3})


def exact_field_series(order: int = 2) -> sp.Matrix:
    """Taylor expansion of the exact field matrix in T, up to but excluding ``T**order``."""
    series_c2 = sum(eps**j / sp.factorial(2 * j + 2) for j in range(order + 1))
    series_s3 = sum(eps**j / sp.factorial(2 * j + 3) for j in range(order + 1))
    F = exact_field_matrix().subs({c2: series_c2, s3: series_s3}).subs(eps, T * l**2 / EI)
    return F.applyfunc(lambda e: sp.series(sp.expand(e), T, 0, order).removeO())


# ------------------------------------------------------------------ rotation
def rotation(b: sp.Expr = beta) -> sp.Matrix:
    """8x8 rotation of the coupled state from principal axes to rotor axes.

    Each pair (flatwise, edgewise) of like quantities (S, M, theta, deflection) turns as a
    vector in the cross-section plane by the feathering angle ``b``. The sign is the thesis's
    (Eq. 17): the rotated flexibilities are ``v_zx = (V - v) sin b cos b`` and so on.
    """
    c, s = sp.cos(b), sp.sin(b)
    R = sp.zeros(8, 8)
    for q in range(4):
        R[q, q], R[q, q + 4] = c, -s
        R[q + 4, q], R[q + 4, q + 4] = s, c
    return R


@cache
def coupled_field_matrix(kind: str = "exact") -> sp.Matrix:
    """8x8 field matrix of a segment at feathering angle ``beta`` in rotor axes.

    ``EI`` is the flatwise principal stiffness; the edgewise one is the symbol ``EI_E``.
    """
    EIE = sp.Symbol("EI_E", positive=True)
    base = exact_field_matrix() if kind == "exact" else thesis_field_matrix()
    flat = base
    edge = base.subs(EI, EIE)
    if kind == "exact":
        edge = edge.subs({c2: sp.Symbol("C_2E"), s3: sp.Symbol("S_3E")})
    block = sp.diag(flat, edge)
    R = rotation()
    return R.T * block * R


# ---------------------------------------------------------------- numerics
#: 2**-55: a term below this fraction of the first one is below half a unit in the last place of the sum
#: (the sum is at least its first term), with a factor 2 to spare for the term's own rounding
_NEGLIGIBLE = 2.0**-55


def _terms_needed(e_max: float, k: int) -> int:
    """How many terms of `_series` (at most 12) can change its sum in floating point for ``0 <= e <= e_max``.

    Term ``j`` is at most its value at ``e_max``; once that is below `_NEGLIGIBLE` times the first term
    (and so, as the terms fall, is every later one) adding it leaves the rounded sum unchanged, bit for
    bit. A NaN ``e_max`` asks for every term.
    """
    ratio = 1.0
    for j in range(1, 12):
        ratio *= e_max / ((2 * j + k) * (2 * j + k + 1))
        if ratio < _NEGLIGIBLE:
            return j
    return 12


def _series(e: np.ndarray, k: int | tuple[int, ...], top: float | None = None) -> np.ndarray:
    """The Taylor series ``sum_j e^j / (2j + k + 1)!`` of `phi_c2` (``k = 1``: 1/2 + e/24 + ...) and of
    `phi_s3` (``k = 2``: 1/6 + e/120 + ...), 12 terms (error < 1e-17 at e = 1), for ``|e| < 1``.

    ``k`` may be a tuple: one series per entry, stacked on a new first axis (``e`` broadcast); ``top``
    is ``max |e|`` if known. The terms that cannot change the rounded sum (`_terms_needed`) are left
    out: the result is the same to the last bit as the full 12 terms' (summed from the first term on).
    """
    ks = (k,) if isinstance(k, int) else k
    table = _series_table(ks, e.ndim, e.shape[-1] if e.ndim else 0)
    if top is None:
        top = float(np.abs(e).max()) if e.size else 0.0
    needed = _terms_needed(top, min(ks))
    if needed == 1:
        acc = table[0] * np.ones_like(e)
    else:
        # ``e`` once per series, so that every step below is an operation on operands of one shape (on small
        # arrays NumPy's broadcasting loops cost about twice as much as the plain ones)
        ee = np.empty((len(ks),) + e.shape, dtype=e.dtype)
        ee[...] = e
        term = table[0] * ee  # term_j = term_{j-1} e / ((2j + k)(2j + k + 1))
        term /= table[1]
        acc = term + table[0]
        for j in range(2, needed):
            term *= ee
            term /= table[j]
            acc += term
    return acc[0] if isinstance(k, int) else acc


@lru_cache(maxsize=64)
def _series_table(ks: tuple[int, ...], ndim: int, n: int) -> np.ndarray:
    """`_series`' first terms ``1/(k + 1)!`` (row 0) and divisors ``(2j + k)(2j + k + 1)`` (row j), (12, len(ks),
    1, ..., n) for an ``e`` of ``ndim`` axes, the last of length ``n`` (nothing after ``len(ks)`` when ``ndim``
    is 0): each row is as long as ``e``'s last axis, contiguous, broadcast only along its leading axes."""
    rows = [[1.0 / math.factorial(q + 1)] + [float((2 * j + q) * (2 * j + q + 1)) for j in range(1, 12)] for q in ks]
    table = np.array(rows).T.reshape((12, len(ks)) + (1,) * ndim)
    if ndim:
        table = np.repeat(table, n, axis=-1)
    table.setflags(write=False)
    return table


def _argument(e: np.ndarray) -> np.ndarray:
    """``e`` as a float array, or a complex one if it is complex (a loss factor in ``EI (1 + i g)``)."""
    return np.asarray(e, dtype=complex if np.iscomplexobj(e) else float)


def _phi(e: np.ndarray, k: int, large: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> np.ndarray:
    """`_series` below ``|e| = 1``, ``large(e, sqrt e)`` at and above (real or complex ``e``)."""
    e = _argument(e)
    small = (np.abs(e) if np.iscomplexobj(e) else e) < 1.0
    if small.all():  # the usual case (a segment far from a boundary layer): no masking
        return _series(e, k)
    out = np.empty_like(e)
    out[small] = _series(e[small], k)
    big = e[~small]
    out[~small] = large(big, np.sqrt(big))
    return out


def _c2_large(big: np.ndarray, x: np.ndarray) -> np.ndarray:
    return (np.cosh(x) - 1.0) / big


def _s3_large(big: np.ndarray, x: np.ndarray) -> np.ndarray:
    return (np.sinh(x) - x) / (big * x)


def phi_c2(e: np.ndarray) -> np.ndarray:
    """``(cosh(sqrt e) - 1)/e`` for ``e >= 0`` (or complex ``e``, whose series is the same entire function);
    Taylor series below ``|e| = 1`` (exact to rounding)."""
    return _phi(e, 1, _c2_large)


def phi_s3(e: np.ndarray) -> np.ndarray:
    """``(sinh(sqrt e) - sqrt e)/e^1.5`` for ``e >= 0`` (or complex ``e``); Taylor series below ``|e| = 1``."""
    return _phi(e, 2, _s3_large)


def phi_pair(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(phi_c2(e), phi_s3(e))``, the same values, the two series summed together (one pass)."""
    e = _argument(e)
    top = float(np.abs(e).max()) if e.size else 0.0
    if not top < 1.0:  # a segment near a boundary layer (or a NaN): each function its own way
        return phi_c2(e), phi_s3(e)
    c2, s3 = _series(e, (1, 2), top)
    return c2, s3


def _lambdify_matrix(matrix: sp.Matrix, args: tuple) -> Callable[..., np.ndarray]:
    """NumPy function of ``args`` returning ``matrix`` with shape ``broadcast(args) + matrix.shape``.

    Each nonzero entry is evaluated as `sympy.lambdify` prints it; the zero entries are left at 0. A
    subexpression printed the same in several entries (``cos(beta)``, ``S_3*T*l**3/EI``) is evaluated
    once (`_shared`): the same operations on the same operands, so the same values to the last bit.
    """
    nonzero = [k for k, e in enumerate(matrix) if e != 0]
    fill = _shared(sp.lambdify(args, tuple(matrix[k] for k in nonzero), modules="numpy"), nonzero)
    shape = matrix.shape

    def f(*values):
        values = [np.asarray(v, dtype=float) for v in values]
        shapes = {v.shape for v in values}
        bshape = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
        out = np.zeros(bshape + (len(matrix),))
        fill(*values, out)
        return out.reshape(bshape + shape)

    return f


#: the NumPy functions of Python's arithmetic operators (elementwise, rounded as the operators round)
_UFUNCS = {ast.Add: "add", ast.Sub: "subtract", ast.Mult: "multiply", ast.Div: "true_divide", ast.USub: "negative"}


def _shared(generated: Callable[..., tuple], slots: list[int]) -> Callable[..., None]:
    """A function ``fill(*args, out)`` writing the tuple that ``generated`` (a lambdified function)
    returns into ``out[..., slots]``, every repeated subexpression computed once.

    Its source is parsed and each operation (arithmetic, call) becomes one step, keyed by its text with
    its operands already named: identical text, identical operands, one evaluation. The order and
    grouping of the operations inside each expression are those printed. An entry's last operation,
    when it is arithmetic used by no other entry, writes its result into ``out`` directly.
    """
    func = ast.parse(inspect.getsource(generated)).body[0]
    names: dict[str, str] = {}
    steps: dict[str, ast.expr] = {}

    class Name(ast.NodeTransformer):
        def generic_visit(self, node):
            node = super().generic_visit(node)
            if not isinstance(node, (ast.BinOp, ast.UnaryOp, ast.Call)):
                return node
            key = ast.dump(node)
            if key not in names:
                names[key] = f"_t{len(names)}"
                steps[names[key]] = node
            return ast.Name(names[key], ast.Load())

    entries = [Name().visit(e) for e in func.body[-1].value.elts]
    used = [n.id for node in [*steps.values(), *entries] for n in ast.walk(node) if isinstance(n, ast.Name)]
    direct = {e.id: k for e, k in zip(entries, slots) if isinstance(e, ast.Name) and e.id in steps
              and used.count(e.id) == 1 and type(getattr(steps[e.id], "op", None)) in _UFUNCS}
    lines = [f"def fill({', '.join(a.arg for a in func.args.args)}, _out):"]
    for name, node in steps.items():
        if name in direct:
            operands = [node.operand] if isinstance(node, ast.UnaryOp) else [node.left, node.right]
            lines.append(f"    _np.{_UFUNCS[type(node.op)]}({', '.join(map(ast.unparse, operands))}, "
                         f"out=_out[..., {direct[name]}])")
        else:
            lines.append(f"    {name} = {ast.unparse(node)}")
    lines += [f"    _out[..., {k}] = {ast.unparse(e)}" for e, k in zip(entries, slots)
              if not (isinstance(e, ast.Name) and e.id in direct)]
    namespace: dict = {}
    exec(compile("\n".join(lines), "<mykl.derivation>", "exec"), {**generated.__globals__, "_np": np}, namespace)
    return namespace["fill"]


@cache
def numeric_field(kind: str) -> Callable[..., np.ndarray]:
    """Lambdified 4x4 field matrix: ``f(T, l, EI) -> array (..., 4, 4)``.

    ``kind`` is "thesis" (Eqs. 26-28) or "exact" (tensioned segment, robust as T -> 0).
    """
    if kind == "thesis":
        return _lambdify_matrix(thesis_field_matrix(), (T, l, EI))
    if kind != "exact":
        raise InputError(f"kind: unknown field relation {kind!r}; use 'thesis' or 'exact'", field="kind", value=kind)
    raw = _lambdify_matrix(exact_field_matrix(), (T, l, EI, c2, s3))

    def exact(T_, l_, EI_):
        T_, l_, EI_ = (np.asarray(a, dtype=float) for a in (T_, l_, EI_))
        if not T_.shape == l_.shape == EI_.shape:
            T_, l_, EI_ = np.broadcast_arrays(T_, l_, EI_)
        e = T_ * l_**2 / EI_
        return raw(T_, l_, EI_, *phi_pair(e))

    return exact


@cache
def numeric_rotation() -> Callable[..., np.ndarray]:
    """Lambdified 8x8 `rotation`: ``f(beta_rad) -> array (..., 8, 8)``."""
    return _lambdify_matrix(rotation(), (beta,))


# ------------------------------------------------- coupled relations as printed
#: coupled state symbols, thesis Chapter II.B.3: outboard (station n+1) and inboard (station n)
SF1, MF1, thF1, SE1, ME1, thE1, X1 = sp.symbols("S^F_{n+1} M^F_{n+1} theta^F_{n+1} S^E_{n+1} M^E_{n+1} "
                                                "theta^E_{n+1} X_{n+1}")
SFn, MFn, thFn, SEn, MEn, thEn, Xn = sp.symbols("S^F_n M^F_n theta^F_n S^E_n M^E_n theta^E_n X_n")
COUPLED_OUT = sp.Matrix([SF1, MF1, thF1, Z1, SE1, ME1, thE1, X1])
COUPLED_IN = sp.Matrix([SFn, MFn, thFn, Zn, SEn, MEn, thEn, Xn])
EI_E = sp.Symbol("EI_E", positive=True)  # edgewise principal stiffness (same symbol as coupled_field_matrix)


def rotated_flexibilities(b: sp.Expr = beta) -> dict[str, sp.Expr]:
    """Thesis Eqs. 15-23: the segment flexibilities in rotor axes of an element feathered at ``b``.

    ``(v, u, g)`` are the flatwise principal-axis flexibilities (Eqs. 9-11, stiffness ``EI``),
    ``(V, U, G)`` the edgewise ones (Eqs. 12-14, stiffness ``EI_E``); units: v in 1/(force
    length), u in 1/force, g in length/force. As printed (thesis Appendix A):
    ``v_zz = V sin^2 b + v cos^2 b``, ``v_xx = V cos^2 b + v sin^2 b``,
    ``v_zx = v_xz = (V - v) sin b cos b``, and the same pattern for u/U and g/G.
    """
    s, c = sp.sin(b), sp.cos(b)
    out: dict[str, sp.Expr] = {}
    for name, low in (("v", v_flex), ("u", u_flex), ("g", g_flex)):
        high = low.subs(EI, EI_E)
        out[name + "_zz"] = high * s**2 + low * c**2
        out[name + "_xx"] = high * c**2 + low * s**2
        out[name + "_zx"] = out[name + "_xz"] = (high - low) * s * c
    return out


def thesis_coupled_relations(b: sp.Expr = beta, inertia_flat: sp.Expr = sp.S.Zero,
                             inertia_edge: sp.Expr = sp.S.Zero) -> list[sp.Eq]:
    """The thesis's coupled flatwise-edgewise station relations (Chapter II.B.3) as printed.

    Shear (Eqs. 25, 29; massless segment by default, or with the point-mass inertia
    coefficients ``m w^2`` / ``m (w^2 + Omega^2)``), moment (Eqs. 26, 30, one per direction),
    slope (27, 31) and deflection (28, 32) with the rotated flexibilities of Eqs. 15-23
    (`rotated_flexibilities`); on the right, M, S, theta at station n+1 and T = T_{n+1}:

        theta^F_n = theta^F_{n+1}(1 + T u_zz) + theta^E_{n+1} T u_zx - M^F v_zz - M^E v_zx
                    - S^F u_zz - S^E u_zx
        Z_n = Z_{n+1} - l theta^F_n + T theta^F_{n+1} g_zz + T theta^E_{n+1} g_zx - M^F u_zz
              - M^E u_zx - S^F g_zz - S^E g_zx

    and the edgewise pair with F/E, zz/xx, zx/xz, Z/X swapped.
    """
    f = rotated_flexibilities(b)
    return [
        sp.Eq(SFn, SF1 + inertia_flat * Zn),  # (25)
        sp.Eq(MFn, MF1 + SF1 * l - T * (Z1 - Zn)),  # (26)
        sp.Eq(thFn, thF1 * (1 + T * f["u_zz"]) + thE1 * T * f["u_zx"] - MF1 * f["v_zz"] - ME1 * f["v_zx"]
              - SF1 * f["u_zz"] - SE1 * f["u_zx"]),  # (27)
        sp.Eq(Zn, Z1 - l * thFn + T * thF1 * f["g_zz"] + T * thE1 * f["g_zx"] - MF1 * f["u_zz"]
              - ME1 * f["u_zx"] - SF1 * f["g_zz"] - SE1 * f["g_zx"]),  # (28)
        sp.Eq(SEn, SE1 + inertia_edge * Xn),  # (29)
        sp.Eq(MEn, ME1 + SE1 * l - T * (X1 - Xn)),  # (30)
        sp.Eq(thEn, thE1 * (1 + T * f["u_xx"]) + thF1 * T * f["u_xz"] - ME1 * f["v_xx"] - MF1 * f["v_xz"]
              - SE1 * f["u_xx"] - SF1 * f["u_xz"]),  # (31)
        sp.Eq(Xn, X1 - l * thEn + T * thE1 * f["g_xx"] + T * thF1 * f["g_xz"] - ME1 * f["u_xx"]
              - MF1 * f["u_xz"] - SE1 * f["g_xx"] - SF1 * f["g_xz"]),  # (32)
    ]


@lru_cache
def thesis_coupled_field_matrix() -> sp.Matrix:
    """8x8 field matrix of the coupled relations as printed (massless segment, angle ``beta``).

    Solves `thesis_coupled_relations` for the inboard state ``[S_F, M_F, theta_F, Z, S_E, M_E,
    theta_E, X]_n`` in terms of the outboard one. It equals ``coupled_field_matrix("thesis")``,
    the rotation of the uncoupled thesis field by `rotation` (tests/test_coupled.py): the printed
    Eq. 17, ``v_zx = (V - v) sin b cos b``, fixes the sign of the feathering angle.
    """
    sol = sp.solve(thesis_coupled_relations(), list(COUPLED_IN), dict=True)[0]
    rhs = sp.Matrix([sp.expand(sol[s]) for s in COUPLED_IN])
    return rhs.jacobian(COUPLED_OUT)
