"""The errors every room raises: one type per kind of failure, each with a one-line message."""

from __future__ import annotations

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
            message = f"parameter {name!r} is unknown: valid names are {valid}"
        else:
            message = f"parameter {name}={value!r} is invalid: valid range is {valid}"
        super().__init__(message)
