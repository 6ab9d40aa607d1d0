"""Layout of the flat float64 arrays of the BEM kernels (report section 4.2, eqs. 4.28-4.35).

The parameter vector ``p`` (a header of scalars, then the element arrays, the polar rows
and the unsteady-airfoil coefficient rows), the state ``x`` (N annulus induction speeds,
then the unsteady-airfoil states), the block outputs ``y`` and the rotor evaluation's work
array, shared by the kernels of :mod:`wtsim.dynamics.aero.bem` (rotor loop and dynamic
inflow) and :mod:`wtsim.dynamics.aero.bem_unsteady` (unsteady airfoil states) and written
by the block adapter :mod:`wtsim.dynamics.aero.bem_block`; and the polar lookup on rows
stored flat in ``p`` (the linear interpolation of :func:`wtsim.dynamics.aero.airfoils.polar_lookup`
without slicing).
"""
from __future__ import annotations

from numba import njit

from wtsim.dynamics.aero.airfoils import aoa_locate

# ------------------------------------------------------------------ p layout
P_N, P_B, P_RHO, P_RTIP, P_RHUB, P_PRECONE, P_TILT, P_DYN, P_OBL = 0, 1, 2, 3, 4, 5, 6, 7, 8
P_C1, P_PSI1, P_C2, P_PSI2 = 9, 10, 11, 12
P_TIPLOSS, P_HUBLOSS, P_AIDRAG, P_TIDRAG, P_TANIND = 13, 14, 15, 16, 17
P_WINDMODE, P_NITER, P_RSWEPT, P_K23, P_W23, P_NGRID, P_SKEWMAX = 18, 19, 20, 21, 22, 23, 24
P_SPEC = 25          # 7 values: the angle-of-attack grid
P_SKEWMOM = 32       # 1: in-plane wind in the transport speed (report eq. 4.29), 0: axial only
P_ELASTIC = 33       # 1: element structural speeds and setting angles are inputs (BEMAeroElastic)
P_NACYAW = 34        # 1: the nacelle yaw angle is the last input (rotor yaw error = wind direction - yaw)
P_UA = 35            # 1: unsteady airfoil aerodynamics (Beddoes-Leishman, reduced; see the module notes)
P_SOUND = 36         # speed of sound [m/s] (Mach number of the unsteady airfoil model)
P_UACUT = 37         # |alpha| [rad] above which the airfoil is quasi-steady (AeroDyn UACutout)
P_UAUMIN = 38        # relative speed [m/s] below which the airfoil is quasi-steady
P_FIXIND = 39        # 1: AeroDyn's fixed inductions on the tip / hub radius (fixed_induction), 0: CCBlade's solve
HEADER = 40
# arrays after the header, each of length N: s, r, ds, chord, twist, fa, sigma, span, curve angle
# (AeroDyn BlCrvAng: the node's out-of-plane curvature, added to the precone like the elastic cone)
A_S, A_R, A_DS, A_CHORD, A_TWIST, A_FA, A_SIGMA, A_SPAN, A_CURVE = range(9)
N_ARRAYS = 9

# output layout (bem_block): 7 scalars, then 8 element arrays of 3N, then 2 x 3 root moments
Y_TORQUE, Y_THRUST, Y_POWER, Y_TSR, Y_CP, Y_CT, Y_ABNORMAL = range(7)
Y_SCALARS = 7
N_ELEM_OUT = 8       # fn, fl, m, aoa, a, cl, cd, flag

# unsteady airfoil: coefficient rows after the polars (each N), airfoils.UA_ROWS order + enabled
U_A0, U_CNA, U_CD0, U_ETA, U_TF0, U_TP, U_A1, U_A2, U_B1, U_B2, U_ON = range(11)
N_UA_ROWS = 11
# ... and its states after the N induction states, each 3N (blade-major): two Kelvin-chain
# lags of the angle of attack, the lagged normal coefficient C_n', the separation points f'', f''_c
S_Z1, S_Z2, S_CNP, S_FF, S_FC = range(5)
N_UA_STATES = 5
WORK_ROWS = 15                 # work array: 9 N annulus sums + alpha and W per blade element (6 N)

OBL_NONE, OBL_GLAUERT, OBL_SCHEPERS = 0, 1, 2


@njit(cache=True, inline="always")
def _lookup_flat(alpha, p, ocl, ocd, ocm, spec):
    """polar_lookup on rows stored flat in ``p`` at offsets ocl/ocd/ocm (no slicing)."""
    i, f, h = aoa_locate(alpha, spec)
    c0 = p[ocl + i]
    c1 = p[ocl + i + 1]
    d0 = p[ocd + i]
    d1 = p[ocd + i + 1]
    m0 = p[ocm + i]
    m1 = p[ocm + i + 1]
    return c0 + f * (c1 - c0), d0 + f * (d1 - d0), m0 + f * (m1 - m0), (c1 - c0) / h, (d1 - d0) / h
