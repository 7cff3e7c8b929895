"""Where a benchmark result comes from: machine, load, commit, command; and its output folder.

Every file the benchmark writes states the commit of the package's checkout
(``git rev-parse HEAD``, or ``"unknown"`` outside a git checkout), the files
of the package modified against it, and the command that produced it, so a
committed result can be traced and regenerated.

Output folder rule (the same for the whole ``rollslip`` command line): the one
output folder of a command (named by the user, or the command's documented
default) is created if it is missing, but its parent must exist; a path that
exists and is not a directory is an error.  An output *file* needs an existing
parent folder.  Nothing else is created.
"""

from __future__ import annotations

import datetime
import os
import platform
import time
from typing import Any, Callable

import numpy as np

# the generic provenance helpers live in studies/ (which may not import bench/); they
# are re-exported here for the benchmark's modules and scripts
from ..studies.outputs import check_output_path
from ..studies.provenance import command_line, git_commit, modified_files

__all__ = ["loadavg", "timed", "git_commit", "modified_files", "command_line", "machine_info",
           "check_out_dir", "make_out_dir", "check_out_file", "json_default"]


def loadavg() -> list[float] | None:
    """The 1, 5 and 15-minute load averages, or ``None`` where the OS has none.

    Returns
    -------
    list of 3 floats or None
    """
    try:
        return list(os.getloadavg())
    except (OSError, AttributeError):
        return None


def timed(fn: Callable[[], Any], repeats: int, budget: float,
          force: bool = False) -> tuple[Any, list[float], list[float]]:
    """Run ``fn`` up to ``repeats`` times and time every run.

    Parameters
    ----------
    fn : callable
        Called without arguments.
    repeats : int
        Largest number of runs (at least one run is made).
    budget : float
        Stop once the cumulative wall time exceeds this [s] ...
    force : bool
        ... unless ``force``: then all ``repeats`` runs are made.

    Returns
    -------
    result
        What the last run returned.
    walls, cpus : list of float
        Wall time (``time.perf_counter``) and CPU time (``time.process_time``)
        of every run [s].
    """
    walls, cpus = [], []
    out = None
    for _ in range(max(1, repeats)):
        c0 = time.process_time()
        w0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
        if not force and sum(walls) > budget:
            break
    return out, walls, cpus


def machine_info() -> dict:
    """Date, versions, platform, core count and load average at the call.

    Returns
    -------
    dict
        ``date`` (ISO, local time), ``python``, ``numpy``, ``scipy``,
        ``rollslip_analytic``, ``platform``, ``machine``, ``cpu_count``,
        ``load_start``.
    """
    import scipy

    from .._version import __version__
    return {"date": datetime.datetime.now().isoformat(timespec="seconds"),
            "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "rollslip_analytic": __version__,
            "platform": platform.platform(), "machine": platform.machine(),
            "cpu_count": os.cpu_count(), "load_start": loadavg()}


def check_out_dir(path: str) -> None:
    """Check an output folder before any work (see the module docstring's rule).

    Parameters
    ----------
    path : str
        The output folder.

    Raises
    ------
    ValueError
        If ``path`` exists and is not a directory, or its parent folder does not
        exist; the message names the path.
    """
    check_output_path("output directory", path, directory=True)


def check_out_file(path: str) -> None:
    """Check an output file path before any work: its folder must exist.

    Parameters
    ----------
    path : str
        The file to be written.

    Raises
    ------
    ValueError
        If ``path`` is an existing directory or its parent folder does not
        exist; the message names the path.
    """
    check_output_path("output file", path)


def make_out_dir(path: str) -> None:
    """Create the output folder if it is missing (its parent must exist).

    Parameters
    ----------
    path : str

    Raises
    ------
    ValueError
        As :func:`check_out_dir`.
    OSError
        If the folder cannot be created.
    """
    check_out_dir(path)
    if not os.path.isdir(path):
        os.mkdir(path)


def json_default(o: Any) -> Any:
    """``json.dump`` hook for NumPy scalars and arrays.

    Parameters
    ----------
    o : object

    Returns
    -------
    int, float, bool or list

    Raises
    ------
    TypeError
        For anything else.
    """
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
