"""Index layout of the flat per-floater parameter and state vectors used by the numba kernel.

Keeping the layout in one place lets the kernel (numba, no Python objects) and the Python
model builder agree on what each slot means. Units are SI as in the config.
"""

from __future__ import annotations

# --- per-floater parameter vector P ------------------------------------------------------
P_MINV = 0  # 9 slots: inverse of (rigid-body mass + A_inf), 3x3 row major, (X, Z, theta)
P_DAMP = 9  # 9 slots: linear damping matrix C, 3x3 row major, N s/m | N s | N m s/rad
P_L1 = 18  # m, anchor pin to keel pin at rest (geometric length, equilibrium)
P_L2 = 19  # m, keel to CoG
P_L0 = 20  # m, unstretched length of the elastic/lumped line at zero stroke
P_K = 21  # N/m, axial stiffness EA / L0 of the massless line
P_CAX = 22  # N s/m, axial damping of the line
P_TEQ = 23  # N, static tension at rest (buoyancy - weight)
P_WEIGHT = 24  # N, m g
P_DRAFT = 25  # m, draft at rest
P_KG = 26  # m, CoG above keel (= L2; kept separate for clarity in hydrostatics)
P_RHOG = 27  # N/m^3, rho g
P_FB0 = 28  # N, still-water buoyancy
P_GM0 = 29  # m, still-water metacentric height
P_STROKE = 30  # m, tensioner stroke limit (+-)
P_RATE = 31  # m/s, tensioner rate limit
P_TAU_S = 32  # s, tensioner lag
P_CMAX = 33  # N m s/rad, keel damper coefficient limit
P_TAU_C = 34  # s, damper valve lag
P_BAUM = 35  # 1/s, Baumgarte constant of the rigid constraint
P_HEIGHT = 36  # m, hull height
# lumped-mass line (tether="lumped"): N segments, N - 1 free nodes
P_SEG_L0 = 37  # m, unstretched segment length
P_EA = 38  # N, axial stiffness EA
P_SEG_C = 39  # N s/m, segment damping on its rate of elongation
P_NODE_M = 40  # kg, node mass (in air)
P_NODE_MA = 41  # kg, node added mass normal to the line
P_NODE_W = 42  # N, node weight less buoyancy
P_NODE_DRAG = 43  # kg/m, 1/2 rho C_dn d l0 (normal Morison drag)
P_AW = 44  # m^2, still-water waterplane area (frozen hydrostatics' heave restoring)
N_PARAM = 45

# --- state vector y ------------------------------------------------------------------------
Y_X, Y_Z, Y_TH = 0, 1, 2  # m, m, rad: CoG surge, heave (from rest), pitch
Y_VX, Y_VZ, Y_VTH = 3, 4, 5  # m/s, m/s, rad/s
Y_STROKE = 6  # m, tensioner stroke (positive pays out line: longer tether, lower tension)
Y_DAMPER = 7  # N m s/rad, present keel-damper coefficient
Y_RAD = 8  # first radiation-memory state; n_rad of them follow
# then, for the lumped line, 4 slots per free node from the anchor up: x, z, vx, vz

# --- model switches -----------------------------------------------------------------------
TETHER_RIGID, TETHER_ELASTIC, TETHER_LUMPED = 0, 1, 2
# hydrostatics: frozen at still water ("nc"), of the heaved and pitched hull (exact), or with
# the displaced volume and GM from the heave alone (the paper's model, physics.md sec. 4), or
# pitched plus the pressure over the wetted hull under the incident wave (`wetted`)
HYDRO_FROZEN, HYDRO_PITCHED, HYDRO_HEAVE, HYDRO_NONLINEAR = 0, 1, 2, 3

# --- recorded channels ----------------------------------------------------------------------
CHANNELS = ("pitch", "surge", "heave", "tether_angle", "tension")
C_PITCH, C_SURGE, C_HEAVE, C_ANGLE, C_TENSION = range(5)

# --- per-floater event counters --------------------------------------------------------------
E_TMIN = 0  # N, minimum tension seen
E_TMAX = 1  # N, maximum tension seen
E_SLACK_TIME = 2  # s, time spent slack (elastic/lumped) or with negative tension (rigid)
E_SLACK_EVENTS = 3  # number of taut -> slack transitions
E_NONFINITE = 4  # 1 if the state became non-finite or exploded (the floater is frozen)
E_SNAP_MAX = 5  # N, largest tension peak within 1 s after a slack period ended
E_SINCE_SLACK = 6  # s, time since the last slack period ended (internal)
E_WAS_SLACK = 7  # 1 while slack (internal)
E_FIRST_SLACK = 8  # s since reset when the tension first went slack / negative (-1: never)
E_CLOCK = 9  # s since reset (internal)
E_DAMPER_ENERGY = 10  # J, dissipated by the keel damper: c (relative rotation rate)^2 dt
E_RAM_WORK = 11  # J, positive work of the ram on the line: max(0, -T ds) per step
N_EVENTS = 12

# --- lumped line: rows of the per-lane block scratch (one column per floater of a block) -----
LN_AX, LN_AZ, LN_AVX, LN_AVZ = 0, 1, 2, 3  # anchor position (m) and velocity (m/s)
LN_KX, LN_KZ, LN_KVX, LN_KVZ = 4, 5, 6, 7  # keel pin position (m) and velocity (m/s)
LN_FDX, LN_FDZ = 8, 9  # N, force on the last free node (the keel damper's reaction)
LN_FX, LN_FZ, LN_TA = 10, 11, 12  # out: line force on the keel pin (N), anchor tension (N)
LN_L0, LN_K, LN_C, LN_W, LN_DRAG, LN_IM, LN_IMN = range(13, 20)  # segment l0 m, stiffness
# N/m, damping N s/m; node weight N, drag kg/m, 1/mass along and normal to the line 1/kg
LN_Q0, LN_Q1, LN_Q2 = 20, 21, 22  # floater's generalised force without the tether (N, N m)
LN_SN, LN_CS, LN_CD, LN_WREL = 23, 24, 25, 26  # sin, cos pitch; damper N m s/rad; rad/s
N_LANE = 27
LUMPED_BLOCK = 32  # floaters stepped together (SIMD lanes) by the lumped line's kernel
