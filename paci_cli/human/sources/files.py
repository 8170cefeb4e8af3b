"""``paci trace import`` and ``paci trace show``: a source read whole, converted or summarised."""

from __future__ import annotations

from pathlib import Path

from paci_cli.human.sources.summary import SourceSummary, summarize

LISTEN = 3.0
"""How long ``trace show`` listens to a live source [s]."""


def read_source(text: str, map_path: Path | None, listen: float = LISTEN) -> SourceSummary:
    """Open a source; a live one is listened to for ``listen`` [s]. Summarise it.

    Raises:
        UserError: a bad source or map.
    """
    import threading

    from paci_cli.human.sources import open_source
    from paci_cli.human.trace import trace_from_rows

    opened = open_source(text, map_path)
    if opened.trace is not None:
        return summarize(opened.trace, opened.kind, opened.details)
    sensor = opened.sensor
    try:
        threading.Event().wait(listen)  # collect what the tracker sends meanwhile
        rows = list(getattr(sensor, "rows", []))
        details = dict(opened.details)
        details.update(getattr(sensor, "diagnostics", dict)())
    finally:
        close = getattr(sensor, "close", None)
        if callable(close):
            close()
    return summarize(trace_from_rows(rows, source=text), opened.kind, details)


def import_source(text: str, map_path: Path | None, out: Path) -> SourceSummary:
    """Convert a recorded source into paci's CSV trace at ``out`` (written atomically).

    Raises:
        UserError: a bad source or map, or a live source (record it with ``paci run``).
    """
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.sources import open_source
    from paci_cli.human.trace import trace_rows, write_trace

    opened = open_source(text, map_path)
    if opened.trace is None:
        message = f"{text} is live: nothing to import"
        hint = "a run against it writes received.csv in the run directory"
        close = getattr(opened.sensor, "close", None)
        if callable(close):
            close()
        raise UserError(message, [Diagnostic(text, 0, 0, "source", message, hint)])
    write_trace(out, trace_rows(opened.trace))
    return summarize(opened.trace, opened.kind, opened.details)
