"""The single error boundary: exceptions to exit codes (DESIGN §1), pipes and signals.

Besides paci's own errors: faults of the environment (a full disk, a read-only folder, an
output name that is a folder) are user errors with a sentence (exit 1); writing to a closed
pipe ends quietly with 141, as CLI tools do; SIGTERM behaves like Ctrl-C (exit 130, outputs
so far kept valid). Crash logs get unique names, so two crashes never overwrite each other.
"""

from __future__ import annotations

import contextlib
import errno
import functools
import os
import signal
import sys
import tempfile
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn, ParamSpec, TypeVar

import typer

from paci_cli.errors import PaciError, UserError

P = ParamSpec("P")
R = TypeVar("R")

EXIT_OK = 0
EXIT_USER = 1
EXIT_USAGE = 2
EXIT_INTERNAL = 3
EXIT_FAILSAFE = 4
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141

ENVIRONMENT_ERRNOS = frozenset(
    {
        errno.ENOSPC,
        errno.EDQUOT,
        errno.EROFS,
        errno.EACCES,
        errno.EPERM,
        errno.EISDIR,
        errno.ENOTDIR,
        errno.ENAMETOOLONG,
        errno.ENOENT,
        errno.EEXIST,
        errno.EMFILE,
        errno.ELOOP,
    }
)
"""OS errors that are faults of the environment (exit 1 with a sentence), not bugs."""


def _crash_log() -> Path | None:
    try:
        folder = Path(tempfile.gettempdir()) / "paci"
        folder.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(
            prefix=f"crash-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}-",
            suffix=".log",
            dir=folder,
        )
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(traceback.format_exc())
        return Path(name)
    except OSError:
        return None


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that flushing at exit cannot raise again."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def _environment_message(exc: OSError) -> str:
    from paci_cli.io import describe_os_error

    where = f"{exc.filename}: " if exc.filename else ""
    return f"error: {where}{describe_os_error(exc)}"


def boundary(func: Callable[P, R]) -> Callable[P, R]:
    """Run a command; map paci errors, faults, Ctrl-C and crashes to the documented codes."""

    @functools.wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return func(*args, **kwargs)
        except typer.Exit:
            raise
        except UserError as exc:
            for diagnostic in exc.diagnostics:
                print(diagnostic.format_text(), file=sys.stderr)
            if not exc.diagnostics:
                print(f"error: {exc}", file=sys.stderr)
            raise typer.Exit(exc.exit_code) from None
        except PaciError as exc:
            print(f"error: {exc}", file=sys.stderr)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            print("interrupted", file=sys.stderr)
            raise typer.Exit(EXIT_INTERRUPTED) from None
        except BrokenPipeError:
            _silence_stdout()
            raise typer.Exit(EXIT_BROKEN_PIPE) from None
        except OSError as exc:
            if exc.errno not in ENVIRONMENT_ERRNOS:
                _internal(exc)
            print(_environment_message(exc), file=sys.stderr)
            raise typer.Exit(EXIT_USER) from None
        except (Exception, RecursionError) as exc:
            _internal(exc)

    return wrapper


def _internal(exc: BaseException) -> NoReturn:
    log = _crash_log()
    where = f"traceback in {log}" if log is not None else "the traceback could not be saved"
    print(f"internal error: {type(exc).__name__}: {exc} ({where})", file=sys.stderr)
    raise typer.Exit(EXIT_INTERNAL) from None


def _importing(frame: Any) -> bool:
    """True when the interrupted code is inside an ``import`` (of a module or a library)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _interrupt(signum: int, frame: Any) -> None:
    """Ctrl-C and SIGTERM: KeyboardInterrupt, so a command ends cleanly and keeps its outputs.

    Inside an import it ends the program at once instead: an exception raised in the middle
    of importing a compiled library (numpy, pinocchio) can crash the interpreter. Outputs are
    safe either way (a run directory is replaced whole or not at all).
    """
    if _importing(frame):
        from paci_cli.io import remove_staging

        remove_staging()
        with contextlib.suppress(OSError):
            os.write(2, b"interrupted\n")
        os._exit(EXIT_INTERRUPTED)
    raise KeyboardInterrupt


def main(app: Callable[..., Any]) -> None:
    """Run the typer ``app`` as the ``paci`` command: signals, pipes and the exit code.

    SIGTERM acts like Ctrl-C (see :func:`_interrupt`). Output still buffered when the command ends
    is flushed here, so a reader that closed the pipe (``| head -1``) ends the command quietly.
    """
    signal.signal(signal.SIGINT, _interrupt)
    signal.signal(signal.SIGTERM, _interrupt)
    code: Any = 0
    try:
        app()
    except SystemExit as exc:
        code = exc.code
    except KeyboardInterrupt:  # outside a command (option parsing, completion)
        print("interrupted", file=sys.stderr)
        code = EXIT_INTERRUPTED
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        code = EXIT_BROKEN_PIPE
    except (OSError, ValueError):
        code = code or EXIT_USER
    if code == EXIT_INTERRUPTED:
        # leave at once: interpreter teardown after an interrupted import of the compiled
        # libraries can crash; every output was already finished or discarded
        with_stderr_flushed()
        os._exit(EXIT_INTERRUPTED)
    sys.exit(code)


def with_stderr_flushed() -> None:
    """Flush stderr, ignoring a closed one."""
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.flush()
