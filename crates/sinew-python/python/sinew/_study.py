"""``sinew.sweep`` and ``sinew.read_study``: parameter studies (``docs/studies.md``)."""

from __future__ import annotations

import os
from typing import Optional

from . import _sinew


def read_study(directory: "str | os.PathLike[str]"):
    """The table of a study folder (``runs.csv``: one row per run, its
    parameters, status and metrics) as a pandas DataFrame (requires pandas).

    Raises:
        InputError: not a study folder, or no table yet (the message says which).
    """
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("sinew.read_study needs pandas: pip install pandas") from e
    path, _rows = _sinew.study_table(os.fspath(directory))
    return pd.read_csv(path)


def sweep(
    study_path: "str | os.PathLike[str]",
    jobs: Optional[int] = None,
    out: "str | os.PathLike[str] | None" = None,
    *,
    keep_outputs: bool = False,
):
    """Run a parameter study as ``sinew sweep`` does and return its table
    (:func:`read_study`) as a pandas DataFrame.

    Args:
        study_path: the study file (``docs/studies.md``).
        jobs: worker threads (default: one per core). The table is the same
            for any number of threads.
        out: the study folder (default ``out/<study stem>``); runs already
            completed there with the same hash are reused.
        keep_outputs: keep each run's files in ``runs/<hash>/out/``.

    Raises:
        SinewError: the study cannot be loaded or run (failed runs are rows
            with their error, not exceptions).
    """
    folder, _described = _sinew.sweep(os.fspath(study_path), None if out is None else os.fspath(out), jobs, keep_outputs)
    return read_study(folder)
