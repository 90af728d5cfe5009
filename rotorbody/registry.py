"""Registries of named models: the one mechanism behind the package's seats.

A seat (the blade models, the inflow models, the interblade element laws) is a package whose
files each hold one model class, registered by name with :meth:`Registry.register`. The
package's own files are imported on the first lookup (importing a file registers its
models); a user registers another from anywhere, a notebook or a test file, with the same
decorator.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Generic, TypeVar

__all__ = ["Registry"]

T = TypeVar("T")


class Registry(Generic[T]):
    """Named classes of one kind.

    Parameters
    ----------
    kind : str
        What they are, for messages (``"blade model"``).
    parameter : str
        The argument that names one, for messages (``"blade_model"``).
    package : str
        The package holding the built-in models, one file each (``base.py`` is skipped).
    first : sequence of str
        Names listed before the others, in this order (a default); the rest sorted.
    check : callable, optional
        Called with each class on registration; raises ValueError for a malformed one.

    Examples
    --------
    >>> from rotorbody.aero.inflow.base import REGISTRY
    >>> REGISTRY.names()[:2]
    ('peters-he', 'uniform')
    """

    def __init__(
        self,
        kind: str,
        parameter: str,
        package: str,
        first: Sequence[str] = (),
        check: Callable[[type[T]], Any] | None = None,
    ) -> None:
        self.kind, self.parameter, self.package = kind, parameter, package
        self.first, self.check = tuple(first), check
        self._classes: dict[str, type[T]] = {}
        self._scanned = False

    def register(self, cls: type[T]) -> type[T]:
        """Add a class under its ``name`` (a class decorator).

        Parameters
        ----------
        cls : type
            The model class; its class attribute ``name`` is the name it is registered under. A
            second, different class of the same name is refused (ValueError), and so is a class that
            the registry's ``check`` rejects.

        Returns
        -------
        type
            ``cls`` itself, so that ``@register`` leaves the class in its module.

        Examples
        --------
        A registry of its own (a seat's is its package's ``REGISTRY``, whose ``register`` is
        the package's decorator):

        >>> from rotorbody.registry import Registry
        >>> laws = Registry("element model", "element_model", "rotorbody.model.elements")
        >>> @laws.register
        ... class Stiff:
        ...     name = "stiff"
        >>> laws.find("stiff") is Stiff, "stiff" in laws.names()
        (True, True)
        """
        name = cls.name  # type: ignore[attr-defined]
        if name in self._classes and self._classes[name] is not cls:
            raise ValueError(f"{self.kind} name {name!r} is registered twice")
        if self.check is not None:
            self.check(cls)
        self._classes[name] = cls
        return cls

    def find(self, name: str) -> type[T] | None:
        """The class registered under a name, or None.

        Parameters
        ----------
        name : str
            The registered name.

        Returns
        -------
        type or None
            The class, or None where no class has that name.
        """
        self._scan()
        return self._classes.get(name)

    def get(self, name: str, also: str = "") -> type[T]:
        """The class registered under a name, or a ValueError naming the valid ones.

        Parameters
        ----------
        name : str
            The registered name.
        also : str, default ""
            More valid forms to name in the error (a blade family's ``elastic-N``).

        Returns
        -------
        type
            The class registered as ``name``.

        Raises
        ------
        ValueError
            Naming the parameter, the value and the registered names.
        """
        found = self.find(name)
        if found is None:
            valid = ", ".join(self.names()) + (f", {also}" if also else "")
            raise ValueError(f"{self.parameter}={name!r} is unknown: valid are {valid}")
        return found

    def names(self) -> tuple[str, ...]:
        """Every registered name.

        Returns
        -------
        tuple of str
            The :attr:`first` names that are registered, in that order, then the rest sorted.
        """
        self._scan()
        leading = [n for n in self.first if n in self._classes]
        return (*leading, *sorted(set(self._classes) - set(leading)))

    def _scan(self) -> None:
        if self._scanned:
            return
        self._scanned = True
        folder = Path(importlib.import_module(self.package).__path__[0])
        for info in pkgutil.iter_modules([str(folder)]):
            if info.name != "base":
                importlib.import_module(f"{self.package}.{info.name}")


def source_file(cls: type) -> Path:
    """The file that defines ``cls`` (hashed into the generated code's key): its module's, or,
    for a class defined in a script run as ``__main__`` by another program (a documentation
    example), the file of its methods' code."""
    try:
        return Path(inspect.getfile(cls))
    except (OSError, TypeError):
        for value in vars(cls).values():
            code = getattr(value, "__code__", None)
            if code is not None and Path(code.co_filename).is_file():
                return Path(code.co_filename)
        raise
