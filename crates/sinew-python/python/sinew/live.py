"""Following a running simulation live (``docs/live.md``).

``sinew run`` (and ``sinew.run(..., publish=True)``) publishes every sample
over iceoryx2 shared memory; :func:`subscribe` reads them through the client
of ``sinew-live``, the protocol ``sinew-record`` and ``sinew-strain-monitor``
use::

    for sample in sinew.live.subscribe("arm1"):
        print(sample.time, sample["elbow.q"], sample.profile("forearm"))
"""

from __future__ import annotations

import json
from typing import Any, Dict, Iterator, List, Optional

import numpy as np

from . import _sinew


class Sample:
    """One published sample.

    Attributes:
        seq: sequence number (contiguous from 0 on the runner's side).
        time: simulated time [s].
        values: the payload: the row (the columns of ``timeseries.csv``),
            then on profile samples each link's profile.
        row: the row, a view of ``values``.
    """

    def __init__(self, seq: int, time: float, has_profiles: bool, values: Any, subscription: "_Schema"):
        self.seq = seq
        self.time = time
        self.values = np.frombuffer(values, dtype=np.float64)
        self._sub = subscription
        self.row = self.values[: len(subscription.columns)]
        self.has_profiles = has_profiles

    def __getitem__(self, column: str) -> float:
        """A column's value by name (as in ``timeseries.csv``)."""
        return float(self.row[self._sub.column_index(column)])

    def profile(self, link: str) -> Optional[np.ndarray]:
        """The link's profile on a profile sample, shape ``(n_stations, n_fields)``
        (fields: ``Subscription.profile_fields[link]``), else None."""
        if not self.has_profiles:
            return None
        ch = self._sub.channels.get(f"{link}.strain_profile")
        if ch is None:
            raise KeyError(f"no flexible link `{link}` (expected one of: {', '.join(self._sub.links)})")
        fields = self._sub.profile_fields[link]
        return self.values[ch["offset"] : ch["offset"] + ch["len"]].reshape(-1, len(fields))

    def __repr__(self) -> str:
        return f"Sample(seq={self.seq}, time={self.time}{', profiles' if self.has_profiles else ''})"


class _Schema:
    """What a sample's values mean (from the run's description); samples keep
    this, not the subscription, which belongs to the thread that opened it."""

    def __init__(self, run_id: str, description: Dict[str, Any]):
        self.run_id = run_id
        layout = description["layout"]
        self.columns: List[str] = layout["header"]
        self.units: List[str] = layout["units"]
        self.links: List[str] = [l["name"] for l in layout["links"]]
        self.profile_fields: Dict[str, List[str]] = {
            l["name"]: (l.get("profile_fields") or ["strain"]) for l in layout["links"]
        }
        self.channels: Dict[str, Dict[str, Any]] = {c["name"]: c for c in description["channels"]}
        self._index = {c: i for i, c in enumerate(self.columns)}

    def column_index(self, column: str) -> int:
        """Position of a column in the row (KeyError if unknown)."""
        try:
            return self._index[column]
        except KeyError:
            raise KeyError(f"no column `{column}` in run `{self.run_id}`") from None


class Subscription:
    """An open live run; iterate it for its :class:`Sample` s until the run ends.
    Use it on the thread that opened it.

    Attributes:
        run_id: the run id.
        description: the run's self-description (``docs/live.md``) as a dict.
        columns: the row's column names; ``units`` their units.
        links: the flexible links; ``profile_fields`` per link the names of
            the values at each station.
    """

    def __init__(self, run_id: str, wait: float = 10.0):
        self._sub = _sinew.Subscription(run_id, wait)
        self.run_id = run_id
        self.description: Dict[str, Any] = json.loads(self._sub.description_json())
        self._schema = _Schema(run_id, self.description)
        self.columns = self._schema.columns
        self.units = self._schema.units
        self.links = self._schema.links
        self.profile_fields = self._schema.profile_fields

    def column_index(self, column: str) -> int:
        """Position of a column in the row (KeyError if unknown)."""
        return self._schema.column_index(column)

    def __iter__(self) -> Iterator[Sample]:
        while True:
            s = self._sub.next_sample()
            if s is None:
                return
            yield Sample(*s, subscription=self._schema)

    @property
    def outcome(self) -> Optional[Dict[str, Any]]:
        """Once the run ended: ``status`` (``completed``, ``failed`` or
        ``runner_died``), ``error``, ``samples`` published, ``summary`` (dict)."""
        o = self._sub.outcome()
        if o is None:
            return None
        status, error, samples, summary = o
        return {"status": status, "error": error, "samples": samples, "summary": json.loads(summary) if summary else None}

    @property
    def received(self) -> int:
        """Samples received so far."""
        return self._sub.counts()[0]

    @property
    def missed(self) -> int:
        """Samples missed (overwritten while this subscriber fell behind)."""
        return self._sub.counts()[1]


def subscribe(run_id: str, wait: float = 10.0) -> Subscription:
    """Open the running simulation ``run_id``, waiting up to ``wait`` seconds
    for it to appear.

    Raises:
        InputError: no such run within ``wait`` (or an invalid run id).
    """
    return Subscription(run_id, wait)
