"""The ``mykl`` command line: analyse a blade, print a table, write plots and data.

Exit codes: 0 success; 2 bad input (the message names the option or field; nothing is computed or
written); 1 an output that could not be written (a full disk, standard output closed: an existing
file is left intact); 130 interrupted (Ctrl-C). No bad input ends in a traceback.

Every argument is checked before the computation, against the ranges of `mykl.checks.LIMITS`;
output files follow the rules of `mykl.outputs` (never an input, an existing one only with
``--force``, written atomically).

``--twist`` and ``--pitch`` act on the coupled and torsion analyses only (the principal axes' angle,
and the propeller moment, which both read the twist plus the pitch), and both are refused for the
flatwise and edgewise axes (rather than one being ignored): a twist of the principal axes does not
change an uncoupled bending analysis. ``--twist`` *adds* a linear twist to the blade's own.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .blade import BUNDLED, resolve
from .checks import (
    LIMITS,
    PITCH_AXES,
    check_angle,
    check_count,
    check_modes,
    check_pitch,
    check_port,
    check_range,
    check_rpm,
)
from .errors import InputError
from .fans import DEFAULT_SPEEDS, FAN_AXES, fan
from .options import DEFAULT_MODES
from .outputs import OutputError, check_outputs, write_figure, write_text
from .solver import solve
from .transfer import AXES, CONVENTIONS

#: the one message for a twist given to an uncoupled analysis
TWIST_ONLY_COUPLED = ("twist: --twist only affects the coupled and torsion analyses; use --axis coupled or "
                      "torsion, or leave --twist out")


def _input_files(args: argparse.Namespace) -> list[str]:
    """The files a run reads (never to be overwritten by its outputs)."""
    files = [getattr(args, "blade", None), getattr(args, "notebook", None)]
    return [f for f in files if f is not None and f not in BUNDLED]


def _check_outputs(args: argparse.Namespace) -> None:
    outputs = {k: getattr(args, k, None) for k in ("json", "csv", "plot")}
    check_outputs(outputs, _input_files(args), force=getattr(args, "force", False))


def _check_analyze(args: argparse.Namespace) -> None:
    check_modes(args.modes)
    if args.rpm is not None:
        check_rpm(args.rpm)
    check_pitch(args.pitch, args.axis)
    if check_angle("twist", args.twist) != 0.0 and args.axis not in PITCH_AXES:
        raise InputError(TWIST_ONLY_COUPLED, field="twist", value=args.twist)
    _check_outputs(args)


def _blade_of(spec: str):
    """The blade to analyse: a BModes deck (.bmi, read axially rigid, said so), else `mykl.blade.resolve`."""
    if str(spec).lower().endswith(".bmi"):
        from .blade import Blade

        blade = Blade.from_bmodes(spec, rigid_axial=True)  # read first: a refused deck prints nothing
        print("BModes deck: axial stiffness not modelled (the blade is read as inextensional)")
        return blade
    return resolve(spec)


def _analyze(args: argparse.Namespace) -> int:
    _check_analyze(args)
    blade = _blade_of(args.blade)
    if args.twist:
        # linear twist of the principal axes, 0 at the root to --twist degrees at the tip, added to the blade's own
        frac = (blade.radius - blade.root_radius) / blade.length
        blade = blade.replace(twist=blade.twist + args.twist * frac)
    result = solve(blade, rpm=args.rpm, axis=args.axis, modes=args.modes, convention=args.convention,
                   pitch=args.pitch)
    print(result.table())
    if args.json:
        write_text("json", args.json, result.to_json())
        print(f"wrote {args.json}")
    if args.csv:
        write_text("csv", args.csv, result.to_csv())
        print(f"wrote {args.csv}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        write_figure("plot", args.plot, result.plot().figure)
        print(f"wrote {args.plot}")
    return 0


def check_fan_args(args: argparse.Namespace) -> None:
    """The ``mykl fan`` arguments, checked before the sweep (speeds, n/rev lines, margin, speeds, outputs)."""
    check_modes(args.modes)
    check_count("speeds", args.speeds, what="a number of rotor speeds")
    check_rpm(args.rpm_min, "rpm_min")
    for key in ("rpm_max", "operating_rpm"):
        if getattr(args, key) is not None:
            check_rpm(getattr(args, key), key)
    check_count("per_rev", args.per_rev, what="a number of n/rev lines")
    check_range("margin", args.margin, "margin", "a margin in percent")
    check_pitch(args.pitch, args.axis)
    _check_outputs(args)


def _fan(args: argparse.Namespace) -> int:
    """``mykl fan``: sweep, print the Southwell and placement tables, write the plot and CSV."""
    check_fan_args(args)
    blade = _blade_of(args.blade)
    if args.speeds < 2:
        raise InputError(f"speeds: {args.speeds} speeds cannot make a fan diagram; give --speeds >= 2",
                         field="speeds", value=args.speeds)
    top = args.rpm_max
    if top is None:
        ref = args.operating_rpm if args.operating_rpm is not None else blade.nominal_rpm
        if ref is None:
            raise InputError("rpm: this blade has no nominal_rpm; give --rpm-max (and --operating-rpm)", field="rpm")
        top = 1.2 * ref
    if not top > args.rpm_min:
        raise InputError(f"rpm: --rpm-max {top:g} must exceed --rpm-min {args.rpm_min:g}", field="rpm", value=top)
    speeds = np.linspace(args.rpm_min, top, args.speeds)
    res = fan(blade, rpm=speeds, axis=args.axis, modes=args.modes, pitch=args.pitch,
              operating_rpm=args.operating_rpm, progress=False if args.no_progress else None)
    print(res.southwell())
    if res.operating_rpm:
        print()
        print(res.margins(res.operating_rpm, margin=args.margin))
    cross = None
    if args.crossings:
        cross = res.crossings(range(1, args.per_rev + 1))
        print()
        print(cross)
    if args.csv:
        write_text("csv", args.csv, res.to_csv())
        print(f"wrote {args.csv}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        ax = res.plot(per_rev=args.per_rev, crossings=cross)
        write_figure("plot", args.plot, ax.figure)
        print(f"wrote {args.plot}")
    return 0


def _app(args: argparse.Namespace) -> int:
    port = check_port(args.port)
    from .app import serve

    return serve(port=port, open_browser=args.open, notebook=args.notebook)


def _add_outputs(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true", help="replace existing output files (never an input)")


def _add_fan(sub: argparse._SubParsersAction) -> None:
    """``mykl fan``: the fan (Campbell) diagram of `mykl.fan`."""
    f = sub.add_parser("fan", help="fan (Campbell) diagram: frequencies against rotor speed, n/rev crossings",
                       description="Fan diagram of a blade: a bundled one (" + ", ".join(BUNDLED)
                       + "), a .toml/.csv file or a BModes deck (.bmi). Prints the Southwell fit and the frequency "
                       "placement at the operating speed; writes the plot and a CSV of the curves.")
    f.add_argument("blade", help="bundled blade name, a .toml/.csv blade file or a BModes .bmi deck")
    f.add_argument("--axis", choices=FAN_AXES, default="both", help="mode families (default both)")
    f.add_argument("--modes", type=int, default=DEFAULT_MODES,
                   help=f"modes per family (default {DEFAULT_MODES}, at most {LIMITS['modes'].high:g})")
    f.add_argument("--rpm-min", type=float, default=0.0, help="lowest speed, RPM (default 0)")
    f.add_argument("--rpm-max", type=float, default=None,
                   help="highest speed, RPM (default 120 %% of --operating-rpm, else of the blade's nominal speed)")
    f.add_argument("--speeds", type=int, default=DEFAULT_SPEEDS,
                   help=f"number of speeds (default {DEFAULT_SPEEDS}, at most {LIMITS['speeds'].high:g})")
    f.add_argument("--operating-rpm", type=float, default=None, help="operating speed (default the blade's nominal)")
    f.add_argument("--per-rev", type=int, default=8,
                   help=f"draw and search 1/rev .. N/rev (default 8, at most {LIMITS['per_rev'].high:g})")
    f.add_argument("--margin", type=float, default=10.0, help="placement margin, percent, 0 to 100 (default 10)")
    f.add_argument("--pitch", type=float, default=0.0,
                   help="collective pitch in degrees (coupled and torsion axes only)")
    f.add_argument("--crossings", action="store_true", help="root-find and print the n/rev crossings")
    f.add_argument("--plot", metavar="PNG", help="write the fan diagram (.png, .pdf, .svg, ...)")
    f.add_argument("--csv", metavar="FILE", help="write the curves as CSV")
    f.add_argument("--no-progress", action="store_true", help="no progress bar")
    _add_outputs(f)
    f.set_defaults(func=_fan)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mykl", description="Rotor blade natural frequencies and mode shapes by the Myklestad-Prohl "
        "transfer-matrix method.", epilog="Exit codes: 0 done, 2 bad input, 1 an output could not be written, "
        "130 interrupted.")
    sub = parser.add_subparsers(dest="command", required=True)
    a = sub.add_parser("analyze", help="natural frequencies and mode shapes of one blade at one speed",
                       description="Analyse a blade: a bundled one (" + ", ".join(BUNDLED) + "), a .toml/.csv file "
                       "or a BModes deck (.bmi).")
    a.add_argument("blade", help="bundled blade name (" + ", ".join(BUNDLED) + "), a .toml/.csv blade file or a "
                   "BModes .bmi deck")
    a.add_argument("--axis", choices=(*AXES, "torsion"), default="flatwise",
                   help="bending direction, or torsion (default flatwise; coupled is flap-lag-torsion for a blade "
                        "with torsion properties)")
    a.add_argument("--modes", type=int, default=DEFAULT_MODES,
                   help=f"number of modes (default {DEFAULT_MODES}, at most {LIMITS['modes'].high:g})")
    a.add_argument("--rpm", type=float, default=None, help="rotor speed in RPM (default: the blade's nominal speed)")
    a.add_argument("--convention", choices=CONVENTIONS, default="default",
                   help="'default' (corrected model) or 'thesis' (the thesis's Appendix A model)")
    a.add_argument("--pitch", type=float, default=0.0,
                   help="collective pitch in degrees (coupled and torsion axes only)")
    a.add_argument("--twist", type=float, default=0.0,
                   help="add a linear twist, degrees at the tip (0 at the root), to the blade's (coupled and "
                        "torsion axes only)")
    a.add_argument("--plot", metavar="PNG", help="write a mode-shape plot (.png, .pdf, .svg, ...)")
    a.add_argument("--json", metavar="FILE", help="write the result as JSON")
    a.add_argument("--csv", metavar="FILE", help="write the mode shapes as CSV")
    _add_outputs(a)
    a.set_defaults(func=_analyze)
    _add_fan(sub)
    from .edition import add_subcommand as _add_edition  # `mykl student-edition`: the workbook without solutions

    _add_edition(sub)
    ap = sub.add_parser("app", help="the Blade Designer web app (Voila) on 127.0.0.1",
                        description="Serve the Blade Designer (the thesis's GUI as a web page) with Voila.")
    ap.add_argument("--port", type=int, default=8866, help="port on 127.0.0.1, 1 to 65535 (default 8866)")
    ap.add_argument("--open", action="store_true", help="open it in the default web browser")
    ap.add_argument("--notebook", default=None, help="serve this notebook instead of the app alone")
    ap.set_defaults(func=_app)
    return parser


def _silence_stdout() -> None:
    """Point standard output at the null device, so that the interpreter's last flush cannot fail again."""
    try:
        fd = sys.stdout.fileno()
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, fd)
        os.close(null)
    except (OSError, ValueError, AttributeError):  # not a real file (captured in tests): nothing to do
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (see the module docstring)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.func(args)
        sys.stdout.flush()
        return code
    except InputError as exc:
        print(f"mykl: error: {exc}", file=sys.stderr)
        return 2
    except OutputError as exc:
        print(f"mykl: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("mykl: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which stopped reading
        _silence_stdout()
        return 0
    except OSError as exc:
        _silence_stdout()
        where = Path(exc.filename).name if exc.filename else "standard output"
        print(f"mykl: error: cannot write to {where} ({exc.strerror or exc})", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
