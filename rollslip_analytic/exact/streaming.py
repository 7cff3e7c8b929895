"""Segments streamed to disk: a ``keep=`` sink for runs too long to hold in memory.

``solve(params, t_end, keep=SegmentSink(folder))`` hands every chunk of
segments to the sink as it is computed (the returned solution keeps only the
last segment); the sink writes each chunk to ``folder/chunk_NNNNNN.npz`` (the
columns of a :class:`~rollslip_analytic.solution.SegmentTable`, uncompressed).
:meth:`SegmentSink.solution` (or :func:`load_segments`) joins them again into an
evaluable :class:`~rollslip_analytic.solution.Solution`, bit for bit the one
``keep="all"`` would have returned; :meth:`SegmentSink.chunks` reads them one at
a time.
"""

from __future__ import annotations

import os
import pathlib
from typing import Iterator

import numpy as np

from ..model.params import DiskParams
from ..solution import SegmentTable, Solution
from .table_dense import CLOSED_FORM

__all__ = ["SegmentSink", "load_segments"]

_COLUMNS = ("t_start", "t_end", "regime", "end_reason", "y_start", "y_end", "coef")


class SegmentSink:
    """A ``keep=`` callable of :func:`~rollslip_analytic.solve` that writes the
    segments to a folder, chunk by chunk.

    Parameters
    ----------
    folder : str or path-like
        Created if missing; it must not already hold chunk files (``ValueError``).
    """

    def __init__(self, folder: str | os.PathLike) -> None:
        self.folder = pathlib.Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f"folder must be a directory, got the file {str(self.folder)!r}")
        self.folder.mkdir(parents=True, exist_ok=True)
        if any(self.folder.glob("chunk_*.npz")):
            raise ValueError(f"folder {str(self.folder)!r} already holds segment chunks: "
                             f"use an empty folder")
        self.n_chunks = 0
        self.n_segments = 0

    def __call__(self, chunk: dict[str, np.ndarray]) -> None:
        """Write one chunk (the dict of columns ``solve`` passes)."""
        if not chunk["t_start"].size:
            return
        path = self.folder / f"chunk_{self.n_chunks:06d}.npz"
        np.savez(path, **{k: chunk[k] for k in _COLUMNS})
        self.n_chunks += 1
        self.n_segments += int(chunk["t_start"].size)

    def chunks(self) -> Iterator[dict[str, np.ndarray]]:
        """The chunks written so far, in time order (one in memory at a time)."""
        for path in sorted(self.folder.glob("chunk_*.npz")):
            with np.load(path) as data:
                yield {k: data[k] for k in _COLUMNS}

    def solution(self, params: DiskParams) -> Solution:
        """Every segment written, as one evaluable solution (see :func:`load_segments`)."""
        return load_segments(self.folder, params)


def load_segments(folder: str | os.PathLike, params: DiskParams) -> Solution:
    """The solution whose segments a :class:`SegmentSink` wrote to ``folder``.

    Parameters
    ----------
    folder : str or path-like
    params : DiskParams
        The parameters of the run.

    Returns
    -------
    Solution
        Over ``[first t_start, last t_end]``.

    Raises
    ------
    ValueError
        If the folder holds no chunks (or they do not tile a time span).
    """
    paths = sorted(pathlib.Path(folder).glob("chunk_*.npz"))
    if not paths:
        raise ValueError(f"folder {str(folder)!r} holds no segment chunks")
    parts = []
    for path in paths:
        with np.load(path) as data:
            parts.append({k: data[k] for k in _COLUMNS})
    table = SegmentTable(**{k: np.concatenate([p[k] for p in parts]) for k in _COLUMNS})
    return Solution.from_table(params, table, float(table.t_start[0]),
                               float(table.t_end[-1]), method="analytic", dense=CLOSED_FORM)
