"""The errors every room raises: one type per kind of failure, each with a one-line message."""

from __future__ import annotations

import difflib
from typing import Any


class ParameterError(ValueError):
    """A parameter is unknown, not finite, or outside its valid range.

    The message always names the parameter, the offending value and the valid range.
    """

    def __init__(self, name: str, value: Any, valid: str, unknown: bool = False) -> None:
        self.name = name
        self.value = value
        self.valid = valid
        if unknown:
            message = f"parameter {name!r} is unknown: " + _suggestion(name, valid)
        else:
            message = f"parameter {name}={value!r} is invalid: valid range is {valid}"
        super().__init__(message)


def _suggestion(name: str, valid: str) -> str:
    """The closest valid names (misspelt or miscased, by difflib), else the whole list."""
    names = [n.strip() for n in valid.split(",") if n.strip()]
    leaf = name.rpartition(".")[2]  # blade[k].NAME: the property
    lowered = {n.lower(): n for n in names}
    close = difflib.get_close_matches(leaf.lower(), list(lowered), n=1, cutoff=0.75)
    if close:
        return f"did you mean {lowered[close[0]]}?"
    return f"valid names are {valid}"
