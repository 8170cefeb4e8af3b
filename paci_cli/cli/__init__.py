"""The command-line interface: one thin module per command over :mod:`paci_cli.api`.

When this package is imported by the ``paci`` program itself (not by a script or a test),
Ctrl-C or SIGTERM while the modules still import ends it at once with exit 130 and the word
``interrupted`` (no traceback, no crash of a half-imported compiled library);
:func:`paci_cli.cli.boundary.main` installs the handlers a running command uses.
"""

import os as _os
import signal as _signal
import sys as _sys


def _interrupted_during_startup(signum: int, frame: object) -> None:
    try:
        _os.write(2, b"interrupted\n")
    finally:
        _os._exit(130)


if _sys.argv and _os.path.basename(_sys.argv[0]) in ("paci", "__main__.py"):
    _signal.signal(_signal.SIGINT, _interrupted_during_startup)
    _signal.signal(_signal.SIGTERM, _interrupted_during_startup)
