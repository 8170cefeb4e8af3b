"""The single error boundary: exceptions to exit codes (DESIGN §1)."""

from __future__ import annotations

import functools
import sys
import tempfile
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import ParamSpec, TypeVar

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


def _crash_log() -> Path:
    folder = Path(tempfile.gettempdir()) / "paci"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"crash-{time.strftime('%Y%m%d-%H%M%S')}.log"
    path.write_text(traceback.format_exc(), encoding="utf-8")
    return path


def boundary(func: Callable[P, R]) -> Callable[P, R]:
    """Run a command; map paci errors, Ctrl-C and crashes to the documented exit codes."""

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
        except Exception as exc:
            log = _crash_log()
            print(
                f"internal error: {type(exc).__name__}: {exc} (traceback in {log})",
                file=sys.stderr,
            )
            raise typer.Exit(EXIT_INTERNAL) from None

    return wrapper
