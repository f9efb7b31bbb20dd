"""Named layouts of the filter kernels: state indices, block slots, measurement rows, tuning.

numba treats module-level integers as compile-time constants, so the kernels index with these
names at no cost; nothing else in ``man_sim.nav`` writes a bare offset. Every layout here is a
tuple of names plus the integer constants generated from it, so the two cannot drift apart.

Navigation state (always first, thesis §2.4.3)::

    x[:9] = [lat lon h vN vE vD φ θ ψ]      rad, rad, m (WGS84), m/s NED, rad (Euler 3-2-1)

Further state blocks sit after it at offsets the registry (:mod:`man_sim.nav.registry`) computes
per architecture; the kernel receives them as the integer vector ``lay`` indexed by the
``B_*`` slots below (``-1`` = block absent).

Measurement rows of the strapdown kernel (:mod:`man_sim.nav.strapdown`) have fixed positions in
its innovation output (``INN[k, M_*]``, NaN where a row was not used that step); in the update
they are packed air, baro, mag, gps, then force (last, so that its innovation gate can drop
it), skipping absent rows.
"""

from __future__ import annotations

from man_sim.core import truth as T

# fmt: off
# ---------------------------------------------------------------- navigation state (9)
NAV_NAMES: tuple[str, ...] = T.NAV
LAT, LON, H, VN, VE, VD, ROLL, PITCH, YAW = range(9)
NAV = len(NAV_NAMES)
#: The states a GPS fix measures (position, then NED velocity): the GPS rows, in order.
GPS_NAMES: tuple[str, ...] = T.POSITION + T.VELOCITY
#: Offsets of the GPS rows within the kind, and the state each one measures.
G_LAT, G_LON, G_H, G_VN, G_VE, G_VD = range(6)
GPS_STATES: tuple[int, ...] = tuple(NAV_NAMES.index(n) for n in GPS_NAMES)
N_GPS = len(GPS_NAMES)
#: The VDM's control vector (``ctrl[k, CTRL_*]``): elevator, aileron, rudder (rad), throttle.
CTRL_NAMES: tuple[str, ...] = T.CONTROLS
CTRL_DE, CTRL_DA, CTRL_DR, CTRL_THROTTLE = range(4)
#: The INS step's output tuple (:func:`man_sim.nav.ins.ins_step_core`): position, NED velocity,
#: then the attitude as the unit quaternion q_b^n.
INS_OUT_NAMES: tuple[str, ...] = T.POSITION + T.VELOCITY + ("q0", "q1", "q2", "q3")
O_LAT, O_LON, O_H, O_VN, O_VE, O_VD, O_Q0, O_Q1, O_Q2, O_Q3 = range(10)
#: The wind sensitivities the R terms of a step use (``wsen``, :func:`man_sim.nav.strapdown.
#: wind_sensitivity`): the three force rows, then the three air-data rows.
WSEN_NAMES: tuple[str, ...] = ("fx", "fy", "fz", "tas", "alpha", "beta")
WS_FX, WS_FY, WS_FZ, WS_TAS, WS_ALPHA, WS_BETA = range(6)

# ---------------------------------------------------------------- block slots of ``lay``
#: Block slots in the kernel's ``lay`` vector (the offset of the block's first state, or -1).
BLOCK_SLOTS: tuple[str, ...] = (
    "gyro_bias", "accel_bias", "gyro_scale", "wind", "baro_bias", "airspeed_scale", "rates",
    "accel_scale", "mag_bias", "model_force", "airspeed_bias", "vane_bias", "mag_declination",
    "wind_mean",
)
N_SLOTS = len(BLOCK_SLOTS)
(B_GYRO_BIAS, B_ACCEL_BIAS, B_GYRO_SCALE, B_WIND, B_BARO_BIAS, B_AIRSPEED_SCALE, B_RATES,
 B_ACCEL_SCALE, B_MAG_BIAS, B_MODEL_FORCE, B_AIRSPEED_BIAS, B_VANE_BIAS,
 B_MAG_DECLINATION, B_WIND_MEAN) = range(N_SLOTS)

# ---------------------------------------------------------------- strapdown measurement rows
#: Row kinds of the strapdown formulation, with their sizes, in packing order.
ROW_KINDS: tuple[tuple[str, int], ...] = (
    ("force", 3),  # specific force f~ = Δv/dt vs the VDM's F/m (+ accel bias, scale)
    ("air", 3),  # pitot V, vanes α, β vs the air-relative velocity of the state
    ("baro", 1),  # barometric height vs h (+ baro bias)
    ("mag", 3),  # magnetometer field (unit) vs C_n^b m^n
    ("gps", 6),  # GPS lat, lon, h, vN, vE, vD (while GPS is valid)
    ("pitot", 1),  # pitot airspeed alone (the air-data EKF: no vanes)
    ("beta0", 1),  # synthetic sideslip: beta = 0 as a measurement (PX4 EKF2, ArduPilot EKF3)
    ("moment", 3),  # differenced gyro rates ω̇~ vs the VDM's J⁻¹(M − ω × Jω)
)
#: Row names, in the order of the innovation output.
MEAS_NAMES: tuple[str, ...] = (
    "fx", "fy", "fz", "tas", "alpha", "beta", "h_baro", "mx", "my", "mz",
    "gps_lat", "gps_lon", "gps_h", "gps_vn", "gps_ve", "gps_vd", "pitot_tas", "beta_synth",
    "wdot_p", "wdot_q", "wdot_r",
)
#: The first row of each kind in the innovation output (cumulative sizes, ROW_KINDS order).
M_FORCE, M_AIR, M_BARO, M_MAG, M_GPS, M_PITOT, M_BETA0, M_MOMENT = (sum(n for _, n in ROW_KINDS[:i]) for i in range(8))
M_MAX = len(MEAS_NAMES)
#: Row-kind flags in the kernel's ``flags`` vector (ROW_KINDS order).
F_FORCE, F_AIR, F_BARO, F_MAG, F_GPS, F_PITOT, F_BETA0, F_MOMENT = range(8)
N_KINDS = len(ROW_KINDS)
#: The first row and the size of each kind, by flag.
ROW_START: tuple[int, ...] = tuple(sum(n for _, n in ROW_KINDS[:i]) for i in range(N_KINDS))
ROW_SIZE: tuple[int, ...] = tuple(n for _, n in ROW_KINDS)

# ---------------------------------------------------------------- strapdown tuning vector
#: Scalars of the strapdown kernel's ``tune`` vector (SI; variances unless said otherwise).
TUNE_NAMES: tuple[str, ...] = (
    "r_fx", "r_fy", "r_fz",  # force-row noise (m/s²)²: accel white noise + model floor
    "vdm_k",  # ε²·k_vdm: told VDM relative error² times its correlation count (see tuning)
    "r_tas", "r_alpha", "r_beta",  # air-data noise (m/s)², rad², rad²
    "r_baro",  # altimeter (m²)
    "r_mag",  # magnetometer, per axis (unit field)²
    "r_gps_lat", "r_gps_lon", "r_gps_h", "r_gps_v",  # GPS rad², rad², m², (m/s)²
    "accel_sf_q", "accel_sf_r", "accel_sf_tau",  # accel scale/misalignment off the lift axis
    "wind_sigma2_k",  # unknown wind σ²·k for architectures without wind states ((m/s)²)
    "force_gate",  # χ²(3) gate of the force rows' normalised innovation (0: no gate)
    "turb_x", "turb_y", "turb_z",  # sub-step turbulence as an equivalent wind error² ((m/s)²)
    "wind_gm_tau_h", "wind_gm_tau_v",  # turbulence Gauss-Markov correlation times (s; 0: walk)
    "wind_gm_var_h", "wind_gm_var_v",  # ... and its stationary variances about the mean ((m/s)²)
    "yaw_consider",  # 1: yaw is a Schmidt consider state of the outage updates (see strapdown)
    "r_beta0",  # synthetic sideslip (rad²)
    "model_tau",  # correlation time (s) of the VDM's structural force residual (Gauss-Markov)
    "r_mom_p", "r_mom_q", "r_mom_r",  # moment rows: differencing noise + floor ((rad/s²)²)
    "mom_turb_p", "mom_turb_q", "mom_turb_r",  # unknown turbulence rates² ((rad/s)², moment rows)
)
N_TUNE = len(TUNE_NAMES)
(T_R_FX, T_R_FY, T_R_FZ, T_VDM_K, T_R_TAS, T_R_ALPHA, T_R_BETA, T_R_BARO, T_R_MAG, T_R_GPS_LAT, T_R_GPS_LON,
 T_R_GPS_H, T_R_GPS_V, T_ACCEL_SF_Q, T_ACCEL_SF_R, T_ACCEL_SF_TAU, T_WIND_SIGMA2_K, T_FORCE_GATE, T_TURB_X, T_TURB_Y,
 T_TURB_Z, T_WIND_GM_TAU_H, T_WIND_GM_TAU_V, T_WIND_GM_VAR_H, T_WIND_GM_VAR_V, T_YAW_CONSIDER, T_R_BETA0,
 T_MODEL_TAU, T_R_MOM_P, T_R_MOM_Q, T_R_MOM_R, T_MOM_TURB_P, T_MOM_TURB_Q,
 T_MOM_TURB_R) = range(N_TUNE)

# ---------------------------------------------------------------- thesis formulation
#: Thesis state (eq. 2.35): the navigation state plus the rate states p, q, r (rad/s).
THESIS_STATE_NAMES: tuple[str, ...] = NAV_NAMES + ("p", "q", "r")
P, Q, R = (THESIS_STATE_NAMES.index(n) for n in ("p", "q", "r"))
#: Thesis measurement rows (eq. 2.36-2.41; an architecture uses a subset).
THESIS_MEAS_NAMES: tuple[str, ...] = (
    "dvn", "dve", "dvd", "droll", "dpitch", "dyaw", "p", "q", "r", "u", "v", "w", "h",
)
# fmt: on
# fmt: off
# =============================================================================================
# thesis formulation work arrays (man_sim.nav.thesis)
# =============================================================================================
# The thesis kernel runs the INS and the VDM over all sigma points at once in *state-major*
# flat arrays: element [row, s] at ``row * NS_THESIS + s``, s the sigma point. The constants
# below are the *offsets* of the rows (row index × NS_THESIS), each array's generated from its
# name tuple, so ``A[ROW + s]`` is the element of sigma point s; a block of rows that mirrors
# another layout (the state, a sin/cos table) is a tuple of names with the same generator.
# Pairs are always sin before cos.


def _offsets(names: tuple[str, ...], base: int = 0) -> tuple[int, ...]:
    """Offsets ``base + i·NS_THESIS`` of the rows ``names`` (one per name)."""
    return tuple(base + i * NS_THESIS for i in range(len(names)))


#: States of the thesis filter (12).
N_THESIS: int = len(THESIS_STATE_NAMES)
#: Sigma points of the thesis' 12-state filter (2n + 1): the fixed row length of every
#: state-major work array of the thesis kernel (a compile-time constant, so the loops over the
#: points vectorise with constant strides).
NS_THESIS: int = 2 * N_THESIS + 1

#: ``XT`` (sigma points), ``YT`` (VDM prediction), the VDM's ``D`` (ẋ) and ``XM`` (midpoint):
#: the 12 thesis states in :data:`THESIS_STATE_NAMES` order.
(X_LAT, X_LON, X_H, X_VN, X_VE, X_VD, X_ROLL, X_PITCH, X_YAW, X_P, X_Q,
 X_R) = _offsets(THESIS_STATE_NAMES)
X_SIZE = N_THESIS * NS_THESIS

#: ``TR``: sin/cos of the latitude and of the *half* Euler angles at the sigma points (the INS
#: quaternion is built from the half angles; :func:`man_sim.nav.thesis.sigma_trig_nb`).
TR_ROWS: tuple[str, ...] = (
    "sin_lat", "cos_lat", "sin_hroll", "cos_hroll", "sin_hpitch", "cos_hpitch",
    "sin_hyaw", "cos_hyaw",
)
(TR_SIN_LAT, TR_COS_LAT, TR_SIN_HROLL, TR_COS_HROLL, TR_SIN_HPITCH, TR_COS_HPITCH,
 TR_SIN_HYAW, TR_COS_HYAW) = _offsets(TR_ROWS)
TR_SIZE = len(TR_ROWS) * NS_THESIS

#: The angles of the TR pairs, in order (sin row, cos row, state index in x): latitude, then
#: the half Euler angles.
TR_PAIRS: tuple[tuple[int, int, int], ...] = (
    (TR_SIN_LAT, TR_COS_LAT, LAT), (TR_SIN_HROLL, TR_COS_HROLL, ROLL),
    (TR_SIN_HPITCH, TR_COS_HPITCH, PITCH), (TR_SIN_HYAW, TR_COS_HYAW, YAW),
)

#: ``SC`` (prior sigma points) and the VDM's ``TM`` (its midpoint): sin/cos of the Euler angles
#: and of the latitude, the trig the VDM takes.
SC_ROWS: tuple[str, ...] = (
    "sin_roll", "cos_roll", "sin_pitch", "cos_pitch", "sin_yaw", "cos_yaw", "sin_lat", "cos_lat",
)
(SC_SIN_ROLL, SC_COS_ROLL, SC_SIN_PITCH, SC_COS_PITCH, SC_SIN_YAW, SC_COS_YAW, SC_SIN_LAT,
 SC_COS_LAT) = _offsets(SC_ROWS)
SC_SIZE = len(SC_ROWS) * NS_THESIS
#: The angles of the SC pairs, in order (sin row, cos row, state row of XT): the VDM's midpoint
#: gets its sin/cos from these by angle addition.
SC_PAIRS: tuple[tuple[int, int, int], ...] = (
    (SC_SIN_ROLL, SC_COS_ROLL, X_ROLL), (SC_SIN_PITCH, SC_COS_PITCH, X_PITCH),
    (SC_SIN_YAW, SC_COS_YAW, X_YAW), (SC_SIN_LAT, SC_COS_LAT, X_LAT),
)

#: ``FT``: the INS output of every sigma point (position, velocity, the quaternion q_b^n).
FT_ROWS: tuple[str, ...] = ("lat", "lon", "h", "vn", "ve", "vd", "q0", "q1", "q2", "q3")
FT_LAT, FT_LON, FT_H, FT_VN, FT_VE, FT_VD, FT_Q0, FT_Q1, FT_Q2, FT_Q3 = _offsets(FT_ROWS)
FT_SIZE = len(FT_ROWS) * NS_THESIS

#: The VDM's air data ``A`` (and ``A0``, that of the first evaluation): air-relative body
#: velocity u v w, airspeed V, α, β and sin/cos α.
AIR_ROWS: tuple[str, ...] = ("u", "v", "w", "tas", "alpha", "beta", "sin_alpha", "cos_alpha")
A_U, A_V, A_W, A_TAS, A_ALPHA, A_BETA, A_SIN_ALPHA, A_COS_ALPHA = _offsets(AIR_ROWS)
A_SIZE = len(AIR_ROWS) * NS_THESIS

#: The VDM's scratch ``W`` (:func:`man_sim.nav.thesis.vdm_soa_work`): blocks D (ẋ), XM
#: (midpoint state), TM (midpoint sin/cos), A0 and A (air data of the two evaluations).
VDM_WORK_BLOCKS: tuple[tuple[str, int], ...] = (
    ("D", X_SIZE), ("XM", X_SIZE), ("TM", SC_SIZE), ("A0", A_SIZE), ("A", A_SIZE),
)
W_D, W_XM, W_TM, W_A0, W_A = (sum(n for _, n in VDM_WORK_BLOCKS[:i]) for i in range(5))
W_SIZE = sum(n for _, n in VDM_WORK_BLOCKS)

#: Column groups of the thesis kernel's predicted-measurement rows ``Hz`` (eq. 2.36-2.41, in
#: :data:`THESIS_MEAS_NAMES` order; an architecture uses a subset, packed in this order):
#: v_INS − v_VDM (3), wrap(Φ_INS − Φ_VDM) (3), p q r (3), u v w (3), h (1) — each at its first row.
THESIS_ROW_GROUPS: tuple[tuple[str, str], ...] = (
    ("DV", "dvn"), ("DATT", "droll"), ("RATES", "p"), ("UVW", "u"), ("ALT", "h"),
)
H_DV, H_DATT, H_RATES, H_UVW, H_ALT = (THESIS_MEAS_NAMES.index(first) for _, first in THESIS_ROW_GROUPS)
H_MAX = len(THESIS_MEAS_NAMES)
# fmt: on
