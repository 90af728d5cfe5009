"""One writer at a time: an exclusive lock on a file beside the output (the report's
directory, a study's store).

The lock is ``flock`` on the file, held open for the whole run: the kernel releases it when the
holding process ends in any way, ``kill -9`` included, so a lock left by a killed command never
blocks the next one. The file keeps the holder's process id, for the message of the command
that is refused.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Callable, Iterator
from pathlib import Path


@contextlib.contextmanager
def exclusive(path: Path, busy: Callable[[str], Exception]) -> Iterator[None]:
    """Hold an exclusive lock on ``path`` for the ``with`` block.

    Parameters
    ----------
    path : Path
        The lock file (made if absent; its folder must exist).
    busy : callable
        Makes the exception raised at once when another process holds the lock, from that
        process's id (``"unknown"`` where the file does not say).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from rotorbody.locks import exclusive
    >>> lock = Path(tempfile.mkdtemp()) / "out.lock"
    >>> with exclusive(lock, lambda owner: RuntimeError(f"busy: {owner}")):
    ...     lock.read_text() == str(os.getpid())
    True
    """
    handle = open(path, "a+")  # noqa: SIM115 - held open for the duration
    try:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            raise busy(handle.read().strip() or "unknown") from None
        handle.seek(0)
        handle.truncate()
        handle.write(str(os.getpid()))
        handle.flush()
        yield
    finally:
        handle.close()  # releases the lock
