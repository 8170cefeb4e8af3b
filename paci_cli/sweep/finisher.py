"""A sweep's finish (summary.csv and the plot), prepared in a helper process while it runs.

Drawing the plot needs matplotlib and the summary's intervals need ``scipy.special``: ~0.4 s
of CPU to import, on the critical path at the end of every sweep. A :class:`Finisher` forks a
helper process as the sweep starts; the helper imports both while this process loads the plan
and starts the executions (when a second core is idle), then waits. At the end (or on
Ctrl-C) it receives the rows, writes summary.csv and the plot with the same functions on the
same rows (so the same bytes) and sends the summary back. If the helper cannot be started, is
lost, or fails, this process writes the files itself, so a failure is reported from here with
its own error.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import signal
from collections.abc import Mapping
from dataclasses import dataclass
from multiprocessing.connection import Connection
from pathlib import Path
from types import TracebackType
from typing import Any

Outputs = tuple[list[dict[str, Any]], list[Path]]
"""The summary rows and the files written (summary.csv, then the plot's)."""


@dataclass(frozen=True)
class FinishRequest:
    """What the finish needs: the results rows and how to summarise and title them.

    Attributes:
        records: every results row as {column: text}, in (point, repeat) order.
        parameters: the swept parameters.
        seed: the sweep's seed (seeds each point's bootstrap).
        extra: per point, columns to add (t and the S_p margin).
        out: the sweep folder.
        title: the plot's title.
    """

    records: list[dict[str, str]]
    parameters: list[str]
    seed: int
    extra: Mapping[int, Mapping[str, Any]]
    out: Path
    title: str


def write_outputs(request: FinishRequest, parallel: bool = False) -> Outputs:
    """Write summary.csv and (with any row) the plot; return the summary and the files.

    ``parallel``: draw the plot's two files at once (see :func:`~paci_cli.sweep.plot.plot_sweep`).
    """
    from paci_cli.sweep.plot import plot_sweep
    from paci_cli.sweep.results import summarize, write_summary

    summary = summarize(request.records, request.parameters, request.seed, request.extra)
    path = request.out / "summary.csv"
    write_summary(path, summary)
    files = [path]
    if summary:
        files += plot_sweep(summary, request.out / "execution_time", request.title, parallel)
    return summary, files


def _preload() -> None:
    """Import what the finish uses and draw once (in the helper, while the sweep starts)."""
    import scipy.special  # noqa: F401

    from paci_cli.sweep.plot import warm_up

    warm_up()


def _serve(conn: Connection, other_end: Connection) -> None:
    """The helper: preload, wait for one request, answer ("ok", outputs) or ("error", text)."""
    other_end.close()  # so that the sweep's end (even a kill) reads here as end of file
    with contextlib.suppress(ValueError):  # Ctrl-C ends the executions, not the finish
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(Exception):  # the finish then imports what it needs itself
        _preload()
    try:
        request = conn.recv()
    except (EOFError, OSError):  # the sweep ended without a finish (refused input, killed)
        return
    try:
        answer: tuple[str, Any] = ("ok", write_outputs(request, parallel=True))
    except Exception as exc:  # reported by the sweep's process, writing them again
        answer = ("error", f"{type(exc).__name__}: {exc}")
    with contextlib.suppress(OSError, ValueError):  # the sweep's process went away
        conn.send(answer)


class Finisher:
    """Writes a sweep's summary and plot; with ``early``, from a helper forked right away.

    Use it as a context manager around the sweep, so that the helper ends with it.

    Args:
        early: start the helper now (where processes can be forked).
    """

    def __init__(self, early: bool = True) -> None:
        self._conn: Connection | None = None
        self._process: Any = None
        self._asked = False
        if not early or "fork" not in multiprocessing.get_all_start_methods():
            return
        context = multiprocessing.get_context("fork")
        ours, theirs = context.Pipe()
        process = context.Process(
            target=_serve, args=(theirs, ours), name="paci-sweep-finish", daemon=True
        )
        try:
            process.start()
        except (OSError, AssertionError):  # no process to spare, or a daemon: it runs here
            ours.close()
            theirs.close()
            return
        theirs.close()
        self._conn, self._process = ours, process

    @property
    def helper(self) -> bool:
        """Whether a helper process is waiting for the finish."""
        return self._process is not None

    def finish(self, request: FinishRequest) -> Outputs:
        """Write summary.csv and the plot of ``request`` (in the helper, if there is one)."""
        conn = self._conn
        answer: tuple[str, Any] = ("lost", None)
        if conn is not None:
            try:
                self._asked = True
                conn.send(request)
                answer = conn.recv()
            except (EOFError, OSError):
                pass
            finally:
                self.close()
        if answer[0] == "ok":
            summary, files = answer[1]
            return summary, files
        return write_outputs(request)

    def close(self) -> None:
        """End the helper and reap it.

        Asked to finish, it exits after its answer (or, if this process stopped waiting, once
        its files are written); never asked, it has nothing to write and is killed at once
        (it may still be importing).
        """
        conn, process = self._conn, self._process
        self._conn = self._process = None
        if conn is not None:
            conn.close()
        if process is None:
            return
        if not self._asked:
            process.kill()
        process.join(timeout=60)
        if process.is_alive():
            process.kill()
            process.join()

    def __enter__(self) -> Finisher:
        """The finisher itself."""
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        """End the helper."""
        self.close()
