"""Time of a coupled flap-lag-torsion analysis beside pybmodes on the same blade, in one run (not a test).

    python benchmarks/bench_flt.py

Problem: a tapered, twisted 50-station blade (SI) with torsion properties and a chordwise cg offset,
rotating at 40 RPM; 8 modes with shapes. Contenders: `mykl.solve(axis="coupled")` by its default method,
the assembled symmetric eigenproblem of the 10-state chain (`mykl.flt_eigen`, exact count), the same call
with ``method="transfer"`` (the transfer-matrix search on the chain: the same roots), and pybmodes (if
installed) on the deck `Blade.to_bmodes` writes for the same blade, at its own 49 elements (the stations)
and refined to 161 nodes. The frequencies are printed side by side (the blades are the same lumped data;
the models differ by discretisation and by the rotary inertia, see tests/test_flt_peers.py). Times are the
best of 5 calls after a first call (which derives the station relations with SymPy, once per process),
BLAS single-threaded, and reported as ratios to mykl's default in the same process.
"""

from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import math  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import mykl  # noqa: E402
from mykl.resample import tributary_edges  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from bench_peers import timed  # noqa: E402

RPM, MODES = 40.0, 8


def blade() -> mykl.Blade:
    r = np.linspace(2.0, 30.0, 50)
    x = (r - r[0]) / (r[-1] - r[0])
    taper = 1.4 - 0.8 * x
    share = np.diff(tributary_edges(r))  # the length of blade each station carries (half a segment at the ends)
    mass = 60.0 * taper * share
    return mykl.Blade(radius=r, mass=mass, ei_flat=4e7 * taper**4, ei_edge=3e8 * taper**4, gj=2e6 * taper**4,
                      flap_inertia=0.02 * taper * share, lag_inertia=(0.6 * taper**2 + 60.0 * taper * 0.05**2) * share,
                      cg_offset=np.full(50, 0.05), twist=12.0 - 14.0 * x, units="si", nominal_rpm=RPM,
                      name="tapered twisted 50-station blade")


def main() -> None:
    print(f"machine: {platform.machine()}, {os.cpu_count()} cpus, Python {platform.python_version()}, "
          f"NumPy {np.__version__}")
    b = blade()
    mykl.solve(b, RPM, axis="coupled", modes=MODES)  # first call derives the relations (SymPy), not timed
    t_mykl, res = timed(lambda: mykl.solve(b, RPM, axis="coupled", modes=MODES))
    assert res.shapes.flap.shape == (MODES, 50) and res.search == "eigen"
    t_transfer, transfer = timed(lambda: mykl.solve(b, RPM, axis="coupled", modes=MODES, method="transfer"))
    rows = [("mykl.solve, coupled flap-lag-torsion", t_mykl, res.omega),
            ("mykl.solve, method='transfer'", t_transfer, transfer.omega)]
    try:
        from pybmodes.models.blade import RotatingBlade
    except ImportError:
        RotatingBlade = None
    if RotatingBlade is not None:
        with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
            warnings.simplefilter("ignore")
            deck = b.to_bmodes(Path(tmp) / "bench.bmi")
            for label, nodes in (("pybmodes, 49 elements (the stations)", None), ("pybmodes, 161 nodes", 161)):
                def run(nodes=nodes):
                    model = RotatingBlade(deck) if nodes is None else RotatingBlade(deck).refine_mesh(nodes)
                    return model.run(n_modes=MODES).frequencies * 2 * math.pi
                t, omega = timed(run)
                rows.append((label, t, omega))
    print(f"\n{b.name}, {RPM:g} RPM, {MODES} modes with shapes")
    for label, t, omega in rows:
        print(f"  {label:<42} {1e3 * t:8.1f} ms  x{t / t_mykl:5.2f}   omega (rad/s) "
              + " ".join(f"{w:8.3f}" for w in omega))
    print("  mykl characters: " + " ".join(res.character))
    print(f"  mykl's two methods: largest root difference {np.max(np.abs(res.omega / transfer.omega - 1)):.1e}")


if __name__ == "__main__":
    main()
