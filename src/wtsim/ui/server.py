"""The operator view's web server: a Starlette ASGI app served by uvicorn.

The page of a live run is served by a process of its own (:mod:`.remote`, started by
:class:`UiServer`), which talks to the run through :mod:`.bridge` (a shared-memory ring of
samples, a socket of JSON lines), so that the web server never takes the stepping
process's interpreter lock; a finished run's view (:mod:`.view`) is served by a thread.

Routes:

* ``/`` the page (``static/index.html``, ``app.js``, ``style.css``, shipped in the package);
* ``/plotly.min.js`` the charting library's JavaScript from the pinned ``plotly`` wheel in
  site-packages (nothing is fetched from the internet);
* ``/api/meta`` the channels and what the plant offers; ``/api/at?t=T&window=W`` (a finished
  run, :mod:`.view`) the values at T, equal to ``wtsim.out``'s row there, and the trends
  over [T - W, T];
* ``/ws`` the websocket of a live run: ``meta`` and the history first, then every 0.05 s
  the new samples (``samples``), replies to the page's commands (``reply``), the event
  list when it grew (``events``), and twice a second the run's ``status`` (time, pacing,
  real-time lateness and overruns).  The page sends operator messages as JSON objects
  (:meth:`wtsim.ui.operator.LiveOperator.submit`, which the run applies between two
  steps); a malformed one is answered with a ``reply`` whose ``ok`` is false, and the run
  goes on.

The server binds 127.0.0.1 unless ``allow_remote``; bound elsewhere, every command must
carry the token printed at start (the page takes it from its URL, ``/?token=...``).
"""
from __future__ import annotations

import asyncio
import json
import os
import secrets
import select
import socket
import subprocess
import sys
import tempfile
import threading
import time
from importlib import resources
from pathlib import Path

from wtsim.errors import ConfigError

LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}
DEFAULT_ADDRESS = "127.0.0.1:8050"


def parse_ui_address(spec: str | None, allow_remote: bool, option: str = "--ui") -> tuple[str, int]:
    """HOST:PORT (or PORT) of the page; a host other than the loopback needs allow_remote."""
    spec = (spec or DEFAULT_ADDRESS).strip()
    host, _, port = spec.rpartition(":") if ":" in spec else ("127.0.0.1", "", spec)
    if not port.isdigit() or not 0 <= int(port) <= 65535 or not host:
        raise ConfigError(None, option, f"expected HOST:PORT (default {DEFAULT_ADDRESS}); got {spec!r}")
    if host not in LOCAL_HOSTS and not allow_remote:
        raise ConfigError(None, option, f"binding the page to {host} needs --allow-remote (the default is "
                          f"127.0.0.1 only); got {spec!r}")
    return host, int(port)


def _plotly_js() -> Path:
    import plotly
    return Path(plotly.__file__).parent / "package_data" / "plotly.min.js"


def make_app(source, token: str | None = None):
    """The ASGI app for ``source``: a :class:`~wtsim.ui.operator.LiveOperator` (live) or a
    :class:`~wtsim.ui.view.RunView` (a finished run)."""
    from starlette.applications import Starlette
    from starlette.responses import FileResponse, JSONResponse
    from starlette.routing import Mount, Route, WebSocketRoute
    from starlette.staticfiles import StaticFiles
    from starlette.websockets import WebSocketDisconnect

    static = Path(str(resources.files("wtsim.ui") / "static"))

    async def index(request):
        return FileResponse(static / "index.html", headers={"Cache-Control": "no-store"})

    async def plotly_js(request):
        return FileResponse(_plotly_js(), media_type="application/javascript")

    async def meta(request):
        return JSONResponse(source.meta())

    async def at(request):
        if not hasattr(source, "at"):
            return JSONResponse({"error": "a live run has no time slider"}, status_code=400)
        try:
            t = float(request.query_params.get("t", "0"))
            window = float(request.query_params.get("window", "60"))
        except ValueError:
            return JSONResponse({"error": "t and window: expected numbers [s]"}, status_code=400)
        return JSONResponse(source.at(t, window))

    async def ws(websocket):
        await websocket.accept()
        live = hasattr(source, "submit")
        while live and not source.meta().get("ready", True):
            await asyncio.sleep(0.1)
        await websocket.send_text(json.dumps({**source.meta(), "token_required": token is not None}))
        if not live:
            await websocket.close()
            return
        state = {"since": 0, "n_events": 0, "alive": True}

        async def reader():
            try:
                while True:
                    text = await websocket.receive_text()
                    answer = handle(text)
                    if answer is not None:            # None: the run answers between two steps
                        await websocket.send_text(json.dumps(answer))
            except (WebSocketDisconnect, RuntimeError):
                state["alive"] = False

        def handle(text: str) -> dict:
            try:
                msg = json.loads(text)
            except ValueError as e:
                return {"type": "reply", "ok": False, "message": f"expected a JSON object; got {text[:80]!r} ({e})"}
            if token is not None and (not isinstance(msg, dict) or msg.get("token") != token):
                return {"type": "reply", "ok": False, "id": msg.get("id") if isinstance(msg, dict) else None,
                        "message": "token: expected the token printed when the server started"}
            if isinstance(msg, dict):
                msg.pop("token", None)
            return source.submit(msg)

        task = asyncio.create_task(reader())
        tick = 0
        try:
            while state["alive"]:
                new, replies, events, state["since"] = source.take(state["since"])
                if new:
                    await websocket.send_text(json.dumps({"type": "samples", "t": [h[1] for h in new],
                                                          "v": [h[2].tolist() for h in new]}))
                for r in replies:
                    await websocket.send_text(json.dumps(r))
                if len(events) != state["n_events"]:
                    state["n_events"] = len(events)
                    await websocket.send_text(json.dumps({"type": "events", "events": events}))
                if tick % 10 == 0:
                    await websocket.send_text(json.dumps(source.status_msg()))
                tick += 1
                await asyncio.sleep(0.05)
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            task.cancel()

    routes = [Route("/", index), Route("/plotly.min.js", plotly_js), Route("/api/meta", meta),
              Route("/api/at", at), WebSocketRoute("/ws", ws),
              Mount("/static", StaticFiles(directory=static), name="static")]
    return Starlette(routes=routes)


class UiServer:
    """The page's server, ``url`` once started: for a live run (a source with ``connect``,
    :class:`~wtsim.ui.operator.LiveOperator`) the process :mod:`.remote`, connected to the
    run by a socket pair; for a finished run uvicorn in a daemon thread."""

    def __init__(self, source, host: str = "127.0.0.1", port: int = 8050, allow_remote: bool = False) -> None:
        self.token = secrets.token_urlsafe(12) if allow_remote else None
        self.host = host
        self.proc = self.server = None
        if hasattr(source, "connect"):
            self._start_process(source, host, port)
        else:
            self._start_thread(source, host, port)

    def _busy(self, host, port) -> ConfigError:
        return ConfigError(None, "--ui", f"expected a free address to serve the page; got {host}:{port} "
                           "(in use, or not an address of this machine)")

    def _start_thread(self, source, host, port) -> None:
        import uvicorn
        config = uvicorn.Config(make_app(source, self.token), host=host, port=port, log_level="warning",
                                lifespan="off", ws="websockets-sansio", access_log=False)
        self.server = uvicorn.Server(config)
        self._thread = threading.Thread(target=self.server.run, daemon=True, name="wtsim-ui")
        self._thread.start()
        for _ in range(200):
            if self.server.started or not self._thread.is_alive():
                break
            self._thread.join(0.05)
        if not self.server.started:
            raise self._busy(host, port)
        self.port = self.server.servers[0].sockets[0].getsockname()[1]

    def _start_process(self, source, host, port) -> None:
        from wtsim.ui.bridge import LineChannel
        ours, theirs = socket.socketpair()
        # the server's own messages (uvicorn's warnings) go to a log file, not the run's terminal
        self.log = Path(tempfile.gettempdir()) / f"wtsim-ui-{os.getpid()}-{id(self):x}.log"
        with open(self.log, "wb") as log:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "wtsim.ui.remote", str(theirs.fileno()), host, str(port), self.token or ""],
                pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL, stdout=log, stderr=log)
        theirs.close()
        chan = LineChannel(ours, blocking=False)
        deadline = time.monotonic() + 120.0
        started = None
        while started is None:
            select.select([ours], [], [], 0.1)
            started = next((m for m in chan.poll() if m.get("type") == "started"), None)
            if started is None and (chan.closed or self.proc.poll() is not None or time.monotonic() > deadline):
                self.close()
                raise self._busy(host, port)
        self.port = int(started["port"])
        self.chan = chan
        source.connect(chan)

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "::") else self.host
        return f"http://{host}:{self.port}/" + (f"?token={self.token}" if self.token else "")

    def close(self) -> None:
        if self.proc is not None:
            chan = getattr(self, "chan", None)
            if chan is not None:
                chan.close(linger_s=1.0)          # the server process ends when the run's end closes
            try:
                self.proc.wait(5.0)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5.0)
            try:
                if self.log.stat().st_size == 0:
                    self.log.unlink()
            except OSError:
                pass
            return
        self.server.should_exit = True
        self._thread.join(5.0)
