"""File input and output that faults cannot corrupt.

Output is atomic: a reader never sees a half-written file, and a failed write (full disk,
read-only folder, the name is a folder) leaves nothing behind and raises :class:`OutputError`
with a sentence. Input is bounded: :func:`read_bytes_bounded` reads regular files only, at most
a given number of bytes, so ``/dev/zero`` or a FIFO cannot exhaust memory or block.
"""

from __future__ import annotations

import errno
import os
import shutil
import stat
import tempfile
from pathlib import Path

from paci_cli.errors import UserError


class OutputError(UserError):
    """An output could not be written (disk full, permission, a folder in the way)."""


class InputError(Exception):
    """A file could not be read; ``reason`` says why in words, ``code`` is a diagnostic code."""

    def __init__(self, code: str, reason: str) -> None:
        super().__init__(reason)
        self.code = code
        self.reason = reason


_REASONS = {
    errno.ENOSPC: "the disk is full",
    errno.EDQUOT: "the disk quota is exhausted",
    errno.EROFS: "the file system is read-only",
    errno.EACCES: "permission denied",
    errno.EPERM: "permission denied",
    errno.EISDIR: "it is a folder",
    errno.ENOTDIR: "a part of the path is not a folder",
    errno.ENAMETOOLONG: "the name is too long",
    errno.ENOENT: "its folder does not exist",
}


STAGING: set[Path] = set()
"""Staging folders of unfinished outputs; removed if the program must end at once."""


def remove_staging() -> None:
    """Remove every unfinished output's staging folder (before an immediate exit)."""
    for folder in list(STAGING):
        shutil.rmtree(folder, ignore_errors=True)
        STAGING.discard(folder)


def describe_os_error(exc: OSError) -> str:
    """A short sentence for an OS error (``the disk is full``)."""
    reason = _REASONS.get(exc.errno or 0)
    return reason if reason is not None else (exc.strerror or str(exc))


def output_error(path: Path, exc: OSError) -> OutputError:
    """The user error for a failed write of ``path``."""
    return OutputError(f"cannot write {path}: {describe_os_error(exc)}")


def check_output_file(path: Path) -> None:
    """Refuse an output file name that is a folder or has a NUL byte, before any work.

    Raises:
        OutputError: the name cannot be a file.
    """
    if "\x00" in str(path):
        raise OutputError(f"cannot write {path!r}: the name contains a NUL byte")
    if path.is_dir():
        raise OutputError(f"cannot write {path}: it is a folder; give a file name")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename.

    Raises:
        OutputError: the file could not be written; nothing is left behind.
    """
    check_output_file(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise output_error(path, exc) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise output_error(path, exc) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux ``renameat2(RENAME_EXCHANGE)``); False if unsupported."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    result = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    if result == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(code, os.strerror(code), str(b))


def atomic_replace_dir(staging: Path, target: Path) -> None:
    """Put the finished folder ``staging`` in the place of ``target`` at once.

    An existing ``target`` folder is swapped with ``staging`` in one atomic exchange (where the
    system has none: renamed aside first, then replaced), and removed only afterwards, so at
    every moment ``target`` is the old folder or the new one, never a mix.

    Raises:
        OutputError: the rename failed; ``target`` is unchanged.
    """
    try:
        if target.is_symlink() or (target.exists() and not target.is_dir()):
            raise OutputError(f"cannot write {target}: it exists and is not a folder")
        if not target.exists():
            os.replace(staging, target)
            return
        if _exchange(staging, target):
            shutil.rmtree(staging, ignore_errors=True)  # now holds the old folder
            return
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
        os.replace(target, old / target.name)
        try:
            os.replace(staging, target)
        except OSError:
            os.replace(old / target.name, target)
            raise
        finally:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as exc:
        raise output_error(target, exc) from None


def read_bytes_bounded(path: Path, max_bytes: int) -> bytes:
    """Read a regular file of at most ``max_bytes`` bytes.

    Raises:
        InputError: the file is missing, not a regular file, unreadable or too large.
    """
    text = str(path)
    if "\x00" in text:
        raise InputError("file-not-found", "the file name contains a NUL byte")
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise InputError("file-not-found", "no such file") from None
    except (OSError, ValueError) as exc:
        reason = describe_os_error(exc) if isinstance(exc, OSError) else str(exc)
        raise InputError("file-not-found", f"cannot read it: {reason}") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError("file-not-found", "it is a folder, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError("file-not-found", "it is not a regular file (a device or a pipe)")
    if info.st_size > max_bytes:
        raise InputError(
            "file-too-large", f"the file has {info.st_size} bytes; paci reads at most {max_bytes}"
        )
    try:
        with open(path, "rb") as handle:
            data = handle.read(max_bytes + 1)
    except OSError as exc:
        raise InputError("file-not-found", f"cannot read it: {describe_os_error(exc)}") from None
    if len(data) > max_bytes:
        raise InputError("file-too-large", f"the file has more than {max_bytes} bytes")
    return data
