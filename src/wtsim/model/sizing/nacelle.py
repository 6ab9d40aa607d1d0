"""Rated temperatures of the cooling chain and the nacelle thermal network.

The rated temperatures are design choices of the cooling chain, the same for every
turbine size (a gearbox runs its sump at 65 degC, a class-F winding at a B rise,
whatever the rating); they are the values of the NREL 5-MW process file, and the
chain between them is closed by the flows the device sizings compute:

    ambient 25 degC -> nacelle 35 degC (rise 10 K)
    radiator outlet 38 degC -> gearbox HEX water side -> generator water jacket
      -> radiator inlet;   gearbox sump 65 degC -> HEX -> 46 degC into the gearbox.

Nacelle interior (report 2.2, 4.4; :mod:`wtsim.dynamics.thermal.networks`): one
storage ventilated to ambient, G = Q_rat / dtheta_rat.  Its rated heat is the sum
of what the device blocks release into it at rated (gearbox housing and bearings,
generator housing, bearings and air-gap air, HEX leakage, pump drive losses), so that
the nacelle sits at the rated surrounding temperature of the device thermal
networks at rated load and rated ambient.  Its capacity (air and participating
structure) scales with the nacelle mass: 8.33 J/(kg K) x NacMass (anchor: NREL
5-MW 2 MJ/K for 240 t, i.e. ~2 % of the steel at 460 J/(kg K)).

References: report 2.2, 4.4; Incropera & DeWitt, "Fundamentals of Heat and Mass
Transfer", ch. 5 (lumped capacitance).
"""
from __future__ import annotations

from wtsim.model.sizing.base import Group, Sized
from wtsim.model.sizing.rated import RatedData

C0 = 273.15
AMBIENT_K = C0 + 25.0            # rated (design) outside air
NACELLE_RISE_K = 10.0
SURROUNDING_K = AMBIENT_K + NACELLE_RISE_K
RADIATOR_OUT_K = C0 + 38.0       # cooling water to the gearbox HEX (or the generator)
CAPACITY_PER_KG = 8.33333        # J/(kg K): 2 MJ/K for 240 t (NREL 5-MW file)


def size_nacelle_thermal(r: RatedData, heat_w: dict[str, float]) -> Group:
    """``heat_w``: the device heat released into the nacelle at rated, by source."""
    total = sum(heat_w.values())
    parts = ", ".join(f"{k} {v / 1e3:.1f} kW" for k, v in heat_w.items())
    return Group(
        "nacelle interior air, ventilated",
        rated_heat_w=Sized(total, f"sum at rated: {parts}"),
        rated_temp_rise_k=Sized(NACELLE_RISE_K, "35 degC at 25 degC outside (design choice, as NREL 5-MW)"),
        capacity_j_k=Sized(CAPACITY_PER_KG * r.nacelle_mass_kg,
                           "8.33 J/(kg K) x NacMass (air + structure; anchor: NREL 5-MW 2 MJ/K)"),
    )


def thermal_globals() -> dict[str, Sized]:
    return {
        "ambient_temp_k": Sized(AMBIENT_K, "25 degC: rated ambient of the cooling chain (default scenario)"),
        "rate_s": Sized(1.0, "thermal blocks step: time constants of minutes"),
        "brake_rate_s": Sized(0.1, "brake disc step: a stop lasts ~10-30 s"),
    }
