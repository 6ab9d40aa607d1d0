"""Live operator view in the browser (``wtsim run/serve --ui``, ``wtsim view``).

:mod:`.operator` applies the page's commands, faults and wind changes to a running
simulation at step boundaries and publishes its decimated data; :mod:`.plantio` reads and
writes the built plant for it; :mod:`.server` is the Starlette/uvicorn server (page,
websocket) in its own thread; :mod:`.view` serves a finished run's ``wtsim.out`` with a
time slider.  The page (``static/``) draws its trends with plotly.js from the pinned plotly
wheel.  No compiled code: this package is outside the kernels' cache digest.
"""
