"""Run every benchmark in one go and regenerate benchmarks/RESULTS.md (the one command for it).

    python benchmarks/run_all.py            # run all, rewrite RESULTS.md
    python benchmarks/run_all.py --print    # run all, print only

Each benchmark runs in its own Python process (so one's imports and caches do not favour
another), single-threaded BLAS (OMP/OPENBLAS/MKL_NUM_THREADS=1, set before NumPy is imported);
every benchmark compares its contenders in the same process, so its ratios are the result and
its absolute times are for orientation (the machine, described once at the top, may be shared).
The times are CPU times of the benchmark's process (`time.process_time`, best of several calls):
with single-threaded BLAS they measure the work done, and depend far less than wall-clock times on
the other jobs of a shared machine.
Nothing is asserted: the benchmarks print figures and ratios, the tests check the numbers.
"""

from __future__ import annotations

import os
import platform
import re
import subprocess
import sys
import time
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

HERE = Path(__file__).resolve().parent
THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

#: (script, arguments, what it measures: a reading guide without numbers, which the output carries)
BENCHES = [
    ("bench_eigen.py", [],
     "The speed targets of the eigen method, every contender in the same process. The H-3 rows compare "
     "`mykl.solve(method=\"eigen\")` with the transfer-matrix search it replaced; the fan rows the batched fan "
     "(all speeds in one stacked eigen solve) with the transfer sweep (count-confirmed warm starts). The "
     "cantilever rows give the time to reach 1e-6 on modes 1-4 of the rotating uniform cantilever "
     "(lambda = 12, the 10-digit Frobenius values of mykl/data/references/SOURCES.md): each contender at the "
     "fastest of the meshes run that reach it (the coarsest, except for pybmodes, which is slower at 40 and 54 "
     "elements than at 66), as a multiple of mykl's eigen path + Richardson on (n, 2n). "
     "The last rows show the cost growing linearly with the stations (the banded path above 400 moving "
     "unknowns, certified to 1e-10 by the eigen path itself: search = eigen) and with the speeds of a fan."),
    ("bench_peers.py", [],
     "Accuracy and time against peers on two problems: the H-3 blade (reference: mykl.solve, exact for the "
     "lumped model; the thesis algorithm differs by its own model, thesis errata Defect 3, book/errata.md) and "
     "the rotating uniform cantilever at lambda = 12 (pybmodes' sample deck 03 data). Plain Myklestad "
     "converges at second order (half masses at the segment ends), Richardson on (n, 2n) at fourth; mykl.fem "
     "and pybmodes (Hermite cubic elements) at fourth, with the same errors as each other at every mesh; the "
     "thesis algorithm (benchmarks/thesis_algorithm.py, its Appendix A program) at first order, stopping on a "
     "dimensional determinant tolerance."),
    ("bench_fan.py", ["--repeat", "2"],
     "The 101-speed H-3 fan (flatwise and edgewise, 5 modes each) by `mykl.fan` against a naive loop of "
     "`mykl.solve` at every speed with the same MAC tracking, and the largest difference of their curves."),
    ("bench_solve.py", [],
     "Single `mykl.solve` calls on the H-3 and on uniform cantilevers, and the transfer-matrix determinant "
     "batched over 200 trial frequencies against a per-frequency loop (the thesis's MATLAB pattern)."),
    ("bench_hardware.py", [],
     "Forced response over 1-10/rev (the frequencies batched through the chain) against a loop of "
     "`mykl.respond`, and a 100-speed Coleman (ground resonance) sweep against the lag frequencies it needs."),
    ("bench_flt.py", [],
     "Coupled flap-lag-torsion of a tapered, twisted 50-station blade with a cg offset beside pybmodes (two "
     "discretisations of the same deck: the frequencies differ by discretisation, tests/test_flt_peers.py "
     "compares them converged). mykl's default is the assembled eigenproblem of the 10-state chain "
     "(`mykl.flt_eigen`); `method='transfer'` is the transfer-matrix search on the same chain (the same "
     "roots, to rounding)."),
    ("bench_sensitivity.py", [],
     "One `result.sensitivity(name)` call (the derivatives of every mode with respect to every station's mass, "
     "EI or GJ, from the mode shapes) against central differences by two re-solves per station, on the H-3 "
     "flatwise and a 50-station flap-lag-torsion blade; and `mykl.place` on the H-3 with tuning masses and with "
     "one stiffness region."),
]


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def machine() -> str:
    """The machine and software, once: cpu model, cores, load, versions, BLAS and its threads."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numpy as np

    try:
        blas = np.__config__.CONFIG["Build Dependencies"]["blas"]
        blas = f"{blas['name']} {blas.get('version', '')}".strip()
    except (AttributeError, KeyError, TypeError):
        blas = "unknown"
    load = ", ".join(f"{v:.1f}" for v in os.getloadavg()) if hasattr(os, "getloadavg") else "n/a"
    threads = ", ".join(f"{v}={os.environ.get(v, 'unset')}" for v in THREADS)
    return "\n".join([
        f"cpu: {model}, {os.cpu_count()} logical cores; load average (1, 5, 15 min) at the start: {load}",
        f"system: {platform.platform()}",
        f"Python {platform.python_version()}, NumPy {np.__version__}, SciPy {_version('scipy')}, "
        f"pybmodes {_version('pybmodes')}, mykl {_version('mykl')}",
        f"BLAS: {blas}; threads: {threads}",
    ])


def section_title(title: str, command: str, seconds: float) -> str:
    """A RESULTS.md section title: the benchmark's docstring title, its command and its run time.

    A title that ends in a parenthesis takes the command and time inside it ("Speeds (ratios, not timed
    tests; `python benchmarks/b.py`, 23 s)"), not in a second parenthesis after it.
    """
    run = f"`{command}`, {seconds:.0f} s"
    last = re.fullmatch(r"(.* )\(([^()]*)\)", title)
    return f"{last[1]}({last[2]}; {run})" if last else f"{title} ({run})"


def run(script: str, args: list[str]) -> tuple[str, float]:
    """One benchmark in its own process: (its output without its own machine line, seconds)."""
    env = dict(os.environ, MPLBACKEND="Agg")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(HERE / script), *args], capture_output=True, text=True, env=env,
                          cwd=HERE.parent, check=False)
    seconds = time.perf_counter() - t0
    lines = [ln for ln in proc.stdout.rstrip().splitlines() if not ln.startswith("machine:")]
    while lines and not lines[0].strip():
        lines.pop(0)
    if proc.returncode != 0:
        lines.append(f"FAILED (exit code {proc.returncode}):")
        lines += proc.stderr.rstrip().splitlines()[-15:]
    return "\n".join(lines), seconds


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    for v in THREADS:
        os.environ[v] = "1"
    head = machine()
    when = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    parts = ["# Benchmarks\n",
             f"Written by `python benchmarks/run_all.py` ({when}); rerun it to regenerate this file. Each benchmark "
             "ran in its own process with single-threaded BLAS; within a benchmark every contender ran in the same "
             "process. Times are CPU times of that process (best of several calls), which depend far less than "
             "wall-clock times on the other jobs of a shared machine (see the load average); still, the ratios "
             "are the result. Nothing here is a test; tests/ checks the numbers.\n",
             f"```\n{head}\n```\n"]
    total = 0.0
    for script, args, about in BENCHES:
        print(f"running {script} {' '.join(args)}", file=sys.stderr, flush=True)
        out, seconds = run(script, args)
        total += seconds
        title = (HERE / script).read_text(encoding="utf-8").split('"""')[1].strip().splitlines()[0].rstrip(".")
        command = " ".join(["python", f"benchmarks/{script}", *args])
        parts.append(f"## {section_title(title, command, seconds)}\n\n{about}\n\n```\n{out}\n```\n")
    parts.append(f"Total run time: {total:.0f} s.\n")
    text = "\n".join(parts)
    if "--print" in argv:
        print(text)
    else:
        (HERE / "RESULTS.md").write_text(text, encoding="utf-8")
        print(f"wrote {HERE / 'RESULTS.md'} ({total:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
