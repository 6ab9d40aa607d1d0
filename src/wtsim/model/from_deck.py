"""A turbine's process file derived from its OpenFAST deck and its DISCON.IN.

``wtsim init DECK.fst --out turbines/NAME/`` writes the result as a commented
``process.yaml``; ``--turbine DECK.fst`` builds the same text in memory and loads it, so
both give the same turbine.  Where every value comes from:

* the deck (:mod:`wtsim.model.deck`): geometry, masses, drive train, generator efficiency,
  the controller's parameter file (ServoDyn ``DLL_InFile``), monopile or onshore;
* the controller's parameter file (:mod:`wtsim.model.discon_in`): rated power
  (``VS_RtPwr``) and generator speed (``PC_RefSpd``), minimum speed (``VS_MinOMSpd``),
  region-2 tip-speed ratio (``VS_TSRopt``), generator torque limit (``VS_MaxTq``), pitch
  limits and rate (``PC_MinPit``, ``PC_MaxPit``, ``PC_MaxRat``), the rotor performance table
  (``PerfFileName``), and the built-in baseline controller re-tuned from ROSCO's gain
  schedule (``PC_GS_*``: the baseline's GK = 1 / (1 + theta / theta_K) fitted to it);
* the report's example values where the report gives a design value (pitch servo
  w0 = 300 rad/s, beta = 0.5, eq. 3.75) and the supervisor's ratios of the NREL
  baseline's stop sequence (emergency at the actuator's rate, normal stop at half of it);
* the peripheral devices, thermal networks and the electrical machine from the rated
  data by the scaling laws of :mod:`wtsim.model.sizing`, one module per device.

A value is a :class:`~wtsim.model.sizing.base.Sized` (value and where it came from); the
process file is rendered with the note as an end-of-line comment.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from wtsim.errors import ConfigError
from wtsim.model.deck import DeckData, _resolve, read_deck
from wtsim.model.discon_in import DisconIn, read_discon_in
from wtsim.model.sizing.base import Sized, given, render_yaml

#: a DLL_FileName placeholder of the ROSCO example decks (the library is the packaged one)
_ROSCO_LIB = "rosco:rosco/lib/libdiscon.so"


def _ref(p: Path, out_dir: Path | None) -> str:
    """How the process file names ``p``: ``rosco:...`` inside the rosco distribution,
    relative to ``out_dir`` where it can be, else absolute."""
    from wtsim.model.process import _rosco_root

    p = p.resolve()
    try:
        return "rosco:" + str(p.relative_to(_rosco_root().resolve()))
    except (ValueError, ConfigError):
        pass
    if out_dir is not None:
        import os
        try:
            return os.path.relpath(p, out_dir.resolve())
        except ValueError:
            pass
    return str(p)


def fit_gain_schedule(angles, gains) -> tuple[float, float]:
    """(k0, theta_K) of k(theta) = k0 / (1 + theta / theta_K) fitted to a gain table:
    least squares on 1/|k| = (1 + theta / theta_K) / k0 over its first entries (the pitch
    angles just above rated, where the loop works hardest; ROSCO's gains fall faster than
    the baseline's law over the whole table), fewer if the intercept turns negative."""
    th = np.asarray(angles, float)
    k = np.abs(np.asarray(gains, float))
    same = np.sign(gains) == np.sign(gains[0])
    n = min(int(np.argmin(same)) if not same.all() else len(k), 8)
    while n >= 2:
        b, a = np.polyfit(th[:n], 1.0 / k[:n], 1)
        if a > 0 and b > 0:
            return float(1.0 / a), float(a / b)
        n -= 1
    raise ValueError("gain table does not fall with pitch")


def baseline_section(d: DisconIn, deck: DeckData, cp_max: float, tsr_opt: float) -> dict:
    """The built-in baseline controller (control/baseline.py) tuned from ROSCO's file."""
    th = d.numbers("PC_GS_angles")
    kp0, thk = fit_gain_schedule(th, d.numbers("PC_GS_KP"))
    ki = d.numbers("PC_GS_KI")
    ki0 = abs(ki[0]) * (1.0 + th[0] / thk)
    rated = d.number("PC_RefSpd")
    w_min = d.number("VS_MinOMSpd")
    R = deck.tip_radius_m * math.cos(deck.precone_rad)
    N = deck.gearbox_ratio
    k2 = d.values.get("VS_Rgn2K")
    if not isinstance(k2, (int, float)) or k2 <= 0:
        k2 = 0.5 * deck.air_density_kg_m3 * math.pi * R ** 5 * cp_max / (tsr_opt ** 3 * N ** 3)
        k2_note = "0.5 rho pi R^5 Cp_max / (lambda_opt^3 N^3) of the performance table"
    else:
        k2_note = "VS_Rgn2K"
    return {
        "corner_freq_rad_s": given(d.number("F_LPFCornerFreq"), "F_LPFCornerFreq"),
        "pc_kp_s": Sized(kp0, "k0 of GK = 1/(1 + theta/theta_K) fitted to PC_GS_KP"),
        "pc_ki": Sized(ki0, "PC_GS_KI at its first angle, referred to 0 pitch by GK"),
        "pc_kk_rad": Sized(thk, "theta_K fitted to PC_GS_KP"),
        "pc_ref_speed_rad_s": given(rated, "PC_RefSpd"),
        "pc_min_pitch_rad": given(d.number("PC_FinePit"), "PC_FinePit"),
        "pc_max_pitch_rad": given(d.number("PC_MaxPit"), "PC_MaxPit"),
        "pc_max_rate_rad_s": given(d.number("PC_MaxRat"), "PC_MaxRat"),
        "vs_rated_gen_speed_rad_s": Sized(0.99 * d.number("VS_RefSpd"),
                                          "0.99 VS_RefSpd (DISCON.F90: 1161.963 of 1173.7 rpm)"),
        "vs_rated_power_w": given(d.number("VS_RtPwr") / deck.gen_efficiency,
                                  "mechanical: VS_RtPwr / GenEff"),
        "vs_max_torque_n_m": given(d.number("VS_MaxTq"), "VS_MaxTq"),
        "vs_rgn2_k": (given if k2_note == "VS_Rgn2K" else Sized)(float(k2), k2_note),
        "vs_cut_in_speed_rad_s": given(w_min, "VS_MinOMSpd"),
        "vs_rgn2_speed_rad_s": Sized(1.3 * w_min, "1.3 VS_MinOMSpd (DISCON.F90: 871 of 670 rpm)"),
        "vs_slip_pc": Sized(10.0, "DISCON.F90 VS_SlPc"),
        "vs_max_rate_n_m_s": given(d.number("VS_MaxRat"), "VS_MaxRat"),
        "vs_rgn3_min_pitch_rad": Sized(0.01745, "DISCON.F90 VS_Rgn3MP (1 deg)"),
    }


def baseline_params(turbine):
    """The built-in baseline's constants tuned from ``turbine``'s ROSCO parameter file
    (for a process file without a ``baseline_controller`` section)."""
    from wtsim.control.baseline import BaselineParams
    from wtsim.model.sizing.base import plain

    d = read_discon_in(turbine.path(turbine.process.rosco.param_file, "rosco.param_file"))
    cp, lam, _ = turbine.performance.max_cp()
    tsr = turbine.process.operation.optimal_tsr or lam
    return BaselineParams(**plain(baseline_section(d, turbine.deck, cp, tsr)))


def computed_performance_table(deck: DeckData, out_dir: Path | None) -> Path:
    """The BEM's Cp/Ct/Cq table of the deck (``wtsim cp-table``'s grid) for a deck whose
    DISCON.IN names none that exists: beside the process file (``wtsim init``) or in the
    cache, keyed by the deck's aerodynamic data and the BEM's source
    (``--turbine DECK.fst``)."""
    from types import SimpleNamespace

    from wtsim import derived_cache
    from wtsim.dynamics.aero.cp_table import write_cp_table

    if out_dir is not None:
        path = out_dir / "Cp_Ct_Cq.txt"
    else:
        raw = deck.raw
        key = derived_cache.digest(raw.get("AeroDyn"), raw.get("AeroDynBlade"), raw.get("ElastoDyn"),
                                   deck.air_density_kg_m3,
                                   derived_cache.source_digest("dynamics/aero", "numerics", "io/rotor_performance.py"))
        path = derived_cache.cache_dir("performance") / f"cp-{key[:24]}.txt"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        write_cp_table(SimpleNamespace(deck=deck), out=path,
                       title=f"{deck.fst_file.name}: steady BEM of wtsim (wtsim cp-table)")
    return path


def derive_process(fst: str | Path, out_dir: Path | None = None) -> tuple[dict, DeckData]:
    """The process file's sections for the deck ``fst``, each value with its note."""
    from wtsim.model.sizing import size_devices

    fst = Path(fst)
    deck = read_deck(fst)
    d = read_discon_in(deck.discon_in)
    perf_file = d.path_value("PerfFileName")
    perf_note = "DISCON.IN PerfFileName"
    if perf_file is None or not perf_file.is_file():
        perf_note = f"DISCON.IN PerfFileName {perf_file.name if perf_file else None!r} is not there: computed by the BEM"
        perf_file = computed_performance_table(deck, out_dir)
    from wtsim.io.rotor_performance import read_rotor_performance

    perf = read_rotor_performance(perf_file)
    cp_max, lam_cp, _ = perf.max_cp()
    lib = _resolve(deck.raw["ServoDyn"].get("DLL_FileName", ""), deck.file("ServoFile").parent)
    library = (Sized(_ref(lib, out_dir), "ServoDyn DLL_FileName") if lib.is_file() else
               Sized(_ROSCO_LIB, f"ServoDyn DLL_FileName {lib.name!r} is not a file: the installed ROSCO"))
    rated_speed = d.number("PC_RefSpd")
    tsr = d.number("VS_TSRopt", 0.0) or lam_cp
    rated = rated_data(deck, d, perf, tsr, perf_file)
    pc_rate = math.degrees(d.number("PC_MaxRat"))
    sections: dict = {
        "name": Sized(fst.stem, "the deck's file name"),
        "deck": Sized(_ref(deck.fst_file, out_dir), "OpenFAST main input file"),
        "rotor_performance": Sized(_ref(perf_file, out_dir), perf_note),
        "simulation": {"step_s": Sized(0.01, "100 Hz mechanics and aerodynamics")},
        "aero": {
            "model": Sized("bem", "report 4.2"),
            "layout": Sized("aerodyn_nodes", "the deck's AeroDyn blade nodes (like for like with OpenFAST)"),
        },
        "operation": {
            "rated_power_w": given(d.number("VS_RtPwr"), "DISCON.IN VS_RtPwr"),
            "rated_gen_speed_rad_s": given(rated_speed, f"DISCON.IN PC_RefSpd ({rated_speed * 30 / math.pi:.5g} rpm)"),
            "min_gen_speed_rad_s": given(d.number("VS_MinOMSpd"), "DISCON.IN VS_MinOMSpd"),
            "optimal_tsr": given(tsr, "DISCON.IN VS_TSRopt"),
            "cut_in_wind_m_s": Sized(3.0, "IEC design practice (all three reference turbines); override here"),
            "cut_out_wind_m_s": Sized(25.0, "IEC design practice (all three reference turbines); override here"),
        },
        "generator": {
            "model": Sized("torque_lag", "reduced converter model" + (
                " (direct drive: the PMSG of a later issue)" if deck.direct_drive else "; dfig: report 4.5")),
            "torque_time_constant_s": Sized(0.02, "converter torque loop, reduced model"),
            "max_torque_n_m": given(d.number("VS_MaxTq"), "DISCON.IN VS_MaxTq"),
        },
        "pitch_actuator": {
            "natural_frequency_rad_s": Sized(300.0, "report example (eq. 3.75, Fig. 3.44)"),
            "damping_ratio": Sized(0.5, "report example"),
            "delay_s": Sized(0.0, "none"),
            "max_rate_deg_s": Sized(pc_rate, "DISCON.IN PC_MaxRat"),
            "min_angle_deg": Sized(max(-20.0, math.degrees(d.number("PC_MinPit"))), "DISCON.IN PC_MinPit"),
            "max_angle_deg": Sized(min(95.0, math.degrees(d.number("PC_MaxPit"))), "DISCON.IN PC_MaxPit"),
        },
        "baseline_controller": baseline_section(d, deck, cp_max, tsr),
        "supervisor": {
            "emergency_rate_deg_s": Sized(min(20.0, pc_rate), "the actuator's rate (DISCON.IN PC_MaxRat)"),
            "normal_stop_rate_deg_s": Sized(0.5 * min(20.0, pc_rate), "half the actuator's rate"),
            "startup_rate_deg_s": Sized(0.25 * min(20.0, pc_rate), "a quarter of the actuator's rate"),
        },
        "shaft_brake": shaft_brake_section(rated),
        "rosco": {
            "library": library,
            "param_file": Sized(_ref(deck.discon_in, out_dir), "ServoDyn DLL_InFile"),
        },
    }
    sized = size_devices(rated)
    sections.update({k: v for k, v in sized.items() if v})
    if deck.kind == "monopile":
        sections["kind"] = Sized("monopile", "SubDyn + HydroDyn (CompSub = 1)")
        sections["structure"] = {"model": Sized("linear", "the waves act through the flexible structure")}
        sections["substructure"] = substructure_section(deck)
    return sections, deck


def shaft_brake_section(rated) -> dict:
    """The reduced shaft brake (used without ``--devices``): the HSS brake's torque and
    apply time (:mod:`wtsim.model.sizing.hss_brake`: the deck's ServoDyn HSSBrTqF, HSSBrDT
    where it describes a brake, else sized)."""
    from wtsim.model.sizing.hss_brake import apply_time, design_torque

    (tq, tq_note), (ts, ts_note) = design_torque(rated), apply_time(rated)
    return {"full_torque_n_m": (given if rated.hss_brake_torque_n_m else Sized)(tq, tq_note),
            "deploy_time_s": (given if rated.hss_brake_deploy_s else Sized)(ts, ts_note)}


def rated_wind_and_thrust(deck: DeckData, d: DisconIn, perf, lam_opt: float,
                          perf_file: Path) -> tuple[float, float]:
    """(rated wind speed, aerodynamic thrust there) from the performance table ``perf``: the
    lowest wind at which the rotor, at fine pitch, at the tip-speed ratio ``lam_opt`` and at
    most rated speed, gives the rated power before the generator's and gearbox's losses."""
    R = deck.tip_radius_m * math.cos(deck.precone_rad)
    area = math.pi * R * R
    rho = deck.air_density_kg_m3
    w_r = d.number("PC_RefSpd") / deck.gearbox_ratio
    j = int(np.argmin(np.abs(perf.pitch_rad - d.number("PC_FinePit"))))
    p_aero = d.number("VS_RtPwr") / (deck.gen_efficiency * deck.gearbox_efficiency)
    for u in np.arange(3.0, 30.0, 0.01):
        lam = min(lam_opt, w_r * R / u)
        cp = float(np.interp(lam, perf.tsr, perf.cp[:, j]))
        if 0.5 * rho * area * u ** 3 * cp >= p_aero:
            ct = float(np.interp(lam, perf.tsr, perf.ct[:, j]))
            return float(u), 0.5 * rho * area * u * u * ct
    raise ConfigError(perf_file, "Cp", "the rotor never reaches rated power below 30 m/s at fine pitch")


def rated_data(deck: DeckData, d: DisconIn, perf, lam_opt: float, perf_file: Path):
    """The rated data the device sizing starts from (:class:`wtsim.model.sizing.RatedData`)."""
    from wtsim.model.sizing import RatedData

    u_r, thrust = rated_wind_and_thrust(deck, d, perf, lam_opt, perf_file)
    ad = deck.raw.get("AeroDyn", {})
    twr = ad.get("TwrDiam")
    top_d = float(np.asarray(twr, float)[-1]) if twr is not None and len(twr) else 0.0307 * 2 * deck.tip_radius_m
    return RatedData(
        rated_power_w=d.number("VS_RtPwr"),
        rated_gen_speed_rad_s=d.number("PC_RefSpd"),
        min_gen_speed_rad_s=d.number("VS_MinOMSpd"),
        gear_ratio=deck.gearbox_ratio,
        gearbox_efficiency=deck.gearbox_efficiency,
        generator_efficiency=deck.gen_efficiency,
        rotor_diameter_m=2.0 * deck.tip_radius_m * math.cos(deck.precone_rad),
        hub_height_m=float(deck.hub_height_m),
        n_blades=deck.n_blades,
        blade_mass_kg=deck.blade_mass_kg,
        hub_mass_kg=deck.hub_mass_kg,
        rotor_inertia_kg_m2=deck.rotor_inertia_kg_m2,
        gen_inertia_kg_m2=deck.gen_inertia_kg_m2,
        nacelle_mass_kg=deck.nacelle_mass_kg,
        nacelle_yaw_inertia_kg_m2=deck.nacelle_yaw_inertia_kg_m2,
        tower_top_diameter_m=top_d,
        hss_brake_torque_n_m=deck.hss_brake_torque_n_m if 0 < deck.hss_brake_deploy_s <= 60 else None,
        hss_brake_deploy_s=deck.hss_brake_deploy_s if 0 < deck.hss_brake_deploy_s <= 60 else None,
        max_pitch_rate_rad_s=d.number("PC_MaxRat"),
        min_pitch_rad=d.number("PC_MinPit"),
        max_pitch_rad=d.number("PC_MaxPit"),
        rated_wind_m_s=u_r,
        rated_thrust_n=thrust,
    )


def _hydro_coefficients(path: Path) -> tuple[float, float] | None:
    """(SimplCd, SimplCa) of a HydroDyn file, read by its column header (its layout
    differs between OpenFAST versions)."""
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError:
        return None
    for i, line in enumerate(lines):
        w = line.split()
        if w and w[0] == "SimplCd" and "SimplCa" in w and i + 2 < len(lines):
            try:
                v = [float(x) for x in lines[i + 2].split()]
                return v[0], v[w.index("SimplCa")]
            except (ValueError, IndexError):
                return None
    return None


def substructure_section(deck: DeckData) -> dict:
    """The monopile (SubDyn circular members below the interface joint), reduced to the
    uniform pile of ``dynamics/structure/substructure``: the deck's outer diameter and the
    length-weighted wall thickness, density and Young's modulus."""
    sd = deck.raw["SubDyn"]
    z = dict(zip(sd["JointID"], sd["JointZss"]))
    props = {pid: (e, rho, dd, t) for pid, e, rho, dd, t in
             zip(sd["PropSetID1"], sd["YoungE1"], sd["MatDens1"], sd["XsecD"], sd["XsecT"])}
    length = e_w = rho_w = d_w = t_w = 0.0
    for j1, j2, p1, p2 in zip(sd["MJointID1"], sd["MJointID2"], sd["MPropSetID1"], sd["MPropSetID2"]):
        dz = abs(z[j2] - z[j1])
        for p in (p1, p2):
            e, rho, dd, t = props[p]
            length += dz / 2
            e_w += e * dz / 2
            rho_w += rho * dz / 2
            d_w += dd * dz / 2
            t_w += t * dz / 2
    coef = _hydro_coefficients(deck.file("HydroFile"))
    cd, ca = coef if coef else (1.0, 1.0)
    src = "HydroDyn" if coef else "HydroDyn unreadable: OC3 values"
    return {
        "water_depth_m": given(float(deck.water_depth_m), "OpenFAST WtrDpth"),
        "tower_base_elevation_m": given(deck.tower_base_height_m, "ElastoDyn TowerBsHt"),
        "pile_diameter_m": Sized(d_w / length, "SubDyn XsecD, length-weighted"),
        "pile_wall_thickness_m": Sized(t_w / length, "SubDyn XsecT, length-weighted (uniform pile, reduced)"),
        "pile_density_kg_m3": Sized(rho_w / length, "SubDyn MatDens"),
        "pile_youngs_modulus_pa": Sized(e_w / length, "SubDyn YoungE"),
        "drag_coefficient": Sized(cd, f"{src} SimplCd"),
        "inertia_coefficient": Sized(1.0 + ca, f"1 + {src} SimplCa"),
    }


def process_text(fst: str | Path, out_dir: Path | None = None) -> tuple[str, DeckData]:
    """The commented process file of the deck ``fst`` (paths relative to ``out_dir``) and
    the deck it was read from."""
    sections, deck = derive_process(fst, out_dir)
    header = (f"Process file of {deck.fst_file.name}, written by `wtsim init` from the deck and its "
              f"controller's parameter file ({deck.discon_in.name}).\nEvery value says where it came from; "
              "edit any of them (the file is read as written).  Units are SI unless the key says otherwise.")
    return render_yaml(sections, header), deck
