"""Exceptions raised on purpose by :mod:`rover_tools`."""

from __future__ import annotations

from os import PathLike


class RoverToolsError(Exception):
    """Base class of all errors raised on purpose by :mod:`rover_tools`."""


class ParameterError(RoverToolsError, ValueError):
    """A physical or numerical parameter is out of its valid range (negative width, zm <= 0...)."""


class LogFormatError(RoverToolsError, ValueError):
    """A rover log, scenario, preset or hypothesis-bank file is missing or malformed."""

    def __init__(self, path: str | PathLike[str], reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")
