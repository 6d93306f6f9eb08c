"""Settings persisted between runs, and the per-user folders of the application.

Settings live in an INI file in the user configuration folder (platformdirs), or in the folder
named by the ``ALPS_CONFIG_DIR`` environment variable. Crash-recovery files live in the user data
folder, or in ``ALPS_RECOVERY_DIR``.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import platformdirs
from PySide6.QtCore import QSettings

from alps_app.errors import ALPSParameterError
from alps_app.processing.display import DisplayTransform

APP_NAME = "alps"
CONFIG_DIR_ENV = "ALPS_CONFIG_DIR"
RECOVERY_DIR_ENV = "ALPS_RECOVERY_DIR"

DEFAULT_NHP = (200, 20, 4)
"""Default search window N, shift window H and peak window P (samples), as in ALPS."""

DEFAULT_COLORMAP = "grey"


def config_dir() -> Path:
    """Folder of the settings file (``ALPS_CONFIG_DIR`` or the platform's user config dir)."""
    return Path(os.environ.get(CONFIG_DIR_ENV) or platformdirs.user_config_dir(APP_NAME))


def recovery_dir() -> Path:
    """Folder of the autosave files (``ALPS_RECOVERY_DIR`` or the platform's user data dir)."""
    env = os.environ.get(RECOVERY_DIR_ENV)
    return Path(env) if env else Path(platformdirs.user_data_dir(APP_NAME)) / "recovery"


class AppSettings:
    """Typed access to the persisted settings (last folder, colour map, default N/H/P)."""

    def __init__(self) -> None:
        path = config_dir() / "alps.ini"
        path.parent.mkdir(parents=True, exist_ok=True)
        self._qs = QSettings(str(path), QSettings.Format.IniFormat)

    @property
    def last_folder(self) -> str:
        """Folder of the last opened file ("" before the first one)."""
        return str(self._qs.value("files/last_folder", ""))

    @last_folder.setter
    def last_folder(self, folder: str | os.PathLike[str]) -> None:
        self._qs.setValue("files/last_folder", str(folder))

    @property
    def colormap(self) -> str:
        """Name of the radargram colour map."""
        return str(self._qs.value("view/colormap", DEFAULT_COLORMAP))

    @colormap.setter
    def colormap(self, name: str) -> None:
        self._qs.setValue("view/colormap", name)

    @property
    def default_nhp(self) -> tuple[int, int, int]:
        """Search window N, shift window H, peak window P (samples) for new layers."""
        values = [self._qs.value(f"picking/{k}", d) for k, d in zip("NHP", DEFAULT_NHP)]
        try:
            n, h, p = (int(v) for v in values)
        except (TypeError, ValueError):
            return DEFAULT_NHP
        return n, h, p

    @default_nhp.setter
    def default_nhp(self, nhp: tuple[int, int, int]) -> None:
        for key, value in zip("NHP", nhp):
            self._qs.setValue(f"picking/{key}", int(value))

    def display_of(self, radargram_path: str | os.PathLike[str]) -> DisplayTransform | None:
        """The display transform last used for a file (None: never shown, or unreadable)."""
        text = self._qs.value(_display_key(radargram_path), "")
        if not text:
            return None
        try:
            return DisplayTransform.from_dict(json.loads(str(text)))
        except (ValueError, TypeError, ALPSParameterError):
            return None

    def set_display_of(
        self, radargram_path: str | os.PathLike[str], transform: DisplayTransform
    ) -> None:
        """Remember the display transform of a file."""
        self._qs.setValue(_display_key(radargram_path), json.dumps(transform.to_dict()))

    def sync(self) -> None:
        """Write pending changes to disk."""
        self._qs.sync()


def _display_key(radargram_path: str | os.PathLike[str]) -> str:
    """Settings key of a file's display transform (a digest of its absolute path)."""
    digest = hashlib.sha1(str(Path(radargram_path).resolve()).encode()).hexdigest()[:16]
    return f"display/{digest}"
