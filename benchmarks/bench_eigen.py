"""The eigen method against its baselines, every contender in the same run (ratios, not timed tests).

    OMP_NUM_THREADS=1 python benchmarks/bench_eigen.py [--quick]

(`python benchmarks/run_all.py` runs it with the others and writes benchmarks/RESULTS.md.)

1. H-3, 203 RPM, 5 flatwise + 5 edgewise modes with shapes: ``mykl.solve(method="eigen")`` against
   ``method="transfer"`` (the transfer-matrix search, the package's method before the eigen one).
2. H-3 fan, 101 speeds 0-243.6 RPM, both axes, 5 modes each, mode-tracked: ``mykl.fan(method=...)``
   (eigen: every speed in one batched solve, `mykl.eigen_speeds`; transfer: count-confirmed warm starts).
3. Rotating uniform cantilever (pybmodes' sample deck 03 data, lambda = 12) to 1e-6 on modes 1-4:
   eigen + Richardson on (n, 2n) segments against the transfer method + Richardson, `mykl.fem` and
   pybmodes (if installed), each at the fastest of the sizes run that reach 1e-6 (the sizes step by
   about 25 % for every contender; the fastest is the coarsest, except for pybmodes, which is slower
   at 40 and 54 elements than at 66).
4. Cost against the number of stations (eigen, 50 to 5000) and of speeds (fan, 11 to 101).

Times are the best of a few calls; BLAS threads are pinned to one before NumPy is imported.
"""

from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import platform  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import mykl  # noqa: E402
from mykl import fem  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from bench_peers import RPM, TARGET, cantilever, err, run_pybmodes, timed  # noqa: E402


def h3_modes() -> list[str]:
    h = mykl.h3()

    def both(method):
        return [mykl.solve(h, 203.0, a, modes=5, method=method) for a in ("flatwise", "edgewise")]

    t_tr, ref = timed(lambda: both("transfer"))
    t_ei, got = timed(lambda: both("eigen"), repeat=20)
    diff = max(float(np.max(np.abs(g.omega / r.omega - 1))) for g, r in zip(got, ref))
    return [f"  transfer (baseline)   {t_tr * 1e3:9.2f} ms",
            f"  eigen                 {t_ei * 1e3:9.2f} ms   speed-up {t_tr / t_ei:6.1f}x   max rel diff {diff:.1e}"]


def h3_fan() -> list[str]:
    h = mykl.h3()
    rpm = np.linspace(0.0, 243.6, 101)
    t_tr, ref = timed(lambda: mykl.fan(h, rpm, axis="both", modes=5, method="transfer", progress=False), repeat=1)
    t_ei, got = timed(lambda: mykl.fan(h, rpm, axis="both", modes=5, method="eigen", progress=False), repeat=2)
    diff = float(np.nanmax(np.abs(got.omega - ref.omega) / np.maximum(ref.omega, 1e-300)))
    return [f"  transfer, warm-started (baseline) {t_tr * 1e3:9.1f} ms",
            f"  eigen                             {t_ei * 1e3:9.1f} ms   speed-up {t_tr / t_ei:6.1f}x   "
            f"max rel diff of the tracked curves {diff:.1e}"]


def richardson(method, n):
    a = mykl.solve(cantilever(n), RPM, modes=4, method=method).omega
    b = mykl.solve(cantilever(2 * n), RPM, modes=4, method=method).omega
    return b + (b - a) / 3.0  # O(h^2): Richardson with p = 2


def cantilever_to_target(quick: bool) -> list[str]:
    rows = []
    # the same mesh steps for every contender (all converge at fourth order here): each is taken at the
    # fastest of them that reaches the target
    for method in ("eigen", "transfer"):
        for n in (25, 33, 40, 50, 100):
            t, w = timed(lambda n=n, m=method: richardson(m, n))
            rows.append((f"mykl.solve {method} + Richardson (n, 2n)", n, t, err(w)))
    for n in (20, 40, 54, 66, 80):
        t, r = timed(lambda n=n: fem.solve(cantilever(n), RPM, modes=4, mass="distributed", elements_per_segment=1))
        rows.append(("mykl.fem (distributed)", n, t, err(r.omega)))
    pb_rows, note = run_pybmodes([40, 54, 66, 80] if quick else [20, 40, 54, 66, 80])
    rows += pb_rows
    out = [f"  {'method':40s} {'n':>5s} {'time (ms)':>10s} {'max rel err':>12s}"]
    out += [f"  {name:40s} {n:5d} {t * 1e3:10.2f} {e:12.2e}" for name, n, t, e in rows]
    if note:
        out.append(f"  pybmodes: {note}")
    best = {}
    for name, n, t, e in rows:
        if e <= TARGET and (name not in best or t < best[name][0]):
            best[name] = (t, n)
    base = best.get("mykl.solve eigen + Richardson (n, 2n)")
    out.append(f"\n  time to reach {TARGET:g}, as a multiple of eigen + Richardson:")
    for name, (t, n) in best.items():
        out.append(f"  {name:40s} n = {n:4d} {t * 1e3:9.2f} ms   x {t / base[0]:7.1f}")
    return out


def scaling() -> list[str]:
    out = ["  stations   eigen (ms)   per station (us)   search"]
    for n in (50, 200, 1000, 5000):
        b = cantilever(n)
        t, r = timed(lambda b=b: mykl.solve(b, RPM, modes=4, method="eigen"), repeat=3)
        out.append(f"  {n + 1:8d} {t * 1e3:12.2f} {t / (n + 1) * 1e6:14.2f}       {r.search}")
    out.append("  speeds     fan eigen, H-3 both axes (ms)   per speed (ms)")
    h = mykl.h3()
    for k in (11, 31, 101, 301):
        rpm = np.linspace(0.0, 243.6, k)
        t, _ = timed(lambda rpm=rpm: mykl.fan(h, rpm, axis="both", modes=5, method="eigen", progress=False), repeat=2)
        out.append(f"  {k:6d} {t * 1e3:20.1f} {t / k * 1e3:22.2f}")
    return out


def main() -> None:
    quick = "--quick" in sys.argv
    mykl.solve(cantilever(10), RPM, modes=4, method="transfer")  # warm the SymPy cache once
    lines = [f"machine: {platform.machine()}, {os.cpu_count()} cpus, Python {platform.python_version()}, "
             f"NumPy {np.__version__}, load average " + ", ".join(f"{v:.1f}" for v in os.getloadavg()),
             "\nH-3, 203 RPM, 5 flatwise + 5 edgewise modes with shapes"]
    lines += h3_modes()
    lines.append("\nH-3 fan, 101 speeds, both axes, 5 modes each, tracked")
    lines += h3_fan()
    lines.append(f"\nrotating uniform cantilever, lambda = 12, modes 1-4, target {TARGET:g}")
    lines += cantilever_to_target(quick)
    lines.append("\ncost against the problem size")
    lines += scaling()
    print("\n".join(lines))


if __name__ == "__main__":
    main()
