"""Cross-model verification, the paper's figures and claims, the report, and the CLI."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorbody")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "unknown"
