"""The one rule for output paths, checked before any work.

Every writer of the package (the CLI, the benchmark, the figures) checks its
output paths with :func:`check_output_path` before it computes anything: a
missing parent directory is an error and is never created silently; the only
folder ever created is one the caller names as an output *directory*, and only
when its parent exists.
"""

from __future__ import annotations

import os

__all__ = ["check_output_path", "make_output_dir"]


def check_output_path(label: str, path: str | None, *, directory: bool = False,
                      stdout_ok: bool = False) -> None:
    """Refuse an output path that cannot be written, before any work.

    Parameters
    ----------
    label : str
        What gave the path (an option such as ``"--csv"``, or ``"output file"``),
        for the message.
    path : str or None
        ``None`` (nothing to write) passes; ``"-"`` passes when ``stdout_ok``.
    directory : bool
        The path names an output directory: an existing directory passes, an
        existing file does not, and a missing one may be created by the caller
        (its parent must exist).  Otherwise the path names a file, which must
        not be a directory.
    stdout_ok : bool
        Whether ``-`` means standard output.

    Raises
    ------
    ValueError
        Naming ``label`` and ``path``: an empty path, a missing parent
        directory, a file where a directory is wanted (or the reverse), or a
        directory that is not writable.
    """
    if path is None or (stdout_ok and path == "-"):
        return
    if path == "":
        raise ValueError(f"{label}: empty path")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ValueError(f"{label} {path}: the directory {parent} does not exist "
                         "(it is not created; make it first)")
    if directory:
        if os.path.exists(path) and not os.path.isdir(path):
            raise ValueError(f"{label} {path}: exists and is not a directory")
    elif os.path.isdir(path):
        raise ValueError(f"{label} {path}: is a directory, not a file")
    target = path if os.path.isdir(path) else parent
    if not os.access(target, os.W_OK):
        raise ValueError(f"{label} {path}: the directory {target} is not writable")


def make_output_dir(out_dir: str) -> None:
    """Create the output directory ``out_dir`` itself if it is missing, never its parents.

    Raises
    ------
    NotADirectoryError
        If ``out_dir`` exists and is not a directory.
    FileNotFoundError
        If its parent directory does not exist.
    """
    if os.path.isdir(out_dir):
        return
    if os.path.exists(out_dir):
        raise NotADirectoryError(f"{out_dir} exists and is not a directory")
    parent = os.path.dirname(os.path.abspath(out_dir))
    if not os.path.isdir(parent):
        raise FileNotFoundError(f"the parent directory {parent} of {out_dir} does not exist")
    os.mkdir(out_dir)
