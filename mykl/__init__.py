"""mykl: rotor blade natural frequencies and mode shapes by the Myklestad-Prohl method.

    >>> import mykl
    >>> r = mykl.solve(mykl.h3(), rpm=203, axis="flatwise", modes=5)
    >>> r.cpm, r.per_rev, r.centrifugal_force

Naming scheme
-------------
The package's verbs are functions at the top level, its modules are nouns for what they
hold, and no function shares a name with a module:

- `mykl.solve` (function) lives in `mykl.solver` (the transfer-matrix root finding,
  `mykl.solver.METHODS`, the warm start ``near=``);
- `mykl.fan` (function) lives in the package `mykl.fans` (`mykl.fans.sweep`,
  `mykl.fans.tracking`, `mykl.fans.result`, `mykl.fans.plot`);
- `mykl.convergence` (function) lives in `mykl.refinement` (refinement studies, Richardson);
- `mykl.place` (function) lives in `mykl.placement` (tuning masses against n/rev bands); the
  eigen method of `mykl.solve` in `mykl.eigen` (the assembled K, M) and `mykl.eigen_method`;
  `ModalResult.sensitivity` in `mykl.sensitivity`;
- `mykl.fem` is a module (package): the finite-element cross-check, `mykl.fem.solve`;
- `mykl.blade` (the `Blade` and its files), `mykl.transfer` (numeric chains and the root
  count), `mykl.derivation` (SymPy relations), `mykl.results` (`ModalResult`), `mykl.tables`
  (`Table`), `mykl.options` (`SolverOptions`: every numeric threshold), `mykl.checks`
  (argument checks), `mykl.errors` (`InputError`).

The former module paths ``mykl.solve``, ``mykl.fan`` and ``mykl.convergence`` (as in
``from mykl.fan import fan``) still import, with a `DeprecationWarning` naming the new module.

Every entry point computes `mykl.options.DEFAULT_MODES` (5) modes unless told otherwise.
"""

import sys as _sys
import types as _types
import warnings as _warnings

from . import airloads, fans, fem, refinement, solver
from .blade import Blade, BladeError, h3, h3r, load, resolve
from .coleman import GroundResonance, ground_resonance
from .damped import DampedModes, damped_modes
from .errors import InputError
from .fans import FanResult, fan
from .hub import HubLoads, RootLoads, hub_loads
from .options import DEFAULT_MODES, DEFAULT_OPTIONS, SolverOptions
from .placement import PlacementResult, Target, place
from .refinement import ConvergenceStudy, convergence
from .response import Response, respond
from .results import ModalResult, ModeShapes
from .solver import solve
from .stiffness_regions import PitchLink, Region
from .tables import Table

__version__ = "0.1.0"

__all__ = ["Blade", "BladeError", "ConvergenceStudy", "DEFAULT_MODES", "DEFAULT_OPTIONS", "DampedModes", "FanResult",
           "GroundResonance", "HubLoads", "InputError", "ModalResult", "ModeShapes", "PitchLink", "PlacementResult",
           "Region", "Response", "RootLoads", "SolverOptions", "Table", "Target", "airloads", "convergence",
           "damped_modes", "fan", "fans", "fem", "ground_resonance", "h3", "h3r", "hub_loads", "load", "place",
           "refinement", "resolve", "respond", "solve", "solver", "__version__"]


class _MovedModule(_types.ModuleType):
    """A former module path: every attribute read forwards to the new module, with a DeprecationWarning."""

    def __init__(self, old: str, new: _types.ModuleType):
        super().__init__(old, f"Deprecated alias of {new.__name__}.")
        self._new = new

    def __getattr__(self, name: str):
        if name.startswith("__"):
            raise AttributeError(name)
        _warnings.warn(f"{self.__name__} is now {self._new.__name__}; import {name} from there",
                       DeprecationWarning, stacklevel=2)
        return getattr(self._new, name)

    def __dir__(self):
        return dir(self._new)


for _old, _new in (("solve", solver), ("fan", fans), ("convergence", refinement)):
    # registered without binding the attribute: `mykl.solve` stays the function
    _sys.modules.setdefault(f"{__name__}.{_old}", _MovedModule(f"{__name__}.{_old}", _new))
