"""Provenance of computed results: a hash of the sources that their numbers depend on.

The report's cached figure data and the design studies' stores record :func:`code_version`,
so that editing a trim, the tracker or a figure helper invalidates what was computed before
as editing the figure module itself does.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

# the rooms whose sources make the numbers (not the CLI, the report's documents or the plots)
_PACKAGE = Path(__file__).resolve().parent
CODE_ROOTS: tuple[str, ...] = (
    "errors.py",
    "numerics",
    "model",
    "aero",
    "trim",
    "stability",
    "loads.py",
    "analysis.py",
    "multibody",
    "compare.py",
    "engine.py",
    "report/figures",
)


def code_version(roots: tuple[Path, ...] | None = None) -> str:
    """SHA-256 (hex) of the Python sources under ``roots`` (folders or files), by default the
    package's computing rooms :data:`CODE_ROOTS`.

    Parameters
    ----------
    roots : tuple of Path, optional
        Folders (every ``*.py`` below them, by relative path) or single files.

    Returns
    -------
    str
        64 hex digits; any edit to a file's path or bytes changes it.

    Examples
    --------
    >>> len(code_version())
    64
    """
    roots = roots or tuple(_PACKAGE / r for r in CODE_ROOTS)
    digest = hashlib.sha256()
    for root in map(Path, roots):
        files = [root] if root.is_file() else sorted(root.rglob("*.py"))
        base = root.parent if root.is_file() else root
        for path in files:
            digest.update(str(path.relative_to(base)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()
