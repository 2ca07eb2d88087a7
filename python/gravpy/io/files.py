"""Reading and writing whole files with one-line errors, and the one atomic writer behind every
file gravpy writes.

A file is written to a temporary file in the same folder, flushed to disk, then renamed over
the target (:func:`os.replace` is atomic within one file system); a symbolic link is written
through to the file it names, and stays a link. A write that fails (disk
full, a file-size limit, a read-only folder, Ctrl-C) leaves the previous file byte for byte,
and the temporary file is removed. A file that cannot be read or written gives a
``ValueError`` naming it and the reason (:class:`~gravpy.errors.InputFileError` or
:class:`~gravpy.errors.OutputFileError`), never a traceback from the OS layer.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Iterator, Optional, Sequence, Union
from ..errors import InputFileError, OutputFileError

__all__ = ["atomic_path", "read_text", "same_file_as", "write_bytes", "write_text"]

PathLike = Union[str, Path]

#: Largest input file read (a setup, sweep or measurement file is kilobytes).
MAX_INPUT_BYTES = 64 << 20


def read_text(path: PathLike, what: str) -> str:
    """The UTF-8 text of a file.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is, for the error message (``"setup file"``, ``"sweep file"``, ...).

    Returns
    -------
    str
        Its text. A file that cannot be read, or is not UTF-8, raises ``ValueError`` naming
        ``what`` and the path.
    """
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            data = fh.read(MAX_INPUT_BYTES + 1)  # bounded: /dev/zero or a huge file ends here
    except OSError as e:
        raise InputFileError(f"{what} {p}: cannot read it ({e.strerror or e})") from None
    if len(data) > MAX_INPUT_BYTES:
        raise InputFileError(f"{what} {p}: larger than {MAX_INPUT_BYTES >> 20} MiB, the most gravpy reads")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputFileError(f"{what} {p}: not UTF-8 text") from None
    # Universal newlines, as text-mode open() reads them.
    return text.replace("\r\n", "\n").replace("\r", "\n")


def _cannot_write(what: str, path: PathLike, e: OSError) -> OutputFileError:
    return OutputFileError(f"{what} {path}: cannot write it ({e.strerror or e})")


@contextlib.contextmanager
def atomic_path(path: PathLike, *, what: str = "--out") -> Iterator[Path]:
    """A temporary path in the target's folder, renamed onto ``path`` when the block succeeds.

    The temporary file keeps the target's suffix (so a writer that picks its format by the
    suffix, like ``Figure.savefig``, picks the same one) and is created with the usual
    permissions (0666 less the umask). On any exception, ``KeyboardInterrupt`` included, it is
    removed and the target is untouched.

    Parameters
    ----------
    path : str or Path
        The file to write.
    what : str
        What names the file in an error (``"--out"``, ``"sweep file"``, ...).

    Yields
    ------
    Path
        Where to write; the block writes the whole file there.

    Raises
    ------
    gravpy.errors.OutputFileError
        ``{what} PATH: cannot write it (reason)`` when the file cannot be written, or
        ``{what} PATH: is a folder, not a file``.
    """
    target = Path(path)
    if target.is_dir():
        raise OutputFileError(f"{what} {path}: is a folder, not a file")
    if target.is_symlink():
        # Written through to the file the link names, as editors do: the temporary file goes
        # beside that file (the rename stays within its file system) and replaces it, so the
        # link itself is kept. A dangling link creates the file it names.
        target = Path(os.path.realpath(target))
        if target.is_dir():
            raise OutputFileError(f"{what} {path}: is a folder, not a file")
    tmp = target.with_name(f".{target.stem}.{os.urandom(4).hex()}.tmp{target.suffix}")
    try:
        # O_EXCL: never follow or reuse an existing entry; 0o666 & ~umask as open() would.
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as e:
        raise _cannot_write(what, path, e) from None
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except OSError as e:
        _remove(tmp)
        raise _cannot_write(what, path, e) from None
    except BaseException:
        _remove(tmp)
        raise
    _fsync_folder(target.parent)


def _remove(p: Path) -> None:
    with contextlib.suppress(OSError):
        p.unlink()


def _fsync_folder(folder: Path) -> None:
    # The rename itself reaches the disk only with the folder's entry; best effort.
    with contextlib.suppress(OSError):
        fd = os.open(folder if str(folder) else ".", os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def write_text(path: PathLike, text: str, *, newline: Optional[str] = None, what: str = "--out") -> None:
    """Write ``text`` to a file, atomically (UTF-8).

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its whole content.
    newline : str, optional
        As :func:`open` (``""`` keeps the ``\\r\\n`` of CSV rows as they are).
    what : str
        What names the file in an error.

    Raises
    ------
    ValueError
        ``{what} PATH: cannot write it (reason)`` when the file cannot be written; the
        previous file, if any, is intact.
    """
    with atomic_path(path, what=what) as tmp:
        with open(tmp, "w", encoding="utf-8", newline=newline) as fh:
            fh.write(text)


def write_bytes(path: PathLike, data: bytes, *, what: str = "--out") -> None:
    """Write ``data`` to a file, atomically (as :func:`write_text`)."""
    with atomic_path(path, what=what) as tmp:
        tmp.write_bytes(data)


def same_file_as(out: PathLike, inputs: Sequence[PathLike]) -> Optional[str]:
    """The first of ``inputs`` that ``out`` is (the same path after resolving symlinks and
    ``..``, or the same file by device and inode, e.g. a hard link), or ``None``.

    Parameters
    ----------
    out : str or Path
        The file a command would write.
    inputs : sequence of str or Path
        The files it reads.

    Returns
    -------
    str or None
        The input, as given.
    """
    real = os.path.realpath(out)
    for i in inputs:
        if os.path.realpath(i) == real:
            return str(i)
        with contextlib.suppress(OSError):
            if os.path.samefile(i, out):
                return str(i)
    return None
