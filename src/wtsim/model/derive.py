"""What the physics blocks need from a turbine that only the model layer derives.

The modules of ``dynamics/``, ``external/`` and ``devices/`` receive derived parameters:
they never load a turbine nor compute its steady operating point.  Where one needs the
steady operating schedule (:func:`~wtsim.model.operating_point.steady_operating_point`),
it takes it as an argument, and the model passes it in: the rotor speed of the
rotationally sampled turbulence as :func:`~wtsim.model.operating_point.nominal_rotor_speed`,
and, here, the structural working points:

* :func:`default_working_points`: the working points on the steady schedule
  (:func:`~wtsim.dynamics.structure.working_points.schedule_working_points`);
* :func:`working_point_set`: the working-point set built on them;
* :func:`linearize`: ``wtsim linearize``, the set written out.
"""
from __future__ import annotations

from functools import partial
from pathlib import Path

from wtsim.dynamics.structure.working_points import (WorkingPoint, WorkingPointSet, build_working_points,
                                                     schedule_working_points, write_working_points)
from wtsim.model.operating_point import steady_operating_point
from wtsim.model.turbine import Turbine

__all__ = ["default_working_points", "working_point_set", "linearize"]


def default_working_points(turbine: Turbine, **options) -> list[WorkingPoint]:
    """The start-up, partial-load and full-load working points of ``turbine`` on its steady
    operating schedule between cut-in and cut-out (``options``: the grid of
    :func:`~wtsim.dynamics.structure.working_points.schedule_working_points`)."""
    op = turbine.process.operation
    return schedule_working_points(partial(steady_operating_point, turbine), op.cut_in_wind_m_s,
                                   op.cut_out_wind_m_s, **options)


def working_point_set(turbine: Turbine, points: list[WorkingPoint] | None = None, **options) -> WorkingPointSet:
    """The working-point set of ``turbine`` (built, or loaded from the cache) on ``points``
    (default :func:`default_working_points`); ``options`` go to
    :func:`~wtsim.dynamics.structure.working_points.build_working_points`."""
    return build_working_points(turbine, default_working_points(turbine) if points is None else points, **options)


def linearize(turbine: Turbine, out_dir, **options) -> tuple[WorkingPointSet, Path]:
    """``wtsim linearize``: build the working-point set of ``turbine`` (:func:`working_point_set`,
    ``options`` with it) and write it to ``out_dir``
    (:func:`~wtsim.dynamics.structure.working_points.write_working_points`).  Returns the set
    and the ``.npz`` path."""
    wps = working_point_set(turbine, **options)
    return wps, write_working_points(wps, out_dir)
