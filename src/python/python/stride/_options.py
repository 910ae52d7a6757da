"""Solver options from Python values: IPOPT's names, values written as stride reads them."""

from __future__ import annotations

from typing import Any, Iterable, Mapping


def text(value: Any) -> str:
    """An option value as text: ``True``/``False`` as ``yes``/``no``, numbers with ``repr``
    (no digits lost), the rest with ``str``."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def pairs(options: Mapping[str, Any] | Iterable[tuple[str, Any]] | None) -> list[tuple[str, str]]:
    """``(name, value)`` pairs of a mapping (or pairs) of options, values as text."""
    if options is None:
        return []
    items = options.items() if isinstance(options, Mapping) else options
    return [(str(k), text(v)) for k, v in items]
