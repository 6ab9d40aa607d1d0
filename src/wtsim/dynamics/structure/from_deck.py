"""The structural data of a turbine: its OpenFAST deck's components (:mod:`.components`)
and, offshore, the monopile chain from the mudline (:mod:`.substructure`), as one
:class:`~.components.StructureData` for :mod:`.assembly`."""
from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np

from wtsim.dynamics.structure.components import (DrivetrainComponent, NacelleComponent, RotorGeometry,
                                                  StructureData, _f, _precone, build_blade, build_tower)
from wtsim.dynamics.structure.substructure import build_support_structure

__all__ = ["structure_from_deck", "structure_from_turbine", "TORSION_LOCK"]

TORSION_LOCK = 1e4   # torsion stiffness factor of blade_torsion="elastodyn"


#: stiffness factor of a tower or blade whose ElastoDyn DOFs are switched off (rigid: its modes
#: lie 100 times higher in frequency, far above the reduced basis and the controller's band)
DOF_LOCK = 1e4
#: torsion frequency of a drive train whose DrTrDOF is off: far above the controller's band
#: and the blade modes, below the 50 Hz Nyquist frequency of the 100 Hz step (a factor on the
#: shaft spring alone would put a direct drive's 30 Hz torsion mode at 3 kHz, where the
#: generator speed the controller reads carries its aliased noise)
DRIVETRAIN_LOCK_HZ = 20.0


def drivetrain_lock_factor(deck) -> float:
    """The factor on ``DTTorSpr`` that puts the drive-train torsion mode (the rotor against the
    generator on the shaft spring, omega^2 = k (1/J_rotor + 1/(N^2 J_gen))) at
    :data:`DRIVETRAIN_LOCK_HZ`, or 1 if it lies higher already."""
    n = deck.gearbox_ratio
    w2 = deck.shaft_stiffness_n_m_rad * (1.0 / deck.rotor_inertia_kg_m2 + 1.0 / (n * n * deck.gen_inertia_kg_m2))
    return max(1.0, (2 * np.pi * DRIVETRAIN_LOCK_HZ) ** 2 / w2)


def locked_dofs(deck) -> frozenset[str]:
    """The components the deck makes rigid (its ElastoDyn DOF switches, :attr:`DeckData.dofs`):
    ``tower`` (TwFADOF1/2, TwSSDOF1/2 all off), ``blade`` (FlapDOF1/2, EdgeDOF all off),
    ``drivetrain`` (DrTrDOF off), ``yaw`` (YawDOF off).  The finite-element model cannot switch
    off one mode of a component: a component with some of its DOFs on stays flexible."""
    dofs = dict(getattr(deck, "dofs", ()) or ())
    if not dofs:
        return frozenset()
    out = set()
    if not any(dofs.get(k, True) for k in ("TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2")):
        out.add("tower")
    if not any(dofs.get(k, True) for k in ("FlapDOF1", "FlapDOF2", "EdgeDOF")):
        out.add("blade")
    if not dofs.get("DrTrDOF", True):
        out.add("drivetrain")
    if not dofs.get("YawDOF", True):
        out.add("yaw")
    return frozenset(out)


def structure_from_deck(deck, n_blade_elements: int = 14, n_tower_elements: int = 15,
                        generator: Literal["locked", "free"] = "free",
                        yaw: Literal["spring", "locked"] = "spring",
                        spring_location: str = "compliance_centroid",
                        blade_torsion: Literal["beamdyn", "elastodyn"] = "beamdyn",
                        substructure=None) -> StructureData:
    """Component models from a :class:`wtsim.model.deck.DeckData` (``spring_location``: see
    :func:`.components.element_springs`).  ``blade_torsion="elastodyn"`` stiffens the torsion springs by
    ``TORSION_LOCK`` (ElastoDyn's blade has no torsion DOF: the like-for-like model of an
    ElastoDyn deck; the torsion modes then lie far above the reduced basis and drop out).
    The deck's DOF switches make components rigid (:func:`locked_dofs`).
    ``substructure``: a monopile spec (the process file's ``substructure`` section): the support
    structure then runs from the mudline through the pile to the tower top (:mod:`.substructure`);
    None: the deck's tower on its base."""
    raw = deck.raw
    ed = raw["ElastoDyn"]
    bl = raw["ElastoDynBlade"]
    bl = bl[0] if isinstance(bl, list) else bl
    tw = raw["ElastoDynTower"]
    bd = raw.get("BeamDynBlade") or None
    if isinstance(bd, list):
        bd = bd[0] if bd else None
    if bd is not None and bd.get("beam_stiff") is None:
        bd = None
    adb = raw.get("AeroDynBlade") or None
    if isinstance(adb, list):
        adb = adb[0] if adb else None
    sd = raw.get("ServoDyn", {}) or {}
    if generator not in ("locked", "free"):
        raise ValueError(f"generator must be 'locked' or 'free', got {generator!r}")
    if yaw not in ("spring", "locked"):
        raise ValueError(f"yaw must be 'spring' or 'locked', got {yaw!r}")
    if int(_f(ed, "NumBl")) != 3:
        raise ValueError("the structural model (multi-blade coordinates) needs three blades")
    blade = build_blade(ed, bl, bd, adb, n_blade_elements, spring_location)
    if blade_torsion == "elastodyn":
        blade = replace(blade, k_torsion=blade.k_torsion * TORSION_LOCK,
                        torsion_source=f"locked (GJ x {TORSION_LOCK:g}, as ElastoDyn: no torsion DOF)")
    elif blade_torsion != "beamdyn":
        raise ValueError(f"blade_torsion must be 'beamdyn' or 'elastodyn', got {blade_torsion!r}")
    sub = None
    if substructure is None:
        tower = build_tower(ed, tw, n_tower_elements, spring_location)
    else:
        tower, sub = build_support_structure(ed, tw, substructure, n_tower_elements, spring_location)
    locked = locked_dofs(deck)
    if "tower" in locked:
        tower = replace(tower, **{k: getattr(tower, k) * DOF_LOCK for k in
                                  ("k_fa_rot", "k_ss_rot", "k_fa_trans", "k_ss_trans")})
    if "blade" in locked:
        blade = replace(blade, **{k: getattr(blade, k) * DOF_LOCK for k in
                                  ("k_flap_rot", "k_edge_rot", "k_flap_trans", "k_edge_trans")})
    if "yaw" in locked:
        yaw = "locked"
    dt = DrivetrainComponent(
        hub_mass_kg=_f(ed, "HubMass"), hub_inertia_kg_m2=_f(ed, "HubIner"),
        gen_inertia_hss_kg_m2=_f(ed, "GenIner"), gearbox_ratio=_f(ed, "GBRatio"),
        shaft_stiffness_n_m_rad=_f(ed, "DTTorSpr") * (drivetrain_lock_factor(deck) if "drivetrain" in locked else 1.0),
        shaft_damping_n_m_s_rad=_f(ed, "DTTorDmp"),
        generator=generator)
    nac = NacelleComponent(
        mass_kg=_f(ed, "NacMass"), cm_m=(_f(ed, "NacCMxn", 0.0), _f(ed, "NacCMyn", 0.0), _f(ed, "NacCMzn", 0.0)),
        yaw_inertia_kg_m2=_f(ed, "NacYIner", 0.0), yaw_bearing_mass_kg=_f(ed, "YawBrMass", 0.0),
        yaw_stiffness_n_m_rad=_f(sd, "YawSpr", 9.0e9), yaw_damping_n_m_s_rad=_f(sd, "YawDamp", 0.0),
        yaw=yaw)
    geo = RotorGeometry(
        n_blades=3, hub_radius_m=_f(ed, "HubRad"), tip_radius_m=_f(ed, "TipRad"),
        precone_rad=float(np.radians(_precone(ed))), shaft_tilt_rad=float(np.radians(_f(ed, "ShftTilt", 0.0))),
        overhang_m=_f(ed, "OverHang"), twr2shft_m=_f(ed, "Twr2Shft"),
        gravity_m_s2=float(deck.gravity_m_s2))
    return StructureData(blade, tower, dt, nac, geo, source=str(deck.fst_file),
                         options=dict(n_blade_elements=n_blade_elements, n_tower_elements=n_tower_elements,
                                      generator=generator, yaw=yaw, spring_location=spring_location,
                                      blade_torsion=blade_torsion),
                         substructure=sub)


def structure_from_turbine(turbine, **kw) -> StructureData:
    """Component models of a :class:`wtsim.model.turbine.Turbine` (see :func:`structure_from_deck`);
    the process file's ``substructure`` section, when present, adds the monopile."""
    if "substructure" not in kw:
        kw["substructure"] = getattr(turbine.process, "substructure", None)
    return structure_from_deck(turbine.deck, **kw)
