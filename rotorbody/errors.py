"""The errors every room raises: one type per kind of failure, each with a one-line message."""

from __future__ import annotations

import difflib
import math
from typing import Any

__all__ = ["ConvergenceError", "ParameterError"]


class ParameterError(ValueError):
    """A parameter is unknown, not finite, or outside its valid range.

    The message always names the parameter, the offending value and the valid range; the CLI
    prints it as one line and exits with status 2.

    Parameters
    ----------
    name : str
        The parameter, as the user wrote it (``"lock_number"``, ``"blade[2].lag_damping"``).
    value : object
        The offending value.
    valid : str
        The valid range (``"a finite number >= 0"``), or for an unknown name the valid names,
        comma-separated (the message then suggests the closest one).
    unknown : bool, default False
        Whether the name itself is unknown, not its value.

    Examples
    --------
    >>> from rotorbody.errors import ParameterError
    >>> print(ParameterError("lock_number", -1.0, "a finite number >= 0"))
    parameter lock_number=-1.0 is invalid: valid range is a finite number >= 0
    >>> print(ParameterError("lok_number", 7.0, "lock_number, n_blades", unknown=True))
    parameter 'lok_number' is unknown: did you mean lock_number?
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


class ConvergenceError(RuntimeError):
    """A numerical method did not converge (the CLI's exit status 3).

    The message says what failed, its diagnostics (residuals, steps, iterations) and what to
    change: ``advice``, often the parameters far from the paper's Table 1
    (:func:`departures`).

    Parameters
    ----------
    message : str
        What failed, with its diagnostics.
    advice : str, default ""
        What to change; appended to the message after a semicolon.

    Examples
    --------
    >>> from rotorbody.errors import ConvergenceError
    >>> print(ConvergenceError("trim: Newton stalled at |r| = 3e-4", "lower advance_ratio"))
    trim: Newton stalled at |r| = 3e-4; lower advance_ratio
    """

    def __init__(self, message: str, advice: str = "") -> None:
        self.advice = advice
        super().__init__(f"{message}; {advice}" if advice else message)


def departures(values: dict[str, Any], table1: dict[str, Any], factor: float = 10.0) -> str:
    """The parameters whose value differs from Table 1's by more than ``factor`` (either way),
    as ``"lock_number=1e+10 (Table 1: 7)"``; parameters that are 0 in Table 1 are named when
    they exceed 1 (advance_ratio: 0.5); a value 0 (a process switched off) is not named.
    Empty when none is far."""
    named = []
    for name, reference in table1.items():
        value = values.get(name)
        if not isinstance(value, (int, float)) or not isinstance(reference, (int, float)):
            continue
        if isinstance(value, bool) or value == reference or value == 0:
            continue  # 0 switches a process off (lock_number=0: in vacuo): a choice, not far
        if reference == 0:
            far = abs(value) > (0.5 if name == "advance_ratio" else 1.0)
        else:
            ratio = abs(value / reference) if value != 0 else math.inf
            far = ratio > factor or ratio < 1.0 / factor
        if far:
            named.append(f"{name}={value:g} (Table 1: {reference:g})")
    return ", ".join(named)
