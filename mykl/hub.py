"""Fixed-frame hub loads of an N_b-bladed rotor from the rotating-frame root loads of one blade.

Blade ``m`` (0 .. N_b - 1) sits at azimuth ``psi_m = Omega t + 2 pi m / N_b``; with identical
blades each sees the same loads, shifted in time: a root load ``X(psi) = Re sum_n X_n exp(i n psi)``.
Resolved in the fixed frame (x, y in the disc plane, z up the shaft) and summed over the blades:

* **vertical force and torque** (``F_z``, ``M_z``) are sums of the blades' own vertical force
  and in-plane moment: ``sum_m exp(i n 2 pi m / N_b)`` is ``N_b`` when ``N_b`` divides ``n`` and
  exactly 0 otherwise, so only the rotating harmonics ``n = k N_b`` pass, at ``k N_b``/rev;
* **in-plane forces and the hub roll/pitch moments** (``F_x + i F_y``, ``M_x + i M_y``) carry
  the extra factor ``exp(i psi_m)`` of the rotating axes: the rotating harmonics
  ``k N_b - 1`` and ``k N_b + 1`` pass, both at ``k N_b``/rev.

So a 5-bladed rotor shakes its airframe at 5/rev, 10/rev, ... only. Identical blades give zero
at every other harmonic exactly (the selection rule is applied, not a sum that cancels to
rounding); a dissimilar blade (`hub_loads` ``dissimilar=``) lets the others through.

Axes and signs: the blade's root loads are those it applies to the hub at the rotor centre:
``vertical`` (+z, the flatwise root shear), ``inplane`` (in the disc plane, perpendicular to the
blade, positive *against* the rotation: the drag direction, as `mykl.airloads` and the edgewise
`mykl.respond` use it), ``radial`` (outward), ``flap_moment`` (of the vertical loads about the
rotor centre, positive for upward loads outboard: root moment + root radius x root shear),
``lag_moment`` (of the in-plane loads about the shaft, positive against the rotation: the
blade's share of the rotor torque). The hub loads are those the blades apply to the hub:
forces ``fx, fy, fz`` and moments ``mx, my, mz`` about the rotor centre, right-handed with x the
azimuth-zero direction (over the tail, by the usual convention), z up the shaft and the rotor
turning from x to y. ``mz`` is then minus the rotor torque the shaft must supply. Per blade:
in-plane force ``(R - i H) exp(i psi)`` in ``F_x + i F_y``, moment ``-i M_f exp(i psi)`` in
``M_x + i M_y`` (``r e_r x V e_z = -r V e_psi``), ``-M_l`` about z.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .checks import LIMITS, as_complex_array, check_count, check_flag, check_indices, check_nonnegative
from .errors import InputError, shown
from .plotting import axes_of
from .response import Response, readonly
from .tables import Table
from .units import check_units, label

_COMPONENTS = ("vertical", "inplane", "radial", "flap_moment", "lag_moment")


def _harmonics(name: str, values, size: int | None) -> np.ndarray:
    arr = as_complex_array(name, values)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: give finite complex amplitudes, one per harmonic 0, 1, 2, ...", field=name,
                         value=values)
    if size is not None and arr.size < size:
        arr = np.concatenate([arr, np.zeros(size - arr.size, dtype=complex)])
    return arr


@dataclass(frozen=True, eq=False)
class RootLoads:
    """Rotating-frame root loads of one blade by harmonic: entry ``n`` is the amplitude of ``Re(X_n exp(i n psi))``.

    Each component (see the module docstring for axes and signs) is a complex array over the
    harmonics 0, 1, ..., H (shorter ones are padded with zeros); ``units`` the blade's unit system.
    """

    vertical: np.ndarray = field(default_factory=lambda: np.zeros(1))
    inplane: np.ndarray = field(default_factory=lambda: np.zeros(1))
    radial: np.ndarray = field(default_factory=lambda: np.zeros(1))
    flap_moment: np.ndarray = field(default_factory=lambda: np.zeros(1))
    lag_moment: np.ndarray = field(default_factory=lambda: np.zeros(1))
    units: str = "ips"

    def __post_init__(self) -> None:
        check_units(self.units)
        size = max(np.atleast_1d(getattr(self, k)).size for k in _COMPONENTS)
        for k in _COMPONENTS:
            object.__setattr__(self, k, readonly(_harmonics(k, getattr(self, k), size)))
        if np.any(np.abs(np.imag([self.vertical[0], self.inplane[0], self.radial[0], self.flap_moment[0],
                                  self.lag_moment[0]])) > 0):
            raise InputError("vertical: the mean (harmonic 0) of every root load must be real", field="vertical")

    @property
    def top(self) -> int:
        """Highest harmonic held."""
        return self.vertical.size - 1

    @classmethod
    def from_responses(cls, responses: Sequence[Response], centrifugal: bool = True) -> RootLoads:
        """Root loads from `mykl.respond` results at several harmonics (flatwise, edgewise and/or coupled: a
        coupled response gives both directions' root loads).

        Each response adds its root shear and moment about the rotor centre at its harmonic
        (integer harmonics only; two responses at the same harmonic and axis add). With
        ``centrifugal`` the blade's centrifugal force (thesis Eq. 24) is the mean radial load.
        """
        if isinstance(responses, Response) or not isinstance(responses, Sequence) or not responses \
                or not all(isinstance(r, Response) for r in responses):
            raise InputError("responses: give a list of at least one mykl.respond result", field="responses",
                             value=responses)
        check_flag("centrifugal", centrifugal)
        units, rpm = responses[0].blade.units, responses[0].rpm
        top = 0
        for r in responses:
            n = r.harmonic
            if r.rpm != rpm:
                raise InputError(f"responses: mixed rotor speeds ({rpm:g} and {r.rpm:g} RPM); the harmonics of one "
                                 "root load are those of one rotor speed", field="responses", value=r.rpm)
            if not (math.isfinite(n) and abs(n - round(n)) <= 1e-12 * max(1.0, n) and n >= 0):  # to rounding
                raise InputError(f"responses: a response at {shown(n)}/rev is not at an integer harmonic",
                                 field="responses", value=n)
            if r.blade.units != units:
                raise InputError("responses: mixed unit systems; convert the blades with to_units first",
                                 field="responses")
            first = responses[0].blade
            if r.blade is not first and not (np.array_equal(r.blade.radius, first.radius)
                                             and np.array_equal(r.blade.mass, first.mass)):
                raise InputError(f"responses: responses of different blades ({first.name or 'blade'!r} and "
                                 f"{r.blade.name or 'blade'!r}: other stations or masses); the root loads are those of "
                                 "one blade, so give the responses of one blade", field="responses", value=r.blade)
            top = max(top, int(round(n)))
        data = {k: np.zeros(top + 1, dtype=complex) for k in _COMPONENTS}
        for r in responses:
            n = int(round(r.harmonic))
            directions = ("flatwise", "edgewise") if r.axis == "coupled" else (r.axis,)
            for k, direction in enumerate(directions):
                root_shear = complex(np.ravel(r.root_shear)[k])
                about_centre = complex(np.ravel(r.root_moment)[k]) + r.blade.root_radius * root_shear
                shear, moment = ("vertical", "flap_moment") if direction == "flatwise" else ("inplane", "lag_moment")
                data[shear][n] += root_shear if n else root_shear.real
                data[moment][n] += about_centre if n else about_centre.real
        if centrifugal:
            data["radial"][0] += responses[0].blade.centrifugal_force(responses[0].rpm)
        return cls(units=units, **data)

    def __repr__(self) -> str:
        return f"RootLoads(harmonics 0..{self.top}, {self.units})"


def _passes(n: np.ndarray, blades: int) -> np.ndarray:
    """Exact ``sum_m exp(i n 2 pi m / N_b)`` for integer ``n``: N_b where N_b divides n, else 0."""
    return np.where(np.mod(n, blades) == 0, float(blades), 0.0)


def _phase(n: np.ndarray, m: int, blades: int) -> np.ndarray:
    """``exp(i n 2 pi m / N_b)`` of one blade, with the angle reduced exactly in integers."""
    return np.exp(2j * math.pi * np.mod(n * m, blades) / blades)


def _whirl_coefficients(a: np.ndarray, b: np.ndarray) -> dict[int, complex]:
    """Coefficients ``g_k`` of ``G(psi) = a(psi) + i b(psi) = sum_k g_k exp(i k psi)`` (k = -H..H).

    ``a``, ``b`` real signals given by their harmonic amplitudes (``Re sum a_n exp(i n psi)``).
    """
    g = {0: complex(a[0].real + 1j * b[0].real)}
    for n in range(1, a.size):
        g[n] = 0.5 * (a[n] + 1j * b[n])
        g[-n] = 0.5 * (np.conj(a[n]) + 1j * np.conj(b[n]))
    return g


def _fixed_from_whirl(whirl: Mapping[int, complex], top: int) -> tuple[np.ndarray, np.ndarray]:
    """Amplitudes (x, y) at fixed harmonics 0..top of ``x + i y = sum_p w_p exp(i p Omega t)``."""
    x = np.zeros(top + 1, dtype=complex)
    y = np.zeros(top + 1, dtype=complex)
    w0 = whirl.get(0, 0.0)
    x[0], y[0] = w0.real, w0.imag
    for p in range(1, top + 1):
        plus, minus = whirl.get(p, 0.0), np.conj(whirl.get(-p, 0.0))
        x[p] = plus + minus
        y[p] = (plus - minus) / 1j
    return x, y


def _rotor(loads: RootLoads, weight) -> dict[str, np.ndarray]:
    """Hub loads of the blades described by ``weight(n) = sum_m c_m exp(i n 2 pi m / N_b)`` (rotating n)."""
    H = loads.top
    n = np.arange(H + 1)
    top = H + 1
    out = {}
    w = weight(n)
    out["fz"] = np.concatenate([loads.vertical * w, [0.0]])
    out["mz"] = np.concatenate([-loads.lag_moment * w, [0.0]])
    for (kx, ky), (a, b) in ((("fx", "fy"), (loads.radial, -loads.inplane)),
                             (("mx", "my"), (np.zeros(H + 1), -loads.flap_moment))):
        g = _whirl_coefficients(a, b)
        whirl: dict[int, complex] = {}
        for k, gk in g.items():
            p = k + 1  # the rotating axes' exp(i psi_m)
            whirl[p] = whirl.get(p, 0.0) + gk * complex(weight(np.array([p]))[0])
        out[kx], out[ky] = _fixed_from_whirl(whirl, top)
    return out


@dataclass(frozen=True, eq=False)
class HubLoads:
    """Fixed-frame hub forces and moments by harmonic p = 0..H+1 (amplitudes of ``Re(X_p exp(i p Omega t))``)."""

    blades: int
    units: str
    fx: np.ndarray
    fy: np.ndarray
    fz: np.ndarray
    mx: np.ndarray
    my: np.ndarray
    mz: np.ndarray

    @property
    def harmonics(self) -> np.ndarray:
        return np.arange(self.fz.size)

    def amplitudes(self) -> dict[str, np.ndarray]:
        """Absolute amplitudes of the six components by harmonic."""
        return {k: np.abs(getattr(self, k)) for k in ("fx", "fy", "fz", "mx", "my", "mz")}

    def table(self) -> Table:
        """The amplitudes by fixed-frame harmonic as a `mykl.tables.Table` (``print`` it for text).

        Returns
        -------
        Table
            Columns ``p/rev`` (fixed-frame harmonic, per rev) and ``fx`` .. ``mz`` (amplitudes:
            forces in lbf or N, moments in lbf in or N m, as the title and each header say; the CSV
            columns are ``fx_lbf`` .. ``mz_lbf_in``, or ``fx_N`` .. ``mz_N_m``).
        """
        f, m = label(self.units, "force"), label(self.units, "moment")
        keys = ("fx", "fy", "fz", "mx", "my", "mz")
        amp = self.amplitudes()
        rows = [{"p/rev": int(p), **{k: float(amp[k][p]) for k in keys}} for p in self.harmonics]
        return Table(("p/rev", *keys), rows,
                     title=f"hub loads of a {self.blades}-bladed rotor (amplitudes; forces {f}, moments {m})",
                     formats=dict.fromkeys(keys, ".5g"),
                     headers={k: f"|{k.capitalize()}|" for k in keys},
                     units={k: f if k[0] == "f" else m for k in keys},
                     widths=dict.fromkeys(keys, 11))

    def __repr__(self) -> str:
        return f"HubLoads({self.blades} blades, harmonics 0..{self.fz.size - 1}, {self.units})"

    def plot(self, ax=None):
        """Bar chart of the force amplitudes by fixed-frame harmonic; returns the axes."""

        ax = axes_of(ax, (7, 4))
        p = self.harmonics
        amp = self.amplitudes()
        for i, (k, name) in enumerate((("fx", "Fx"), ("fy", "Fy"), ("fz", "Fz"))):
            ax.bar(p + (i - 1) * 0.27, amp[k], width=0.27, label=name)
        ax.set_xticks(p)
        ax.set_xlabel("fixed-frame harmonic (per rev)")
        ax.set_ylabel(f"hub force amplitude ({label(self.units, 'force')})")
        ax.set_title(f"hub forces of a {self.blades}-bladed rotor")
        ax.legend()
        ax.grid(True, axis="y", alpha=0.3)
        return ax


def _check_blades(blades) -> int:
    return check_count("blades", blades, what="a number of blades", low=2,
                       why="the hub sums equally spaced blades")


def hub_loads(root_loads: RootLoads, blades: int, dissimilar: Mapping[int, RootLoads] | None = None) -> HubLoads:
    """Fixed-frame hub loads of ``blades`` blades carrying ``root_loads`` (see the module docstring).

    Parameters
    ----------
    root_loads : RootLoads
        Rotating-frame root loads of one blade (e.g. `RootLoads.from_responses`).
    blades : int
        Number of blades N_b >= 2, equally spaced.
    dissimilar : mapping of blade index (0..N_b-1) to RootLoads, optional
        Blades whose loads differ (a damaged or mistracked blade); the others carry ``root_loads``.

    Returns
    -------
    HubLoads
        ``fx, fy, fz`` (force) and ``mx, my, mz`` (force*length), complex, fixed harmonics
        ``0 .. H + 1`` (H the highest rotating harmonic).
    """
    nb = _check_blades(blades)
    if not isinstance(root_loads, RootLoads):
        raise InputError("root_loads: give a mykl.hub.RootLoads (e.g. RootLoads.from_responses)",
                         field="root_loads", value=root_loads)
    if dissimilar is not None and not isinstance(dissimilar, Mapping):
        raise InputError(f"dissimilar: {shown(dissimilar)[:60]} is not a mapping; give {{blade index: RootLoads}}",
                         field="dissimilar", value=dissimilar)
    out = _rotor(root_loads, lambda n: _passes(n, nb))
    for m, other in (dissimilar or {}).items():
        if isinstance(m, bool) or not isinstance(m, (int, np.integer)) or not 0 <= m < nb:
            raise InputError(f"dissimilar: blade {shown(m)} is not one of 0..{nb - 1}", field="dissimilar", value=m)
        if not isinstance(other, RootLoads) or other.units != root_loads.units:
            raise InputError(f"dissimilar: blade {m} needs RootLoads in {root_loads.units!r} units",
                             field="dissimilar", value=other)
        size = max(other.top, root_loads.top) + 1
        delta = RootLoads(units=root_loads.units, **{
            k: _harmonics(k, getattr(other, k), size) - _harmonics(k, getattr(root_loads, k), size)
            for k in _COMPONENTS})
        extra = _rotor(delta, lambda n, m=m: _phase(n, m, nb))
        for k, v in extra.items():
            size_k = max(out[k].size, v.size)
            out[k] = _harmonics(k, out[k], size_k) + _harmonics(k, v, size_k)
    size = max(v.size for v in out.values())
    return HubLoads(blades=nb, units=root_loads.units,
                    **{k: readonly(_harmonics(k, v, size)) for k, v in out.items()})


def reaching_harmonics(blades: int, direction: str, top: int) -> np.ndarray:
    """The rotating harmonics 1..top whose root loads in ``direction`` reach the hub of ``blades`` blades.

    "flatwise" (the vertical root shear): ``k N_b``; "edgewise" (the in-plane root shear and the
    torque): ``k N_b - 1``, ``k N_b``, ``k N_b + 1``; k >= 1 (the hub's 0/rev is not a vibration).
    Flap moments also reach the hub at ``k N_b +- 1`` when the root transmits them; a moment-free
    hinge transmits only its offset times the shear, so the vertical force is the flatwise rule.
    """
    nb = _check_blades(blades)
    (top,) = check_indices("top", [top], 0, int(LIMITS["samples"].high), "a highest harmonic")  # of any FFT
    n = np.arange(1, top + 1)
    near = np.mod(n, nb)
    if direction == "flatwise":
        return n[near == 0]
    if direction == "edgewise":
        return n[(near == 0) | (near == nb - 1) | ((near == 1) & (n > nb))]  # k >= 1: hub at k N_b/rev
    raise InputError(f"direction: {shown(direction)}; use 'flatwise' or 'edgewise'", field="direction",
                     value=direction)


def nearest_reaching(per_rev: float, blades: int, direction: str) -> int:
    """The hub-reaching harmonic (see `reaching_harmonics`) nearest to a mode at ``per_rev``."""
    ns = reaching_harmonics(blades, direction, int(math.ceil(check_nonnegative("per_rev", per_rev))) + blades + 1)
    return int(ns[np.argmin(np.abs(ns - per_rev))])
