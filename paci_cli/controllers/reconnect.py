"""Reconnect: from the stop, plan to the first clear point of the original path, continue."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.replan import Replan


class Reconnect(Replan):
    """From the stop, plan to the first clear point of the remaining path; continue on it."""

    kind: ClassVar[str] = "reconnect"
    reconnect: ClassVar[bool] = True
