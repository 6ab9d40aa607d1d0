"""The rated data of a turbine that the sizing of its devices needs.

:class:`RatedData` holds what an OpenFAST deck (ElastoDyn, ServoDyn, AeroDyn), its
ROSCO ``DISCON.IN`` and its Cp/Ct/Cq table say about a turbine, in SI units; every
field's docstring names where it is read.  Nothing here is sized: the device laws in
the sibling modules take a :class:`RatedData` and return their sections.

Report chapter 3 derives every device's model constants from rated and catalogue
data; this is the turbine-side half of those data.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

G = 9.80665           # standard gravity [m/s^2]


@dataclass(frozen=True)
class RatedData:
    """Rated data of a turbine (SI).  Read by ``wtsim init`` from the deck.

    Attributes (source in brackets):

    rated_power_w
        Rated electrical power [ROSCO DISCON.IN ``VS_RtPwr``].
    rated_gen_speed_rad_s
        Rated generator (HSS) speed [DISCON.IN ``PC_RefSpd`` / ``VS_RefSpd``].
    min_gen_speed_rad_s
        Lowest generator speed in operation [DISCON.IN ``VS_MinOMSpd``, or the
        baseline controller's cut-in speed ``VS_CtInSp``].
    gear_ratio
        HSS / LSS speed ratio [ElastoDyn ``GBRatio``]; 1.0 is a direct drive.
    gearbox_efficiency
        ElastoDyn ``GBoxEff`` / 100.  1.0 when the deck lumps the gearbox loss into
        the generator efficiency (the NREL 5-MW).
    generator_efficiency
        ServoDyn ``GenEff`` / 100 (= DISCON.IN ``VS_GenEff`` / 100).
    rotor_diameter_m
        2 x ElastoDyn ``TipRad``.
    hub_height_m
        ElastoDyn ``TowerHt + Twr2Shft + OverHang sin(ShftTilt)``.
    n_blades
        ElastoDyn ``NumBl``.
    blade_mass_kg
        One blade, ElastoDyn blade file ``BMassDen`` integrated over the flexible
        length, times ``AdjBlMs`` (as ElastoDyn does).
    hub_mass_kg
        ElastoDyn ``HubMass``.
    rotor_inertia_kg_m2
        Blades and hub about the shaft [ElastoDyn blade integration + ``HubIner``;
        DISCON.IN ``WE_Jtot`` minus the generator's share].
    gen_inertia_kg_m2
        Generator rotor about the HSS [ElastoDyn ``GenIner``].
    nacelle_mass_kg
        ElastoDyn ``NacMass``.
    nacelle_yaw_inertia_kg_m2
        ElastoDyn ``NacYIner``.
    tower_top_diameter_m
        AeroDyn tower table ``TwrDiam`` at the top node.
    hss_brake_torque_n_m
        Fully deployed HSS brake torque [ServoDyn ``HSSBrTqF``]; ``None`` (or 0)
        when the deck gives none (``HSSBrMode`` 0 with a placeholder value): the
        sizing then sizes it.
    hss_brake_deploy_s
        Time to full brake deployment [ServoDyn ``HSSBrDT``]; ``None`` if not given.
    max_pitch_rate_rad_s
        Pitch rate limit [DISCON.IN ``PC_MaxRat``].
    min_pitch_rad, max_pitch_rad
        Pitch limits of the controller [DISCON.IN ``PC_MinPit``, ``PC_MaxPit``].
    rated_wind_m_s
        Lowest wind at which rated power is reached: 1/2 rho pi R^2 V^3 Cp(lambda =
        Omega_rat R / V, fine pitch) = P / (GenEff GBoxEff) on the Cp/Ct table.
    rated_thrust_n
        Rotor thrust at rated wind: 1/2 rho pi R^2 V^2 Ct at the same point of the
        Cp/Ct table (or the turbine's documented operating data).
    """

    rated_power_w: float
    rated_gen_speed_rad_s: float
    min_gen_speed_rad_s: float
    gear_ratio: float
    gearbox_efficiency: float
    generator_efficiency: float
    rotor_diameter_m: float
    hub_height_m: float
    n_blades: int
    blade_mass_kg: float
    hub_mass_kg: float
    rotor_inertia_kg_m2: float
    gen_inertia_kg_m2: float
    nacelle_mass_kg: float
    nacelle_yaw_inertia_kg_m2: float
    tower_top_diameter_m: float
    max_pitch_rate_rad_s: float
    min_pitch_rad: float
    max_pitch_rad: float
    rated_wind_m_s: float
    rated_thrust_n: float
    hss_brake_torque_n_m: float | None = None
    hss_brake_deploy_s: float | None = None

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if v is None and f.name in ("hss_brake_torque_n_m", "hss_brake_deploy_s"):
                continue
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"rated data: {f.name} must be a finite number, got {v!r}")
        positive = [f.name for f in fields(self) if f.name not in (
            "min_pitch_rad", "max_pitch_rad", "hss_brake_torque_n_m", "hss_brake_deploy_s", "min_gen_speed_rad_s")]
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"rated data: {name} must be > 0, got {getattr(self, name)!r}")
        if not 0 <= self.min_gen_speed_rad_s < self.rated_gen_speed_rad_s:
            raise ValueError("rated data: min_gen_speed_rad_s must be in [0, rated_gen_speed_rad_s)")
        if self.gear_ratio < 1.0:
            raise ValueError(f"rated data: gear_ratio must be >= 1 (1 = direct drive), got {self.gear_ratio}")
        for name in ("gearbox_efficiency", "generator_efficiency"):
            if not 0.5 < getattr(self, name) <= 1.0:
                raise ValueError(f"rated data: {name} must be in (0.5, 1], got {getattr(self, name)}")
        if not self.min_pitch_rad < self.max_pitch_rad:
            raise ValueError("rated data: min_pitch_rad must be below max_pitch_rad")
        if int(self.n_blades) != self.n_blades:
            raise ValueError("rated data: n_blades must be a whole number")

    # ------------------------------------------------------------------ derived
    @property
    def direct_drive(self) -> bool:
        return self.gear_ratio == 1.0

    @property
    def rotor_radius_m(self) -> float:
        return 0.5 * self.rotor_diameter_m

    @property
    def rated_rotor_speed_rad_s(self) -> float:
        return self.rated_gen_speed_rad_s / self.gear_ratio

    @property
    def rated_torque_n_m(self) -> float:
        """Rated generator torque at the HSS, P / (GenEff Omega_gen) (ROSCO ``VS_RtTq``)."""
        return self.rated_power_w / (self.generator_efficiency * self.rated_gen_speed_rad_s)

    @property
    def rated_gen_mech_power_w(self) -> float:
        """Generator shaft power at rated, P / GenEff (the NREL baseline's ``VS_RtPwr``)."""
        return self.rated_power_w / self.generator_efficiency

    @property
    def rated_lss_torque_n_m(self) -> float:
        """LSS torque the generator side takes at rated, VS_RtTq x GBRatio (the gearbox
        loss torque acts on the drive train on top of it)."""
        return self.rated_torque_n_m * self.gear_ratio

    @property
    def rotor_mass_kg(self) -> float:
        return self.n_blades * self.blade_mass_kg + self.hub_mass_kg

    @property
    def tower_top_mass_kg(self) -> float:
        """Rotor and nacelle: what the yaw bearing carries."""
        return self.rotor_mass_kg + self.nacelle_mass_kg

    @property
    def hss_inertia_kg_m2(self) -> float:
        """Drive-train inertia referred to the HSS: GenIner + J_rotor / GBRatio^2."""
        return self.gen_inertia_kg_m2 + self.rotor_inertia_kg_m2 / self.gear_ratio ** 2

    @property
    def stop_energy_j(self) -> float:
        """Kinetic energy of the drive train at rated speed, 1/2 J_hss Omega_gen^2."""
        return 0.5 * self.hss_inertia_kg_m2 * self.rated_gen_speed_rad_s ** 2
