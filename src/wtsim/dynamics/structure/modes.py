"""Natural frequencies and damping ratios of the structural model (``wtsim modes``).

The complete (unreduced) linear model of :mod:`.assembly` at a rotor speed and
pitch, transformed to multi-blade coordinates (:mod:`.mbc`, so the frequencies
at a rotor speed > 0 are those seen in the fixed frame, as a Campbell diagram),
by default reduced on a rich Craig-Bampton basis of the same working point
(20 modes per blade, 16 tower modes; the complete model gives the same
frequencies below 10 Hz within 0.1 %, ``reduced=False``), analysed by
:func:`.reduction.modal_analysis`: natural frequency |lambda|/2 pi,
damping ratio -Re(lambda)/|lambda| (structural damping; no aerodynamics unless a
wind speed is given, then the geometric stiffness of the mean aerodynamic loads
is included -- the aerodynamic damping is not, it belongs to the BEM) and the
mode name from the strain-energy shares.  Zero-frequency modes (the free rotor
with a free generator) are not listed.

Verified against Jonkman et al. 2009 Table 9-1 (FAST, generator locked) and an
OpenFAST linearisation of the same deck (generator locked and free); see
``tests/structure/test_struct_modes.py``.

References: Jonkman, Butterfield, Musial, Scott 2009, NREL/TP-500-38060
(Table 9-1); Bir 2008 (MBC); report section 4.1.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from wtsim.dynamics.structure.assembly import assemble, component_damping, mean_aero_loads
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import to_fixed_frame
from wtsim.dynamics.structure.reduction import modal_analysis, reduce_model, reduction_basis, state_space

__all__ = ["natural_frequencies", "write_modes_csv", "modal_table", "physical_labels"]


def physical_labels(pm, nr):
    """(groups, multi-blade labels, diagonal joint stiffness) of an unreduced model's DOFs,
    drive train as (twist, generator)."""
    groups = list(pm.dof_group)
    k = pm.topo.k_spring[pm.free].copy()
    i_az = groups.index("az")
    k[i_az] = pm.K_elastic[i_az, i_az]          # the shaft spring lives on the twist coordinate
    if "gen" in groups:
        k[groups.index("gen")] = 0.0
    return groups, nr.dof_mbc.copy(), k


def modal_table(turbine, rpm: float = 0.0, pitch_deg: float = 0.0, generator: str = "locked", *,
                wind_m_s: float | None = None, yaw: str = "spring", n_blade_elements: int = 14,
                n_tower_elements: int = 15, reduced: bool = True, n_blade_modes: int = 20,
                n_tower_modes: int = 16, azimuth_deg: float = 0.0, max_frequency_hz: float = 10.0):
    """Modes with their energy shares: list of (name, frequency_hz, damping_ratio, shares)."""
    sd = structure_from_turbine(turbine, n_blade_elements=n_blade_elements, n_tower_elements=n_tower_elements,
                                generator=generator, yaw=yaw)
    omega = float(rpm) * np.pi / 30.0
    pitch = np.radians(float(pitch_deg))
    loads = None
    if wind_m_s is not None:
        loads = mean_aero_loads(turbine, wind_m_s, omega, pitch, n_blade_elements,
                                layout=turbine.process.aero.layout)
    damp = component_damping(sd)
    pm = assemble(sd, omega, pitch, np.radians(azimuth_deg), loads=loads, damping=damp)
    nr_full = to_fixed_frame(pm)
    groups, mbc, k = physical_labels(pm, nr_full)
    if reduced:
        parked = assemble(sd, 0.0, pitch, np.radians(azimuth_deg), damping=damp)
        basis = reduction_basis(pm, parked, n_blade_modes, n_tower_modes)
        red = reduce_model(pm, basis)
        ss = state_space(to_fixed_frame(red))
        return modal_analysis(ss, groups, mbc, k, Psi=red.layout["Psi"], max_frequency_hz=max_frequency_hz)
    ss = state_space(nr_full)
    return modal_analysis(ss, groups, mbc, k, max_frequency_hz=max_frequency_hz)


def natural_frequencies(turbine, rpm: float = 0.0, pitch_deg: float = 0.0, generator: str = "locked",
                        **options) -> list[tuple[str, float, float]]:
    """Natural frequencies of the structure: list of (mode_name, frequency_hz, damping_ratio),
    sorted by frequency (modes up to ``max_frequency_hz``, default 10 Hz).

    ``turbine``: a :class:`~wtsim.model.turbine.Turbine`; ``rpm`` rotor speed; ``pitch_deg``
    collective pitch; ``generator`` ``"locked"`` or ``"free"``.  Options: ``wind_m_s``
    (geometric stiffness of the mean aerodynamic loads), ``yaw`` (``"spring"``/``"locked"``),
    ``n_blade_elements`` (N), ``n_tower_elements`` (M), ``reduced`` (default True: analyse
    the model reduced on a rich Craig-Bampton basis of the same working point,
    ``n_blade_modes`` = 20 per blade, ``n_tower_modes`` = 16, which reproduces the complete
    model's frequencies below 10 Hz to better than 0.1 % at a fraction of the cost;
    False: the complete ~500-state model), ``max_frequency_hz``."""
    return [(n, f, z) for n, f, z, _ in modal_table(turbine, rpm, pitch_deg, generator, **options)]


def write_modes_csv(path, turbine, rpm: float = 0.0, pitch_deg: float = 0.0, generator: str = "locked",
                    **options) -> list[tuple[str, float, float]]:
    """Write :func:`natural_frequencies` to ``path`` (columns mode, frequency_hz, damping_ratio)."""
    modes = natural_frequencies(turbine, rpm, pitch_deg, generator, **options)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mode", "frequency_hz", "damping_ratio"])
        for name, fr, z in modes:
            w.writerow([name, f"{fr:.6f}", f"{z:.6f}"])
    return modes
