"""What every ``rollslip`` subcommand shares: option types, output-path checks and
the fault handler.

Faults
------
:func:`run_command` runs a subcommand's ``func(args)`` and turns every fault
into ONE line on stderr, ``rollslip <command>: error: <message>``, and exit
code 2 (``--debug`` prints the traceback first).  Ctrl-C prints
``rollslip <command>: interrupted`` and exits 130.  Argument errors are
answered by ``argparse`` itself (the subcommand's usage and exit code 2), and
an output path whose directory does not exist is refused *before* any work
(:func:`check_output_path`): nothing is created silently.
"""

from __future__ import annotations

import argparse
import math
import os
import sqlite3
import sys
import traceback
from typing import Any, Callable, TypeVar

from ..exact.warmup import kernel_cached
from ..model.errors import SolverError
from ..model.params import PARAM_FIELDS, DiskParams
from ..studies.outputs import check_output_path as _check_output_path
from .loading import add_loading_options, loading_from_args


__all__ = ["CommandError", "KNOWN_ERRORS", "run_command", "error_line", "positive_int",
           "non_negative_int", "int_at_least", "finite_float", "positive_float",
           "check_output_path", "figure_option", "param_fields", "add_param_options",
           "params_from_args"]


class CommandError(Exception):
    """A fault a subcommand reports itself, already worded for the user."""


#: Faults reported by their message alone.  Anything else is a bug: still one
#: line, with the exception type and a hint at ``--debug``.
KNOWN_ERRORS: tuple[type[BaseException], ...] = (
    CommandError, ValueError, OSError, SolverError, ImportError, sqlite3.Error)


def error_line(exc: BaseException) -> str:
    """The one-line message of ``exc`` (newlines folded, no traceback).

    Parameters
    ----------
    exc : BaseException

    Returns
    -------
    str
    """
    if isinstance(exc, OSError) and exc.strerror and exc.filename is not None:
        text = f"{exc.filename}: {exc.strerror}"
    else:
        text = str(exc) or type(exc).__name__
    if isinstance(exc, SolverError):
        text = f"{type(exc).__name__}: {text}"
    elif isinstance(exc, sqlite3.Error):
        text = f"sweep store: {text}"
    elif not isinstance(exc, KNOWN_ERRORS):
        text = f"unexpected {type(exc).__name__}: {text} (rerun with --debug for a traceback)"
    return " ".join(text.split())


def _compile_notice(name: str, args: argparse.Namespace) -> None:
    """Say once on stderr that the kernel is being compiled: the single-harmonic run
    loop (~20 s), and the harmonic-capable one (~30 s more) when the command's options
    ask for shear harmonics, a varying normal load, a load file or the loading
    strategies (a load file may hold neither: the notice then errs on the side of
    saying so)."""
    harm = any(getattr(args, a, None) for a in ("harmonics", "normal_harmonics", "load_file",
                                                  "loading"))
    if kernel_cached(harmonics=harm):
        return
    if kernel_cached():
        what = "the harmonic kernel (shear harmonics or a varying normal load; ~30 s"
    elif harm:
        what = ("the exact kernel and its harmonic run loop (the first run in this "
                "environment; ~50 s")
    else:
        what = ("the exact kernel (the first run in this environment; ~20 s, and ~30 s "
                "more the first time shear harmonics or a varying normal load are solved")
    print(f"rollslip {name}: compiling {what}; cached for later runs)", file=sys.stderr,
          flush=True)


def run_command(name: str, func: Callable[[argparse.Namespace], int], args: argparse.Namespace,
                debug: bool = False) -> int:
    """Run one subcommand under the common fault handling.

    Parameters
    ----------
    name : str
        The subcommand, for the message prefix ``rollslip <name>:``.
    func : callable
        ``func(args) -> int``, the subcommand.
    args : argparse.Namespace
    debug : bool
        Print the traceback of a fault before its one-line message.

    Returns
    -------
    int
        ``func``'s exit code; 2 after any fault, 130 after Ctrl-C.
    """
    try:
        _compile_notice(name, args)
        code = func(args)
    except KeyboardInterrupt:
        if debug:
            traceback.print_exc()
        print(f"\nrollslip {name}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of stdout went away (``rollslip ... | head``): stop quietly, and keep
        # the interpreter from complaining again when it flushes stdout at exit.
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 2
    except Exception as exc:  # noqa: BLE001 - every fault becomes one line, by design
        if debug:
            traceback.print_exc()
        print(f"rollslip {name}: error: {error_line(exc)}", file=sys.stderr)
        return 2
    return 0 if code is None else int(code)


# ---------------------------------------------------------------------- option types
_Num = TypeVar("_Num", int, float)


def _number(text: str, kind: type[_Num]) -> _Num:
    try:
        value = kind(text)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if kind is float and not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def int_at_least(lowest: int) -> Callable[[str], int]:
    """An ``argparse`` type: an integer ``>= lowest``.

    Parameters
    ----------
    lowest : int

    Returns
    -------
    callable
        ``type=`` for ``add_argument``; raises ``ArgumentTypeError`` otherwise.
    """
    def parse(text: str) -> int:
        value = _number(text, int)
        if value < lowest:
            raise argparse.ArgumentTypeError(f"expected an integer >= {lowest}, got {value}")
        return value
    parse.__name__ = f"int_at_least_{lowest}"
    return parse


#: ``argparse`` type: an integer ``>= 1`` (counts: points, periods, workers).
positive_int = int_at_least(1)
positive_int.__doc__ = "An ``argparse`` type: an integer ``>= 1``."

#: ``argparse`` type: an integer ``>= 0``.
non_negative_int = int_at_least(0)
non_negative_int.__doc__ = "An ``argparse`` type: an integer ``>= 0``."


def finite_float(text: str) -> float:
    """An ``argparse`` type: a finite float.

    Parameters
    ----------
    text : str

    Returns
    -------
    float

    Raises
    ------
    argparse.ArgumentTypeError
        For text that is not a number, or ``nan``/``inf``.
    """
    return _number(text, float)


def positive_float(text: str) -> float:
    """An ``argparse`` type: a finite float ``> 0``.

    Parameters
    ----------
    text : str

    Returns
    -------
    float

    Raises
    ------
    argparse.ArgumentTypeError
        For anything else.
    """
    value = _number(text, float)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return value


# ---------------------------------------------------------------------- output paths
def check_output_path(option: str, path: str | None, *, stdout_ok: bool = False,
                      dir_ok: bool = False) -> None:
    """Refuse an output path that cannot be written, before any work (the one
    rule of :func:`rollslip_analytic.studies.outputs.check_output_path`).

    Parameters
    ----------
    option : str
        The option that gave the path (``"--csv"``), for the message.
    path : str or None
        ``None`` (option not given) passes; ``"-"`` passes when ``stdout_ok``.
    stdout_ok : bool
        Whether ``-`` means standard output for this option.
    dir_ok : bool
        The path names an output directory, which the command may create (its
        parent must exist).

    Raises
    ------
    CommandError
        When the path's directory does not exist (it is never created), the
        path is a directory, or the directory is not writable.
    """
    try:
        _check_output_path(option, path, directory=dir_ok, stdout_ok=stdout_ok)
    except ValueError as err:
        raise CommandError(str(err)) from None


def figure_option(ap: argparse.ArgumentParser, what: str) -> None:
    """Add ``--figure PATH``: write ``what`` as PNG.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    what : str
        What the figure shows, for the help.
    """
    ap.add_argument("--figure", metavar="PATH", default=None,
                    help=f"write {what} as PNG (needs matplotlib; the directory must exist)")


# ---------------------------------------------------------------------- disk parameters
_PARAM_HELP = {"m": "mass [kg]", "R": "radius [m]", "k": "spring stiffness [N/m]",
               "c": "viscous damping [N s/m]", "L": "unstretched spring length [m]",
               "F": "forcing amplitude [N]", "omega": "forcing frequency [rad/s]",
               "mu_s": "static friction coefficient", "mu_k": "kinetic friction coefficient",
               "I": "moment of inertia [kg m^2]", "g": "gravity [m/s^2]"}


def param_fields() -> tuple[str, ...]:
    """The :class:`~rollslip_analytic.DiskParams` fields (``PARAM_FIELDS``).

    Returns
    -------
    tuple of str
    """
    return PARAM_FIELDS


def add_param_options(ap: argparse.ArgumentParser, skip: tuple[str, ...] = ()) -> None:
    """Add one ``--<field>`` option per :class:`~rollslip_analytic.DiskParams` field.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    skip : tuple of str
        Fields not to offer (e.g. the ones a sweep varies).

    Notes
    -----
    Defaults are :meth:`DiskParams.thesis` (``docs/model.md``, section 8),
    except ``I``, whose default ``None`` is the uniform disk ``m R^2 / 2`` of
    whatever ``m`` and ``R`` are given.
    """
    thesis = DiskParams.thesis().to_dict()
    g = ap.add_argument_group("disk parameters (SI units; defaults: the thesis's set)")
    for name in param_fields():
        if name in skip:
            continue
        flag = "--" + name.replace("_", "-")
        if name == "I":
            g.add_argument(flag, dest=name, type=finite_float, default=None,
                           help=f"{_PARAM_HELP[name]} (default: uniform disk m R^2/2)")
        elif name == "F":       # None until resolved: a --load file may set it (loading.py)
            g.add_argument(flag, dest=name, type=finite_float, default=None,
                           help=f"{_PARAM_HELP[name]} (default {thesis[name]:g}, or the "
                                f"--load file's F)")
        else:
            g.add_argument(flag, dest=name, type=finite_float, default=thesis[name],
                           help=f"{_PARAM_HELP.get(name, name)} (default {thesis[name]:g})")
    add_loading_options(ap)


def params_from_args(args: argparse.Namespace, **fixed: float) -> DiskParams:
    """The :class:`~rollslip_analytic.DiskParams` of the options of :func:`add_param_options`.

    Parameters
    ----------
    args : argparse.Namespace
    **fixed : float
        Values for the skipped fields.

    Returns
    -------
    DiskParams

    Raises
    ------
    ValueError
        From :class:`DiskParams`, naming the field and its value; for a bad
        ``--load`` file (:mod:`.loading`).
    """
    values: dict[str, Any] = {name: getattr(args, name) for name in param_fields()
                              if name not in fixed}
    loading = loading_from_args(args)
    if "F" in values:
        if "F" in loading and values["F"] is not None:
            raise ValueError(f"F is given both in --load {args.load_file} and as --F")
        if values["F"] is None:
            values["F"] = loading.pop("F", DiskParams.thesis().F)
    loading.pop("F", None)
    values.update(fixed)
    return DiskParams(**values, **loading)
