"""The loading options every ``rollslip`` command with disk parameters takes.

Beyond the single sinusoid ``F sin(omega t)`` (``docs/model.md`` section 1):

``--F-mean X``
    a constant shear force (preload) [N];
``--harmonic J A PHI`` (repeatable)
    a shear harmonic ``A sin(J omega t + PHI)``;
``--N-mean X``
    the mean normal load [N] (default ``m g``);
``--normal-harmonic J B PSI`` (repeatable)
    a normal-load harmonic ``B sin(J omega t + PSI)``;
``--load FILE``
    the same four fields from a JSON file (or TOML, ``.toml``, on Python 3.11+):
    ``{"F_mean": 0.0005, "harmonics": [[2, 0.001, 0.3]], "N_mean": 9.81,
    "normal_harmonics": [[2, 1.5, 0.0]]}``, every key optional, and ``F`` too (the
    amplitude of ``F sin(omega t)``: 0 when a ``j = 1`` harmonic takes its place).  A
    field given both in the file and as an option is refused.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..model.params import LOAD_FIELDS

__all__ = ["add_loading_options", "loading_from_args"]

_FLAGS = {"F_mean": "--F-mean", "harmonics": "--harmonic", "N_mean": "--N-mean",
          "normal_harmonics": "--normal-harmonic"}


def _triple(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def add_loading_options(ap: argparse.ArgumentParser) -> None:
    """Add the loading options (module docstring) to ``ap``.

    Parameters
    ----------
    ap : argparse.ArgumentParser
    """
    g = ap.add_argument_group("loading beyond F sin(omega t) (docs/model.md section 1)")
    g.add_argument("--F-mean", dest="F_mean", type=_triple, default=None,
                   help="constant shear force (preload) [N] (default 0)")
    g.add_argument("--harmonic", dest="harmonics", nargs=3, action="append", type=_triple,
                   metavar=("J", "A", "PHI"), default=None,
                   help="a shear harmonic A sin(J omega t + PHI) [N, rad]; repeatable")
    g.add_argument("--N-mean", dest="N_mean", type=_triple, default=None,
                   help="mean normal load [N] (default m g)")
    g.add_argument("--normal-harmonic", dest="normal_harmonics", nargs=3, action="append",
                   type=_triple, metavar=("J", "B", "PSI"), default=None,
                   help="a normal-load harmonic B sin(J omega t + PSI) [N, rad]; repeatable")
    g.add_argument("--load", dest="load_file", default=None, metavar="FILE",
                   help="the loading fields from a JSON (or .toml) file: F_mean, harmonics, "
                        "N_mean, normal_harmonics")


def _read_file(path: str) -> dict[str, Any]:
    p = Path(path)
    text = p.read_text()             # OSError: one line from the fault handler
    if p.suffix.lower() == ".toml":
        try:
            import tomllib
        except ImportError:          # Python 3.10
            raise ValueError(f"--load {path}: TOML needs Python 3.11 or newer; "
                             "use a JSON file") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise ValueError(f"--load {path}: not valid TOML ({err})") from None
    else:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise ValueError(f"--load {path}: not valid JSON ({err})") from None
    if not isinstance(data, dict):
        raise ValueError(f"--load {path}: expected an object of loading fields, "
                         f"got {type(data).__name__}")
    unknown = sorted(set(data) - set(LOAD_FIELDS) - {"F"})
    if unknown:
        raise ValueError(f"--load {path}: unknown field(s) {', '.join(unknown)}; "
                         f"known: F, {', '.join(LOAD_FIELDS)}")
    return data


def _harmonics(rows: list) -> list:
    out = []
    for j, a, ph in rows:
        if float(j) != int(j):
            raise ValueError(f"the harmonic number J must be an integer, got {j!r}")
        out.append((int(j), a, ph))
    return out


def loading_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """The loading fields of the options, for ``DiskParams(**fields)``.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    dict
        Only the fields given (so the default, single-harmonic model is untouched).

    Raises
    ------
    ValueError
        For an unreadable or malformed ``--load`` file, and a field given twice.
    OSError
        When the file cannot be read.
    """
    out: dict[str, Any] = {}
    path = getattr(args, "load_file", None)
    if path is not None:
        out.update(_read_file(path))
    for name in LOAD_FIELDS:
        value = getattr(args, name, None)
        if value is None:
            continue
        if name in out:
            raise ValueError(f"{name} is given both in --load {path} and as {_FLAGS[name]}")
        out[name] = _harmonics(value) if name.endswith("harmonics") else value
    return out
