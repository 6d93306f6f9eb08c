"""Exceptions raised by the ALPS core.

Every reader turns malformed input into :class:`ALPSFormatError`, which names the file and what
is wrong with it, so that neither the command line nor the GUI ever shows a numpy or readgssi
traceback to a user.
"""

from __future__ import annotations

from os import PathLike


class ALPSError(Exception):
    """Base class of all errors raised on purpose by :mod:`alps_app`."""


class ALPSFormatError(ALPSError, ValueError):
    """A file is missing, truncated, corrupted or not of the expected format.

    Parameters
    ----------
    path
        The offending file.
    reason
        A short human-readable statement of what is wrong ("truncated after 1200 of 4096
        traces", "no LineString element", ...).
    """

    def __init__(self, path: str | PathLike[str], reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


class ALPSParameterError(ALPSError, ValueError):
    """A user-supplied parameter (window size, seed, recipe value...) is invalid."""


class ALPSWriteError(ALPSError, OSError):
    """A file could not be written (full disk, file-size limit, no permission...); the file that
    was to be replaced is left as it was.

    Parameters
    ----------
    path
        The destination.
    reason
        What went wrong.
    """

    def __init__(self, path: str | PathLike[str], reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")
