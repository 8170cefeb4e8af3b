"""High-level controllers (paper §5, Table 1), by kind.

A behaviour names the controllers it switches between; ``fail_safe`` overrides all of them on an
emergency. The online module implements each kind; this catalogue is what task files and
``paci kinds`` refer to.
"""

from __future__ import annotations

from paci_cli.registry import Registry

CONTROLLERS: Registry[str] = Registry("controller")
for _kind, _doc in (
    ("stop_and_go", "stop within the reaction distance t; resume the original path when clear"),
    ("replan", "from the stop, plan a new path to the segment goal around the inflated obstacle"),
    ("reconnect", "from the stop, plan to the first clear point of the original path, continue"),
    ("alert", "sound an alarm while an obstacle is within the alert distance; motion unchanged"),
    ("allowed_contact", "during a wait, the distance threshold is off until the confirmation"),
    ("fail_safe", "on an emergency, stop within limits and end the run; nothing moves after"),
):
    CONTROLLERS.register(_kind, _kind, _doc)
