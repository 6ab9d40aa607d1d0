"""Live operator view in the browser (``wtsim run/serve --ui``, ``wtsim view``).

:mod:`.operator` applies the page's commands, faults, wind changes and yaw targets to a
running simulation at step boundaries and publishes its decimated data; :mod:`.plantio`
reads and writes the built plant for it; :mod:`.server` is the Starlette/uvicorn app and
:class:`~.server.UiServer`, which serves a live run from a process of its own
(:mod:`.remote`) connected through :mod:`.bridge` (a shared-memory ring of samples and a
socket of JSON lines), so the page never shares the stepping process's interpreter lock;
:mod:`.view` serves a finished run's ``wtsim.out`` with a time slider.  The page
(``static/``) draws its trends with plotly.js from the pinned plotly wheel.  No compiled
code: this package is outside the kernels' cache digest.
"""
