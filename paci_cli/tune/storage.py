"""Where a study lives: Optuna's RDB storage (SQLite by default, any SQLAlchemy URL).

A study records, with its trials, the settings it was made with (``paci_config``: plan,
segments, human, space, objectives, constraints, seeds, sampler), so that running the same
command again continues it, and a command with other settings is refused instead of mixing
two studies. Each trial records its owner (host, process id and start time): a RUNNING
trial whose owner process is gone (Ctrl-C, SIGKILL, a crash) is an orphan, re-run under its
own number with its own parameters, so nothing is lost and nothing is run twice.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.errors import Diagnostic, UserError

if TYPE_CHECKING:
    import optuna

DEFAULT_STORAGE = "sqlite:///tune.db"
"""The study's storage when ``--study`` is not given."""

CONFIG_KEY = "paci_config"
OWNER_KEY = "paci_owner"


def study_error(message: str, hint: str | None = None) -> UserError:
    """A ``tune-study`` error at the ``--study`` option."""
    return UserError(message, [Diagnostic("--study", 0, 0, "tune-study", message, hint)])


def storage_url(text: str) -> str:
    """The SQLAlchemy URL of ``--study``: a URL as given, or a SQLite file's path as one."""
    if "://" in text:
        return text
    return f"sqlite:///{Path(text).expanduser()}"


@contextmanager
def quiet() -> Iterator[None]:
    """Optuna without its INFO log lines and experimental-feature warnings."""
    import warnings

    import optuna

    level = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            yield
    finally:
        optuna.logging.set_verbosity(level)


def open_storage(text: str) -> Any:
    """The RDB storage at ``text`` (created when missing).

    Raises:
        UserError: a URL SQLAlchemy cannot open, or a database it cannot reach.
    """
    import optuna

    url = storage_url(text)
    if url.startswith("sqlite:///"):
        folder = Path(url.removeprefix("sqlite:///")).parent
        if not folder.is_dir():
            raise study_error(f"--study {text}: no folder {folder}")
    try:
        return optuna.storages.RDBStorage(url, engine_kwargs=_engine_kwargs(url))
    except Exception as exc:  # SQLAlchemy's and the drivers' errors: one sentence
        raise study_error(
            f"--study {text}: cannot open the study storage ({type(exc).__name__}: {exc})",
            "give sqlite:///FILE.db or a SQLAlchemy URL such as postgresql://user@host/db",
        ) from None


def _engine_kwargs(url: str) -> dict[str, Any]:
    if url.startswith("sqlite"):
        return {"connect_args": {"timeout": 60}}
    return {}


def load_study(text: str, name: str) -> optuna.Study:
    """An existing study of the storage at ``text``.

    Raises:
        UserError: no such storage or study (naming the studies the storage has).
    """
    import optuna

    url = storage_url(text)
    if url.startswith("sqlite:///") and not Path(url.removeprefix("sqlite:///")).is_file():
        raise study_error(f"--study {text}: no such database file")
    storage = open_storage(text)
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    if name not in names:
        raise study_error(
            f"--study {text}: no study named {name!r}",
            f"studies there: {', '.join(names)}" if names else "the storage holds no study",
        )
    with quiet():
        return optuna.load_study(study_name=name, storage=storage)


def owner() -> dict[str, Any]:
    """This process as a trial's owner: host, pid and the process's start time [clock ticks]."""
    return {"host": socket.gethostname(), "pid": os.getpid(), "start": _start_time(os.getpid())}


def _start_time(pid: int) -> int | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text(encoding="ascii")
    except OSError:
        return None
    return int(text.rsplit(")", 1)[1].split()[19])


def is_orphan(record: Any) -> bool:
    """Whether a RUNNING trial's owner (as recorded) is a process of this host that is gone."""
    if not isinstance(record, dict) or record.get("host") != socket.gethostname():
        return False
    pid = int(record.get("pid", 0))
    if pid <= 0:
        return False
    if pid == os.getpid():
        return True  # an earlier call in this very process (library use) left it
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    started = record.get("start")
    return started is not None and _start_time(pid) != started  # the pid was reused
