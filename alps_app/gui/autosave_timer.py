"""The Qt timer that runs the autosave when :class:`~alps_app.picking.autosave.AutosavePolicy`
says it is due: a short pause after the last edit, at most a few seconds after the first."""

from __future__ import annotations

import time
from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer

from alps_app.picking.autosave import AutosavePolicy


class AutosaveTimer(QObject):
    """Calls ``save()`` when the autosave is due; :meth:`edited` after every edit.

    Parameters
    ----------
    save
        Writes the recovery files.
    policy
        When to save (default :class:`AutosavePolicy`).
    """

    def __init__(
        self,
        save: Callable[[], None],
        policy: AutosavePolicy | None = None,
        parent: QObject | None = None,
    ) -> None:
        super().__init__(parent)
        self.policy = policy or AutosavePolicy()
        self._save = save
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self._due)
        self.enabled = True

    def edited(self) -> None:
        """An edit happened: (re)arm the timer, never past the policy's maximum wait."""
        if not self.enabled:
            return
        wait_s = self.policy.edited(time.monotonic())
        self._timer.start(int(wait_s * 1000))

    def set_enabled(self, enabled: bool) -> None:
        """Turn autosaving on or off (off for throwaway runs such as screenshots)."""
        self.enabled = enabled
        if not enabled:
            self._timer.stop()
            self.policy.saved()

    @property
    def pending(self) -> bool:
        """True while an autosave is scheduled."""
        return self._timer.isActive()

    def _due(self) -> None:
        self.policy.saved()
        self._save()
