"""A finished run for the operator view (``wtsim view runs/X``): its ``wtsim.out`` and events.

The page is the live page with a time slider instead of the controls.  At a slider time T
it shows the row of ``wtsim.out`` nearest T (so every value equals the file's there) and
the trends over the window before T; the event list holds the state and trip changes found
in the file's ``SupState``/``SupTrip`` columns and the operator's actions of its
``summary.json``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wtsim.control.supervisor import STATE_NAMES
from wtsim.errors import ConfigError
from wtsim.io.outfile import read_out
from wtsim.ui.operator import TRIP_NAMES

MAX_TREND_POINTS = 1500


class RunView:
    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        out = self.folder / "wtsim.out"
        if not out.is_file():
            raise ConfigError(str(self.folder), None, "expected a run folder with wtsim.out; got none there")
        self.names, self.units, self.data = read_out(out)
        if self.data.shape[0] == 0:
            raise ConfigError(str(out), None, "expected recorded rows; got an empty output file")
        self.time = self.data[:, 0]
        self.summary = {}
        sj = self.folder / "summary.json"
        if sj.is_file():
            try:
                self.summary = json.loads(sj.read_text())
            except ValueError:
                self.summary = {}
        self.events = self._events()

    def _events(self) -> list[dict]:
        ev = []
        if "SupState" in self.names:
            st = self.data[:, self.names.index("SupState")]
            tr = self.data[:, self.names.index("SupTrip")] if "SupTrip" in self.names else np.zeros_like(st)
            for i in np.flatnonzero((np.diff(st) != 0) | (np.diff(tr) != 0)) + 1:
                if st[i] != st[i - 1]:
                    s = int(st[i])
                    ev.append({"t": float(self.time[i]), "kind": "state", "code": s,
                               "text": f"state {STATE_NAMES[s] if 0 <= s < len(STATE_NAMES) else s}"})
                if tr[i] != tr[i - 1]:
                    c = int(tr[i])
                    ev.append({"t": float(self.time[i]), "kind": "trip" if c else "trip cleared", "code": c,
                               "text": f"trip {c}: {TRIP_NAMES.get(c, '?')}" if c else "trip cleared"})
        for a in (self.summary.get("operator") or {}).get("actions", []):
            ev.append({"t": a["t"], "kind": "operator", "text": f"operator: {a['detail']}"})
        return sorted(ev, key=lambda e: e["t"])

    def meta(self) -> dict:
        run = self.summary.get("run") or {}
        return {"type": "meta", "mode": "view", "keys": self.names[1:], "units": self.units[1:],
                "groups": ["out"] * (len(self.names) - 1), "tmax": float(self.time[-1]),
                "t0": float(self.time[0]),
                "dt": float(self.time[1] - self.time[0]) if self.time.size > 1 else 0.0,
                "states": list(STATE_NAMES), "trips": {str(k): v for k, v in TRIP_NAMES.items()},
                "events": self.events, "turbine": run.get("turbine"), "controller": run.get("controller"),
                "folder": str(self.folder), "status": self.summary.get("status"),
                "wind_direction_deg": (run.get("wind") or {}).get("yaw_error_deg", 0.0)}

    def at(self, t: float, window: float = 60.0) -> dict:
        """The row nearest ``t`` and the trends over [t - window, t] (at most
        :data:`MAX_TREND_POINTS` rows, evenly picked, the row at t last)."""
        i = int(np.clip(np.searchsorted(self.time, t), 0, self.time.size - 1))
        if i > 0 and abs(self.time[i - 1] - t) <= abs(self.time[i] - t):
            i -= 1
        j0 = int(np.searchsorted(self.time, self.time[i] - max(1.0, min(window, 600.0))))
        idx = np.unique(np.linspace(j0, i, min(MAX_TREND_POINTS, i - j0 + 1)).round().astype(int))
        return {"t": float(self.time[i]), "row": i, "values": self.data[i, 1:].tolist(),
                "trend": {"t": self.time[idx].tolist(), "v": self.data[idx, 1:].tolist()},
                "events": [e for e in self.events if e["t"] <= self.time[i] + 1e-9]}
