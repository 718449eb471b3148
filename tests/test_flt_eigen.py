"""Flap-lag-torsion by the assembled eigenproblem (`mykl.flt_eigen`) against the transfer-matrix path.

The two are one lumped model (the 10-state chain's segments as stiffnesses, the station matrices of
`mykl.derivation_torsion` as blocks), so their roots agree to rounding (1e-10 relative) and so do
their shapes: the eigen path's vectors are refined by residual corrections, and the two agree to
3e-9 of each mode's largest component, the accuracy of the transfer path's back-substitution through
the chain (its residuals are 1e-9 to 1e-11; a rigid mode's forces, zero, are rounding of the segment
stiffnesses times its motion, floored at 1e-3 of the largest of all modes). The Sylvester count of
``K - omega^2 M`` is the chain's Wittrick-Williams count at every probe.
"""

from __future__ import annotations

import numpy as np
import pytest

import mykl
from mykl.blade import Blade
from mykl.flt import build, propagate
from mykl.flt_eigen import assemble_flt

N = 16


def _tapered(root="hingeless", twist=-10.0, e=0.04, pitch_link=None):
    r = np.linspace(0.0 if root == "hingeless" else 0.4, 8.0, N)
    x = r / r[-1]
    taper = 1.3 - 0.6 * x
    share = np.gradient(r)
    kw = {} if pitch_link is None else dict(pitch_link_stiffness=pitch_link)
    return Blade(radius=r, mass=40.0 * taper * share, ei_flat=2e6 * taper**4, ei_edge=2e7 * taper**4,
                 gj=3e5 * taper**4, flap_inertia=0.01 * taper * share,
                 lag_inertia=(0.3 * taper**2 + 40.0 * taper * e**2) * share, cg_offset=np.full(N, e),
                 twist=twist * x, root=root, units="si", **kw)


CASES = {
    "uniform": (lambda: Blade.uniform(8.0, 30.0, 2e6, ei_edge=2e7, segments=N - 1, gj=3e5, flap_inertia=0.01,
                                      lag_inertia=0.4, units="si"), 0.0, 0.0),
    "tapered twisted offset": (_tapered, 0.0, 0.0),
    "rotating pitched": (_tapered, 250.0, 6.0),
    "hinged rotating": (lambda: _tapered("hinged"), 250.0, 3.0),
    "hinged at rest": (lambda: _tapered("hinged"), 0.0, 0.0),
    "pitch link": (lambda: _tapered(pitch_link=4e4), 250.0, 2.0),
    "offset point masses": (lambda: _tapered(e=0.0).replace(cg_offset=np.full(N, 0.05),
                                                          lag_inertia=_tapered().mass * 0.05**2,
                                                          flap_inertia=None), 150.0, 0.0),
}


@pytest.mark.parametrize("case", list(CASES))
def test_eigen_and_transfer_paths_agree(case):
    make, rpm, pitch = CASES[case]
    blade = make()
    tm = mykl.solve(blade, rpm, "coupled", modes=8, pitch=pitch, method="transfer")
    ei = mykl.solve(blade, rpm, "coupled", modes=8, pitch=pitch, method="eigen")
    assert ei.search == "eigen" and tm.search != "eigen"
    top = float(tm.omega.max())
    assert np.all(np.abs(ei.omega**2 - tm.omega**2) <= 2e-10 * tm.omega**2 + 1e-12 * top**2), ei.omega / tm.omega - 1
    assert ei.character == tm.character
    a, b = ei.shapes.states, tm.shapes.states
    # per mode, floored for a rigid mode's zero forces (E x of a rigid motion: rounding relative to the others)
    ref = np.maximum(np.max(np.abs(b), axis=(1, 2), keepdims=True), 1e-3 * np.abs(b).max())
    assert np.all(np.abs(a - b) <= 3e-9 * ref), np.max(np.abs(a - b) / ref)
    np.testing.assert_allclose(ei.shapes.energy, tm.shapes.energy, atol=1e-9)


def test_default_method_is_the_eigenproblem_and_the_count_is_exact():
    blade = _tapered("hinged")
    res = mykl.solve(blade, 250.0, "coupled", modes=10, pitch=4.0)
    assert res.search == "eigen"
    chain = build(blade, 250.0, 4.0)
    system = assemble_flt(blade, 250.0, 4.0)
    assert system.n == 5 * (N - 1) + 2 and system.per_station == 5  # hinged: root slopes free
    probes = 0.5 * (res.omega[:-1] + res.omega[1:])
    counts = propagate(chain, probes**2).count
    assert list(counts) == [system.count_below(p) for p in probes] == list(range(1, 10))


def test_every_mode_of_the_lumped_model():
    blade = _tapered(pitch_link=4e4)
    chain = build(blade, 100.0)
    ei = mykl.solve(blade, 100.0, "coupled", modes=chain.n_free, method="eigen")
    tm = mykl.solve(blade, 100.0, "coupled", modes=chain.n_free, method="transfer")
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-9)
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(blade, 100.0, "coupled", modes=chain.n_free + 1)
    assert exc.value.field == "modes"


def test_methods_refused_where_they_do_not_apply():
    blade = _tapered()
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(blade, 0.0, "torsion", modes=2, method="fem")
    assert exc.value.field == "method"
    # the torsion analysis has both methods (mykl.torsion_eigen), with the same roots
    np.testing.assert_allclose(mykl.solve(blade, 0.0, "torsion", modes=2, method="eigen").omega,
                               mykl.solve(blade, 0.0, "torsion", modes=2).omega, rtol=1e-10)
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(blade, 0.0, "coupled", modes=2, method="fem")
    assert exc.value.field == "method"


def test_long_blade_banded_path_answers_and_agrees():
    """Above `mykl.eigen_solve.DENSE_LIMIT` moving unknowns the banded Lanczos path with the accurate
    residuals of `mykl.eigen_energy.stiffness_product` (torques included) answers, with the same roots."""
    from mykl.eigen_energy import stiffness_product
    from mykl.eigen_solve import DENSE_LIMIT

    blade = Blade.uniform(8.0, 30.0, 2e6, ei_edge=2e7, segments=120, gj=3e5, flap_inertia=0.01, lag_inertia=0.4,
                          cg_offset=0.03, units="si")
    system = assemble_flt(blade, 200.0)
    assert system.massive.size > DENSE_LIMIT
    x = np.random.default_rng(1).standard_normal((system.n, 3))
    Kx = system.K_scaled @ x
    np.testing.assert_allclose(stiffness_product(system, x), Kx, rtol=0, atol=1e-12 * np.abs(Kx).max())
    ei = mykl.solve(blade, 200.0, "coupled", modes=6, method="eigen")
    tm = mykl.solve(blade, 200.0, "coupled", modes=6, method="transfer")
    assert ei.search == "eigen"
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10)
