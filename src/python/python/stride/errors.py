"""The exceptions stride raises, carrying stride's own messages.

Every message names what is at fault: the option and its value, the file, line and segment of
a malformed ``.nl`` file, the argument of a gait solve.
"""

from __future__ import annotations


class StrideError(Exception):
    """Base class of every error stride raises."""


class OptionError(StrideError, ValueError):
    """An unknown option name or an invalid value (the message names the option)."""


class ModelError(StrideError, ValueError):
    """A problem that cannot be read or set up: a malformed ``.nl`` file (the message names
    the file and line), inconsistent dimensions or bounds, a function returning the wrong
    number of values."""


class SolveError(StrideError, RuntimeError):
    """A solve that could not run to a status (e.g. the functions cannot be evaluated at the
    start point)."""


__all__ = ["StrideError", "OptionError", "ModelError", "SolveError"]
