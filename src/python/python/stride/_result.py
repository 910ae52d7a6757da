"""``OptimizeResult``: scipy's class when scipy is installed, else a dict with attribute
access that behaves the same way for reading."""

from __future__ import annotations

try:  # pragma: no cover - depends on the environment
    from scipy.optimize import OptimizeResult
except ImportError:  # pragma: no cover

    class OptimizeResult(dict):  # type: ignore[no-redef]
        """The result of :func:`stride.minimize` (scipy's ``OptimizeResult`` when scipy is
        installed): a dict whose keys are also attributes."""

        def __getattr__(self, name):
            try:
                return self[name]
            except KeyError as e:
                raise AttributeError(name) from e

        __setattr__ = dict.__setitem__
        __delattr__ = dict.__delitem__

        def __dir__(self):
            return list(self.keys())

        def __repr__(self):
            if not self:
                return self.__class__.__name__ + "()"
            width = max(map(len, self.keys())) + 1
            return "\n".join(f"{k.rjust(width)}: {v!r}" for k, v in sorted(self.items()))


__all__ = ["OptimizeResult"]
