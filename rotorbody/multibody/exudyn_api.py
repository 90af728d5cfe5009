"""Exudyn, imported once for the multibody model, untyped.

Exudyn's bundled stubs (exudyn 1.9) declare its solvers' methods without ``self`` and its
list types (``Matrix3DList``) without arguments, so a type checker rejects correct calls; the
multibody modules use the module through this name, typed ``Any``, as a dynamic one.
"""

from __future__ import annotations

from typing import Any

import exudyn

exu: Any = exudyn
