"""``sinew.run`` and its ``Result``."""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

from . import _sinew


def _array(buf: Any) -> np.ndarray:
    """The array over a buffer of the run's values (no copy; read-only)."""
    return np.frombuffer(buf, dtype=np.float64)


class StrainProfiles:
    """The strain profiles of one flexible link (``strain_profiles.csv``).

    Attributes:
        link: the link's name.
        time: the profile times [s], shape ``(n_times,)``.
        x: the stations from the link root along its axis [m], shape ``(n_stations,)``.
        fields: the names of the values at each station (the columns of
            ``strain_profiles.csv`` after ``x``: ``curvature``,
            ``curvature_strain``, ``surface_strain``, ... ; units in
            ``docs/outputs.md``).
        values: shape ``(n_times, n_stations, n_fields)``, a view of the
            array the run filled.
    """

    def __init__(self, link: str, time: np.ndarray, x: np.ndarray, fields: List[str], values: np.ndarray):
        self.link = link
        self.time = time
        self.x = x
        self.fields = list(fields)
        self.values = values.reshape(len(time), len(x), len(self.fields))

    def __getitem__(self, field: str) -> np.ndarray:
        """One field at every time and station, shape ``(n_times, n_stations)`` (a view)."""
        try:
            k = self.fields.index(field)
        except ValueError:
            raise KeyError(f"no profile field `{field}` (expected one of: {', '.join(self.fields)})") from None
        return self.values[:, :, k]

    def __repr__(self) -> str:
        return f"StrainProfiles({self.link!r}, {len(self.time)} times × {len(self.x)} stations × {len(self.fields)} fields)"


class Result:
    """What a run computed, in memory, and where its files are.

    Attributes:
        time: the output times [s] (the ``time`` column).
        timeseries: column name → array, the columns of ``timeseries.csv``
            (``docs/outputs.md``), in file order; each array's memory is the
            vector the run filled (no copy), read-only (``.copy()`` to modify).
        units: column name → unit (``rad``, ``N m``, ``-``, ...).
        strain_profiles: flexible link name → :class:`StrainProfiles`.
        summary: ``summary.json`` as a dict (status, final state, peaks,
            integrator statistics, timing).
        out_dir: the directory the run wrote.
        run_id: the live run id when published (``publish=True``), else None.
    """

    def __init__(self, raw: Dict[str, Any]):
        header: List[str] = raw["header"]
        self.timeseries: Dict[str, np.ndarray] = {h: _array(c) for h, c in zip(header, raw["columns"])}
        self.units: Dict[str, str] = dict(zip(header, raw["units"]))
        self.time: np.ndarray = self.timeseries["time"]
        ptimes = _array(raw["profile_times"])
        self.strain_profiles: Dict[str, StrainProfiles] = {
            l["name"]: StrainProfiles(l["name"], ptimes, _array(l["stations"]), l["fields"], _array(l["values"])) for l in raw["links"]
        }
        self.summary: Dict[str, Any] = json.loads(raw["summary_json"]) if raw["summary_json"] else {}
        self.out_dir = pathlib.Path(raw["out_dir"])
        self.run_id: Optional[str] = raw["run_id"]

    @property
    def status(self) -> str:
        """``completed`` or ``failed`` (from the summary)."""
        return self.summary.get("status", "failed")

    @property
    def columns(self) -> List[str]:
        """The column names, in ``timeseries.csv`` order."""
        return list(self.timeseries)

    def __getitem__(self, column: str) -> np.ndarray:
        """A column by name (KeyError naming close matches if unknown)."""
        try:
            return self.timeseries[column]
        except KeyError:
            close = [c for c in self.timeseries if column.split(".")[0] in c][:8]
            raise KeyError(f"no column `{column}` (e.g. {', '.join(close or self.columns[:8])})") from None

    def dataframe(self):
        """The time series as a pandas DataFrame (requires pandas), indexed by row."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.dataframe() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.timeseries, copy=False)

    def __repr__(self) -> str:
        return f"Result({self.status}, {len(self.time)} rows × {len(self.timeseries)} columns, out_dir={str(self.out_dir)!r})"


def run(
    scenario_path: "str | os.PathLike[str]",
    overrides: Optional[Mapping[str, Any]] = None,
    out: "str | os.PathLike[str] | None" = None,
    *,
    publish: bool = False,
    run_id: Optional[str] = None,
    wait_for_consumers: int = 0,
    plots: bool = True,
    force: bool = False,
) -> Result:
    """Run a scenario as ``sinew run`` does, and return its results in memory.

    Args:
        scenario_path: the scenario YAML (``docs/scenario-format.md``).
        overrides: dotted path → value, applied to the YAML before it is
            checked: ``scenario.<field...>`` into the scenario,
            ``model.<field...>`` into the model it names. A list entry is
            picked by its ``name``/``link``/``joint``/``body`` or its index,
            e.g. ``{"model.muscles.biceps.max_isometric_force": 700.0,
            "scenario.duration": 0.2}``. Values are YAML-like (numbers,
            strings, lists, dicts).
        out: the output directory (default ``out/<scenario stem>``, as the CLI).
        publish: also publish live over shared memory (``docs/live.md``),
            as ``sinew run`` does by default.
        run_id: the live run id (with ``publish``; default ``<stem>-<pid>-<ms>``).
        wait_for_consumers: with ``publish``, wait (at most 10 s) until this
            many live consumers subscribed before the first sample.
        plots: write the PNG figures, as the CLI does unless ``--no-plots``.
        force: run even if the output would exceed 1 GiB (``--force``).

    The run releases the GIL. Ctrl-C stops it within about 50 ms, keeping the
    files it wrote (``summary.json`` says ``failed``), and raises KeyboardInterrupt.

    Raises:
        InputError: bad scenario, model or override (nothing was run).
        IntegrationError: the integration failed; the exception's ``result``
            holds everything up to the failure, as the files do.
        SinewError: another failure (e.g. the output directory cannot be written).
    """
    overrides_json = json.dumps(dict(overrides or {}))
    raw = _sinew.run(
        os.fspath(scenario_path),
        overrides_json,
        None if out is None else os.fspath(out),
        publish,
        run_id,
        wait_for_consumers,
        plots,
        force,
    )
    result = Result(raw)
    if raw["failure"] is not None:
        err = _sinew.IntegrationError(raw["failure"])
        err.result = result
        raise err
    return result
