"""Sizing of the peripheral devices, thermal networks, sensors and DFIG electrical
section of any turbine from its rated data (report ch. 3, 4.4, 4.5).

``size_devices(RatedData(...))`` returns the ``devices``, ``thermal``, ``sensors`` and
``electrical`` sections of a process file, every value a :class:`Sized` with the note
of where it comes from; :func:`plain` gives the values for the schemas,
:func:`render_yaml` the commented YAML.  One module per device holds its scaling
laws, each anchored so that the NREL 5-MW rated data reproduce the hand-written
``turbines/nrel5mw/process.yaml``:

* :mod:`.rated` -- the rated data and where a deck holds them;
* :mod:`.motors` -- IEC standard ratings and the IE3 4-pole catalogue laws;
* :mod:`.pumps` -- pumps, circuits, brake hydraulics, fluids;
* :mod:`.gearbox`, :mod:`.generator`, :mod:`.yaw`, :mod:`.hss_brake`, :mod:`.pitch`,
  :mod:`.nacelle`, :mod:`.sensors`, :mod:`.electrical` -- the devices;
* :mod:`.sections` -- all of them together, the auxiliary logic.
"""
from wtsim.model.sizing.base import Group, Sized, given, leaves, plain, render_yaml
from wtsim.model.sizing.rated import RatedData
from wtsim.model.sizing.sections import size_devices

__all__ = ["Group", "RatedData", "Sized", "given", "leaves", "plain", "render_yaml", "size_devices"]
