"""Reading an OpenFAST input deck (ElastoDyn, AeroDyn 15, ServoDyn, InflowWind, SubDyn,
HydroDyn) with openfast_io.

The deck is read once, module by module, so that a failure names the module's file; the
quantities the blocks need are extracted into a frozen :class:`DeckData` and the raw
openfast_io dictionaries are kept for the blocks that read distributed data (blade and
tower properties, airfoil polars).

OpenFAST's keyword values mean what they mean in OpenFAST: AeroDyn's environmental
``"default"`` values (``AirDens``, ``KinVisc``, ``SpdSound``, ``Patm``, ``Pvap``) take the
main input file's; a module that wtsim cannot simulate (BeamDyn-only blades, AeroDisk, no
aerodynamics, floating platforms and moorings, a controller other than a DISCON library) is
a :class:`ConfigError` naming the file and the switch.  The ElastoDyn degree-of-freedom
switches are kept (:attr:`DeckData.dofs`) for the structural model.

Blade mass and rotor inertia are integrated as ElastoDyn does: ``BldNodes`` equal elements
over the flexible length, section properties interpolated at the element centres, mass
density scaled by ``AdjBlMs``, radii projected by the precone.
"""
from __future__ import annotations

import contextlib
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wtsim.errors import ConfigError

#: ElastoDyn degree-of-freedom switches (flags), in the file's order
DOF_KEYS = ("FlapDOF1", "FlapDOF2", "EdgeDOF", "DrTrDOF", "GenDOF", "YawDOF",
            "TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2",
            "PtfmSgDOF", "PtfmSwDOF", "PtfmHvDOF", "PtfmRDOF", "PtfmPDOF", "PtfmYDOF")

#: AeroDyn environmental keys whose ``"default"`` is the main input file's value
_AD_ENV_KEYS = ("AirDens", "KinVisc", "SpdSound", "Patm", "Pvap")


@dataclass(frozen=True)
class DeckData:
    fst_file: Path
    n_blades: int
    tip_radius_m: float
    hub_radius_m: float
    precone_rad: float
    shaft_tilt_rad: float
    hub_height_m: float
    hub_mass_kg: float
    hub_inertia_kg_m2: float
    gen_inertia_kg_m2: float
    gearbox_ratio: float
    gearbox_efficiency: float
    shaft_stiffness_n_m_rad: float
    shaft_damping_n_m_s_rad: float
    blade_mass_kg: float
    blade_inertia_kg_m2: float          # about the shaft axis, per blade
    gen_efficiency: float
    air_density_kg_m3: float
    gravity_m_s2: float
    tower_height_m: float = 0.0         # ElastoDyn TowerHt: tower top above ground / MSL
    tower_base_height_m: float = 0.0    # ElastoDyn TowerBsHt
    nacelle_mass_kg: float = 0.0
    nacelle_yaw_inertia_kg_m2: float = 0.0
    hss_brake_torque_n_m: float = 0.0   # ServoDyn HSSBrTqF (0: none given)
    hss_brake_deploy_s: float = 0.0     # ServoDyn HSSBrDT
    discon_in: Path | None = None       # ServoDyn DLL_InFile, resolved as OpenFAST does
    individual_pitch: bool = False      # ServoDyn Ptch_Cntrl (avrSWAP record 28)
    kind: str = "onshore"               # onshore | monopile (SubDyn + HydroDyn, fixed bottom)
    water_depth_m: float = 0.0
    dofs: tuple[tuple[str, bool], ...] = ()
    raw: dict = field(repr=False, compare=False, default_factory=dict)

    @property
    def rotor_inertia_kg_m2(self) -> float:
        return self.n_blades * self.blade_inertia_kg_m2 + self.hub_inertia_kg_m2

    @property
    def rotor_mass_kg(self) -> float:
        return self.n_blades * self.blade_mass_kg + self.hub_mass_kg

    @property
    def direct_drive(self) -> bool:
        return self.gearbox_ratio == 1.0

    def file(self, key: str) -> Path:
        """A file named by the main input file (``ServoFile``, ``HydroFile``, ...), resolved
        against its folder as OpenFAST does."""
        return _resolve(self.raw["Fst"].get(key, ""), self.fst_file.parent)

    def dof(self, key: str) -> bool:
        """An ElastoDyn degree-of-freedom switch (``FlapDOF1``, ``TwFADOF1``, ...)."""
        return dict(self.dofs)[key]


def _resolve(value, base: Path) -> Path:
    """A file name of an OpenFAST input (quotes stripped), relative to ``base`` unless absolute."""
    p = Path(str(value).strip().strip('"'))
    return p if p.is_absolute() else base / p


def _get(d: dict, key: str, file: Path):
    if key not in d:
        raise ConfigError(file, key, "missing from the OpenFAST input")
    return d[key]


#: physically possible ranges (inclusive) of the deck values wtsim uses, generous for any
#: turbine from a few kW to beyond 20 MW: a value outside is a typo, not a design
_BOUNDS: dict[str, tuple[float, float]] = {
    "TipRad": (0.0, 500.0), "HubRad": (0.0, 50.0), "PreCone(1)": (-45.0, 45.0), "PreCone1": (-45.0, 45.0),
    "NumBl": (1, 3), "BldNodes": (1, 1000), "AdjBlMs": (0.0, 10.0), "TowerHt": (0.0, 1000.0),
    "Twr2Shft": (-50.0, 50.0), "OverHang": (-50.0, 50.0), "ShftTilt": (-30.0, 30.0), "HubMass": (0.0, 1e7),
    "HubIner": (0.0, 1e10), "GenIner": (0.0, 1e10), "GBRatio": (0.0, 1e4), "GBoxEff": (0.0, 100.0),
    "DTTorSpr": (0.0, 1e14), "DTTorDmp": (0.0, 1e13), "GenEff": (0.0, 100.0), "AirDens": (0.0, 10.0),
    "Gravity": (0.0, 100.0), "TowerBsHt": (-1000.0, 1000.0), "NacMass": (0.0, 1e8), "NacYIner": (0.0, 1e11),
    "HSSBrTqF": (0.0, 1e9), "HSSBrDT": (0.0, 1e6), "Ptch_Cntrl": (0, 1), "WtrDpth": (0.0, 1e4),
}


def _num(d: dict, key: str, file: Path, default: float | None = None) -> float:
    """A finite number from an openfast_io dictionary (``default`` when absent), within the
    key's physical range (:data:`_BOUNDS`)."""
    v = d.get(key, default)
    if v is None:
        raise ConfigError(file, key, "expected a number; missing from the OpenFAST input")
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ConfigError(file, key, f"expected a number; got {v!r}") from None
    if not math.isfinite(x):
        raise ConfigError(file, key, f"expected a finite number; got {v!r}")
    lo, hi = _BOUNDS.get(key, (-math.inf, math.inf))
    if not lo <= x <= hi:
        raise ConfigError(file, key, f"expected a number in {lo:g}..{hi:g}; got {v!r}")
    return x


def _table(d: dict, key: str, file: Path) -> np.ndarray:
    """A column of finite numbers from an openfast_io dictionary (a blade table's)."""
    try:
        a = np.asarray(d[key], dtype=float).ravel()
    except (KeyError, TypeError, ValueError):
        raise ConfigError(file, key, f"expected a column of numbers; got {str(d.get(key))[:60]!r}") from None
    if not np.all(np.isfinite(a)):
        raise ConfigError(file, key, f"expected finite numbers; got {np.count_nonzero(~np.isfinite(a))} NaN/inf")
    return a


def _is_default(v) -> bool:
    return isinstance(v, str) and v.strip().strip('"').strip("'").lower() == "default"


def blade_mass_and_inertia(fract, mass_den, adj, tip_r, hub_r, precone, n_nodes):
    """ElastoDyn-style discretised blade mass [kg] and inertia about the shaft [kg m^2]."""
    flex = tip_r - hub_r
    centres = (np.arange(n_nodes) + 0.5) / n_nodes
    m = np.interp(centres, np.asarray(fract, float), np.asarray(mass_den, float)) * adj
    dr = flex / n_nodes
    r = (hub_r + centres * flex) * np.cos(precone)
    return float(np.sum(m * dr)), float(np.sum(m * dr * r * r))


class _Reader:
    """openfast_io's reader run module by module: a failure names the module's file."""

    def __init__(self, fst: Path):
        from openfast_io.FAST_reader import InputReader_OpenFAST

        self.fst = fst
        self.r = InputReader_OpenFAST()
        self.r.FAST_InputFile = fst.name
        self.r.FAST_directory = str(fst.parent)

    @property
    def vt(self) -> dict:
        return self.r.fst_vt

    def file(self, key: str, base: Path | None = None) -> Path:
        """A file named by the main input file (``EDFile``, ``AeroFile``, ...), resolved
        against ``base`` (default: the main file's folder) as OpenFAST does."""
        return _resolve(self.vt["Fst"].get(key, ""), base or self.fst.parent)

    def run(self, what: str, file: Path, fn, *args) -> None:
        if not file.is_file():
            raise ConfigError(self.fst, what, f"expected an existing {what} input file; got {file}")
        _check_outlist_end(file)
        buf = io.StringIO()
        try:
            with contextlib.redirect_stdout(buf):
                fn(*args)
        except FileNotFoundError as e:
            raise ConfigError(file, None, f"a file named by the {what} input is missing: "
                              f"{e.filename or e}") from None
        except Exception as e:  # openfast_io raises bare exceptions on malformed files
            raise ConfigError(file, None, f"cannot read this {what} input ({type(e).__name__}: "
                              f"{str(e).splitlines()[0] if str(e) else ''}); is it an OpenFAST v4/v5 file?") from None


def _check_outlist_end(file: Path) -> None:
    """An ``OutList`` must end with a line starting with ``END`` (OpenFAST's rule); without it
    openfast_io's reader loops for ever at the end of the file (a truncated file)."""
    lines = file.read_text(errors="replace").splitlines()
    i = next((k for k, ln in enumerate(lines) if "OutList" in ln.split()[:2]), None)   # the key's line
    if i is not None and not any(ln.strip()[:3].upper() == "END" for ln in lines[i + 1:]):
        raise ConfigError(file, "OutList", "expected the output list to end with a line starting with END "
                          "(as OpenFAST asks); got the end of the file (truncated?)")


def _check_supported(fst: Path, f: dict, ed: dict, ed_file: Path) -> None:
    """One-line errors for the modules wtsim cannot simulate."""
    def need(key, ok, expected):
        v = f.get(key)
        if v not in ok:
            raise ConfigError(fst, key, f"expected {expected}; got {v!r}")

    need("CompElast", (1,), "1 (ElastoDyn; BeamDyn blades and SimpleElastoDyn are not supported)")
    need("CompAero", (2,), "2 (AeroDyn 15; AeroDisk and no aerodynamics are not supported)")
    need("CompServo", (1,), "1 (ServoDyn with a DISCON controller)")
    need("CompMooring", (0,), "0 (floating platforms and moorings are not supported)")
    need("CompSub", (0, 1), "0 (none) or 1 (SubDyn monopile)")
    need("CompHydro", (0, 1), "0 or 1 (HydroDyn)")
    if f.get("CompSub") == 1 and f.get("CompHydro") != 1:
        raise ConfigError(fst, "CompHydro", "expected 1 (HydroDyn) with a SubDyn monopile; got "
                          f"{f.get('CompHydro')!r}")
    for key in ("PtfmSgDOF", "PtfmSwDOF", "PtfmHvDOF", "PtfmRDOF", "PtfmPDOF", "PtfmYDOF"):
        if bool(ed.get(key, False)) and f.get("CompSub") != 1:
            raise ConfigError(ed_file, key, "expected False: platform DOFs need a SubDyn monopile "
                              "(floating platforms are not supported); got True")


def _check_aerodyn(ad: dict, ad_file: Path) -> None:
    """Finite airfoil tables and blade stations (a NaN is an error naming the table)."""
    afs = ad.get("af_data") or []
    names = ad.get("AFNames") or []
    for i, tabs in enumerate(afs):
        name = str(names[i]).strip('"') if i < len(names) else f"airfoil {i + 1}"
        for tab in (tabs if isinstance(tabs, list) else [tabs]):
            for key in ("Alpha", "Cl", "Cd", "Cm"):
                col = tab.get(key)
                if col is None:
                    continue
                a = np.asarray(col, dtype=float)
                if not np.all(np.isfinite(a)):
                    raise ConfigError(ad_file.parent / name, key, "expected finite numbers in the "
                                      f"polar table; got {np.count_nonzero(~np.isfinite(a))} NaN/inf")


def _servo_controller(srv: dict, srv_file: Path) -> Path:
    """The DISCON parameter file of a ServoDyn that calls a Bladed-style library."""
    if int(srv.get("PCMode", 0)) != 5 or int(srv.get("VSContrl", 0)) != 5:
        raise ConfigError(srv_file, "PCMode", "expected PCMode = 5 and VSContrl = 5 (a Bladed-style "
                          f"DISCON controller); got PCMode = {srv.get('PCMode')!r}, VSContrl = "
                          f"{srv.get('VSContrl')!r}")
    v = str(srv.get("DLL_InFile", "")).strip().strip('"')
    p = Path(v)
    if not p.is_absolute():
        p = srv_file.parent / p
    if not p.is_file():
        raise ConfigError(srv_file, "DLL_InFile", f"expected the controller's parameter file; got {p} "
                          "(not found)")
    return p.resolve()


def read_deck(fst: str | Path) -> DeckData:
    fst = Path(fst).expanduser()
    if not fst.is_file():
        raise ConfigError(fst, None, "OpenFAST main input file not found")
    rd = _Reader(fst)
    rd.run("OpenFAST main", fst, rd.r.read_MainInput)
    vt, f = rd.vt, rd.vt["Fst"]
    ed_file = rd.file("EDFile")
    rd.run("ElastoDyn", ed_file, rd.r.read_ElastoDyn, str(ed_file))
    ed = vt["ElastoDyn"]
    _check_supported(fst, f, ed, ed_file)
    for key in ("BldFile1", "TwrFile"):
        p = Path(str(ed.get(key, "")).strip('"'))
        p = p if p.is_absolute() else ed_file.parent / p
        rd.run("ElastoDyn " + ("blade" if key == "BldFile1" else "tower"), p,
               rd.r.read_ElastoDynBlade if key == "BldFile1" else rd.r.read_ElastoDynTower, str(p))
    if isinstance(vt["ElastoDynBlade"], list):
        vt["ElastoDynBlade"] = vt["ElastoDynBlade"][0]
    if f.get("CompInflow") == 1:
        rd.run("InflowWind", rd.file("InflowFile"), rd.r.read_InflowWind)
    ad_file = rd.file("AeroFile")
    rd.run("AeroDyn", ad_file, rd.r.read_AeroDyn)
    srv_file = rd.file("ServoFile")
    rd.run("ServoDyn", srv_file, rd.r.read_ServoDyn)
    if f.get("CompSub") == 1:
        rd.run("SubDyn", rd.file("SubFile"), rd.r.read_SubDyn, str(rd.file("SubFile")))
        # HydroDyn's layout changes between OpenFAST versions; wtsim takes its monopile's
        # hydrodynamic coefficients from the process file, so an unreadable one is kept out
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                rd.r.read_HydroDyn(str(rd.file("HydroFile")))
        except Exception:
            vt["HydroDyn"] = {}
    ad, srv = vt["AeroDyn"], vt["ServoDyn"]
    for key in _AD_ENV_KEYS:
        if _is_default(ad.get(key)):
            ad[key] = f.get(key)
    _check_aerodyn(ad, ad_file)
    discon_in = _servo_controller(srv, srv_file)
    bl = vt["ElastoDynBlade"]

    tip = _num(ed, "TipRad", ed_file)
    hub = _num(ed, "HubRad", ed_file)
    pc_key = "PreCone(1)" if "PreCone(1)" in ed else "PreCone1"
    precone = np.radians(_num(ed, pc_key, ed_file))
    nb = int(_num(ed, "NumBl", ed_file))
    blade_file = ed_file.parent / str(ed.get("BldFile1", "")).strip('"')
    fract, mass_den = _table(bl, "BlFract", blade_file), _table(bl, "BMassDen", blade_file)
    if fract.size != mass_den.size or fract.size < 2 or np.any(np.diff(fract) < 0) or \
            not (fract[0] >= 0 and fract[-1] <= 1) or np.any(mass_den < 0):
        raise ConfigError(blade_file, "BlFract", "expected BlFract rising from 0 to 1 with a BMassDen >= 0 at each "
                          f"station; got {fract.size} fractions and {mass_den.size} densities")
    m_b, j_b = blade_mass_and_inertia(fract, mass_den, _num(bl, "AdjBlMs", ed_file),
                                      tip, hub, precone, int(_num(ed, "BldNodes", ed_file)))
    if not (math.isfinite(m_b) and m_b > 0 and math.isfinite(j_b)):
        raise ConfigError(ed_file.parent / str(ed.get("BldFile1", "")).strip('"'), "BMassDen",
                          f"expected finite, positive mass densities (blade mass > 0); got a blade of {m_b:g} kg")
    tower_ht = _num(ed, "TowerHt", ed_file)
    twr2shft = _num(ed, "Twr2Shft", ed_file)
    overhang = _num(ed, "OverHang", ed_file)
    tilt = np.radians(_num(ed, "ShftTilt", ed_file))
    air = ad.get("AirDens")
    data = DeckData(
        fst_file=fst.resolve(),
        n_blades=nb,
        tip_radius_m=tip,
        hub_radius_m=hub,
        precone_rad=float(precone),
        shaft_tilt_rad=float(tilt),
        hub_height_m=tower_ht + twr2shft + overhang * np.sin(tilt),
        hub_mass_kg=_num(ed, "HubMass", ed_file),
        hub_inertia_kg_m2=_num(ed, "HubIner", ed_file),
        gen_inertia_kg_m2=_num(ed, "GenIner", ed_file),
        gearbox_ratio=_num(ed, "GBRatio", ed_file),
        gearbox_efficiency=_num(ed, "GBoxEff", ed_file, 100.0) / 100.0,
        shaft_stiffness_n_m_rad=_num(ed, "DTTorSpr", ed_file),
        shaft_damping_n_m_s_rad=_num(ed, "DTTorDmp", ed_file),
        blade_mass_kg=m_b,
        blade_inertia_kg_m2=j_b,
        gen_efficiency=_num(srv, "GenEff", srv_file) / 100.0,
        air_density_kg_m3=_num(ad, "AirDens", ad_file) if air is not None else _num(f, "AirDens", fst, 1.225),
        gravity_m_s2=_num(f, "Gravity", fst, _num(ed, "Gravity", ed_file, 9.80665)),
        tower_height_m=tower_ht,
        tower_base_height_m=_num(ed, "TowerBsHt", ed_file, 0.0),
        nacelle_mass_kg=_num(ed, "NacMass", ed_file),
        nacelle_yaw_inertia_kg_m2=_num(ed, "NacYIner", ed_file),
        hss_brake_torque_n_m=_num(srv, "HSSBrTqF", srv_file, 0.0),
        hss_brake_deploy_s=_num(srv, "HSSBrDT", srv_file, 0.0),
        discon_in=discon_in,
        individual_pitch=int(_num(srv, "Ptch_Cntrl", srv_file, 0.0)) == 1,
        kind="monopile" if f.get("CompSub") == 1 else "onshore",
        water_depth_m=_num(f, "WtrDpth", fst, 0.0),
        dofs=tuple((k, bool(ed.get(k, False))) for k in DOF_KEYS),
        raw=vt,
    )
    for name, key in (("tip_radius_m", "TipRad"), ("gen_inertia_kg_m2", "GenIner"),
                      ("gearbox_ratio", "GBRatio"), ("shaft_stiffness_n_m_rad", "DTTorSpr")):
        if not getattr(data, name) > 0:
            raise ConfigError(ed_file, key, f"expected a value > 0; got {getattr(data, name)}")
    if not 0 < data.gen_efficiency <= 1:
        raise ConfigError(srv_file, "GenEff", f"expected 0 < GenEff <= 100 %; got {data.gen_efficiency * 100:g}")
    return data
