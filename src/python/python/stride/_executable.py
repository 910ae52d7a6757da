"""Where the wheel's ``stride`` command is, for Pyomo, JuMP (``AmplNLWriter``) and AMPL."""

from __future__ import annotations

import os
import shutil
import sys
import sysconfig

_DISTRIBUTION = "stride-opt"
_NAMES = ("stride.exe", "stride") if os.name == "nt" else ("stride",)


def _from_record() -> str | None:
    """The script the installer recorded for this distribution (any install scheme)."""
    try:
        from importlib import metadata
    except ImportError:  # pragma: no cover - Python < 3.8
        return None
    try:
        files = metadata.distribution(_DISTRIBUTION).files or []
    except metadata.PackageNotFoundError:
        return None
    for f in files:
        if f.name in _NAMES and (("bin" in f.parts) or ("Scripts" in f.parts)):
            path = os.path.abspath(str(f.locate()))
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return path
    return None


def executable() -> str:
    """The absolute path of the ``stride`` command installed with this package.

    It runs stride's own command line (``stride stub -AMPL``, ``stride solve``, ...), exactly
    as the Rust binary does. Give it to JuMP (``AmplNLWriter.Optimizer(stride.executable())``)
    or AMPL (``option solver '...';``); Pyomo finds it by itself (``SolverFactory("stride")``).

    Raises ``FileNotFoundError`` when the script cannot be found (the package was imported
    from a source tree without being installed).
    """
    found = _from_record()
    if found:
        return found
    schemes = [sysconfig.get_path("scripts")]
    try:
        schemes.append(sysconfig.get_path("scripts", f"{os.name}_user"))
    except KeyError:  # pragma: no cover - no user scheme
        pass
    schemes.append(os.path.dirname(sys.executable))
    for folder in schemes:
        for name in _NAMES:
            path = os.path.join(folder or "", name)
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return os.path.abspath(path)
    on_path = shutil.which("stride")
    if on_path:
        return os.path.abspath(on_path)
    raise FileNotFoundError(
        "the stride command of the stride-opt package was not found: install the package "
        "(pip install ./src/python) rather than importing it from the source tree"
    )
