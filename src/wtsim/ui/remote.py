"""The operator view's server process: the page of a live run served away from its stepping.

``python -m wtsim.ui.remote FD HOST PORT [TOKEN]`` is started by
:class:`wtsim.ui.server.UiServer` for a live run, with FD one end of a socket pair whose
other end the run's :class:`~wtsim.ui.operator.LiveOperator` holds
(:class:`~wtsim.ui.bridge.LineChannel`).  It imports the web server (Starlette, uvicorn,
websockets) and none of the simulation's compiled kernels.  :class:`RemoteSource` is what
:func:`wtsim.ui.server.make_app` serves: the run's ``meta`` (its channels, what the plant
offers), the samples read from the run's :class:`~wtsim.ui.bridge.SampleRing` into a
history of the last 10 min (what a page that connects late gets first), the run's replies,
events and status as the run sends them; the page's messages go to the run unchanged,
which validates and answers them between two steps.  The process ends when the run closes
its end of the socket.
"""
from __future__ import annotations

import socket
import sys
import threading
import time
from collections import deque
from itertools import islice

from wtsim.ui.bridge import LineChannel, SampleRing

HISTORY_S = 600.0


class RemoteSource:
    """A live run seen from the server process (module docstring)."""

    def __init__(self, chan: LineChannel) -> None:
        self.chan = chan
        self._meta = {"type": "meta", "mode": "live", "ready": False}
        self._status = {"type": "status", "status": "starting"}
        self._lock = threading.Lock()
        self.history: deque = deque()
        self._seq = 0
        self.replies: list[dict] = []
        self.events: list[dict] = []
        self.ring: SampleRing | None = None
        self._ring_k = 0

    def meta(self) -> dict:
        return {k: v for k, v in self._meta.items() if k != "ring"}

    def submit(self, msg) -> None:
        """Hand a message to the run: it answers with a ``reply`` (None: nothing to send now)."""
        self.chan.send({"op": "msg", "msg": msg})
        return None

    def status_msg(self) -> dict:
        return self._status

    def _drain(self) -> None:
        if self.ring is None:
            return
        rows, self._ring_k = self.ring.read(self._ring_k)
        for r in rows:
            self._seq += 1
            self.history.append((self._seq, float(r[0]), r[1:]))
        if len(rows):
            t_last = self.history[-1][1]
            while self.history and self.history[0][1] < t_last - HISTORY_S:
                self.history.popleft()

    def take(self, since: int) -> tuple[list, list, list, int]:
        """(samples after sequence ``since``, replies, events, the last sequence)."""
        with self._lock:
            self._drain()
            n = min(len(self.history), self._seq - since)
            new = list(islice(reversed(self.history), n))[::-1] if n > 0 else []
            replies, self.replies = self.replies, []
            events = list(self.events)
        return new, replies, events, (new[-1][0] if new else since)

    def read_run(self, on_end) -> None:
        """Take the run's messages until it closes the socket, then ``on_end()``."""
        while True:
            m = self.chan.recv()
            if m is None:
                break
            kind = m.get("type")
            with self._lock:
                if kind == "meta":
                    if m.get("ring"):
                        try:
                            self.ring = SampleRing.attach(m["ring"])
                        except OSError:
                            self.ring = None
                    self._meta = m
                elif kind == "reply":
                    self.replies.append(m)
                elif kind == "events":
                    self.events = m["events"]
                elif kind == "status":
                    self._status = m
        with self._lock:
            self._drain()
        on_end()


def main(argv: list[str]) -> int:
    fd, host, port = int(argv[0]), argv[1], int(argv[2])
    token = argv[3] if len(argv) > 3 and argv[3] else None
    import uvicorn

    from wtsim.ui.server import make_app
    chan = LineChannel(socket.socket(fileno=fd), blocking=True)
    source = RemoteSource(chan)
    config = uvicorn.Config(make_app(source, token), host=host, port=port, log_level="warning",
                            lifespan="off", ws="websockets-sansio", access_log=False)
    server = uvicorn.Server(config)

    def announce() -> None:
        while not server.started:
            if server.should_exit:
                return
            time.sleep(0.02)
        chan.send({"type": "started", "port": server.servers[0].sockets[0].getsockname()[1]})
        source.read_run(lambda: setattr(server, "should_exit", True))

    threading.Thread(target=announce, daemon=True, name="wtsim-ui-run").start()
    server.run()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
