"""The MAN filters' public API: inputs, results and one run of either formulation.

Two formulations (:mod:`man_sim.nav.registry`) share this API:

* :func:`run_strapdown` — the default: the strapdown INS on the IMU's corrected increments with
  the VDM as a specific-force measurement model, over any state blocks
  (:mod:`man_sim.nav.strapdown`, tuning derived by :mod:`man_sim.nav.tuning`);
* :func:`run_man` — the thesis' eq. 2.35-2.41 (:mod:`man_sim.nav.thesis`), its 12-state filter
  and Table 4.1-style presets, kept bit for bit.

Both take plain arrays at the filter rate and return a :class:`ManResult`; a divergence is a
status (``diverged`` and the time), never an exception. :func:`filterpy_reference` is the
thesis model in filterpy's own ``UnscentedKalmanFilter`` (the oracle of ``tests/test_ukf.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

from man_sim.core.airframe import Airframe
from man_sim.core.attitude import wrap_pi_exact
from man_sim.core.jit import kernel_array
from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav import strapdown as SD
from man_sim.nav.ins import gyro_rates, ins_step
from man_sim.nav.thesis import _h_sigma, man_start, man_steps
from man_sim.nav.tuning import Tuning, thesis_tuning
from man_sim.nav.ukf import merwe_weights
from man_sim.nav.vdm import VDM

#: Thesis architecture → (uses airspeed/vanes, uses altimeter), from the registry.
ARCHS: dict[str, tuple[bool, bool]] = {
    n: (registry.get(n).uses("uvw"), registry.get(n).uses("h")) for n in registry.names("thesis")
}
_STATUS = {0: "ok", 1: "diverged", 2: "diverged", 3: "diverged"}
_WHY = {
    1: "state covariance not positive definite (Cholesky of (n+λ)P failed)",
    2: "innovation covariance not positive definite (Cholesky of S failed)",
    3: "non-finite state or covariance",
}


@dataclass
class ManInputs:
    """Everything the MAN filter consumes, at the filter rate (N samples, SI).

    ``t`` (N,) s; ``dv`` (N, 3) accelerometer increments (m/s) and ``gyro`` (N, 3) measured
    inertial rates (rad/s, the interval mean Δθ/dt), row k over (t[k-1], t[k]]; ``controls``
    (N, 4) δe, δa, δr (rad), δt (0..1) at t[k]; ``rho`` (N,) air density kg/m³; optional air data
    ``tas`` m/s, ``alpha``, ``beta`` rad and altimeter ``h`` m (NaN where no sample).
    """

    t: np.ndarray
    dv: np.ndarray
    gyro: np.ndarray
    controls: np.ndarray
    rho: np.ndarray
    tas: np.ndarray | None = None
    alpha: np.ndarray | None = None
    beta: np.ndarray | None = None
    h: np.ndarray | None = None


@dataclass
class ManResult:
    """A NavSolution-like MAN output: ``t`` (N,), ``x`` (N, n) (``labels``), ``P_diag`` (N, n),
    ``innov`` (N, m) (``meas_names``, NaN for rows not used that step), ``status``
    (``ok``/``diverged``), ``message``, ``t_fail`` (s, NaN if ok), ``arch``; ``P9`` (K, 9, 9)
    the navigation block of P every ``meta["p9_every"]`` steps (strapdown only, else None).
    Thesis runs have the 12 :data:`~man_sim.nav.layout.THESIS_STATE_NAMES` and the 13
    :data:`~man_sim.nav.layout.THESIS_MEAS_NAMES`."""

    t: np.ndarray
    x: np.ndarray
    P_diag: np.ndarray
    innov: np.ndarray
    status: str
    message: str
    arch: str
    t_fail: float = math.nan
    meta: dict = field(default_factory=dict)
    P9: np.ndarray | None = None
    labels: tuple[str, ...] = L.THESIS_STATE_NAMES
    meas_names: tuple[str, ...] = L.THESIS_MEAS_NAMES


@dataclass
class StrapdownInputs:
    """What the strapdown filter consumes, at the filter rate (N samples, SI; row k over
    (t[k-1], t[k]], row 0 ignored for the increments).

    ``t`` (N,) s; ``dv`` (N, 3) accelerometer and ``dth`` (N, 3) gyro increments (m/s, rad), as
    the IMU gives them (or corrected by a calibration the architecture does not estimate);
    ``controls`` (N, 4) δe, δa, δr (rad), δt (0..1) at t[k]; ``rho`` (N,) kg/m³; ``tas`` m/s,
    ``alpha``, ``beta`` rad, ``h`` m (altimeter), ``mag`` (N, 3) the body field divided by
    |mⁿ| and ``gps`` (N, 6) lat, lon (rad), h (m), vN, vE, vD (m/s): NaN where no sample.
    """

    t: np.ndarray
    dv: np.ndarray
    dth: np.ndarray
    controls: np.ndarray
    rho: np.ndarray
    tas: np.ndarray | None = None
    alpha: np.ndarray | None = None
    beta: np.ndarray | None = None
    h: np.ndarray | None = None
    mag: np.ndarray | None = None
    gps: np.ndarray | None = None
    # <recipe: the input of a new row kind>


def run_strapdown(
    inputs: StrapdownInputs,
    arch: str | registry.Architecture,
    airframe: Airframe,
    x0,
    P0,
    tun: Tuning,
    sigma=(0.5, 2.0, 0.0),
    p9_every: int = 10,
    t_consider: float = -math.inf,
) -> ManResult:
    """Run a strapdown-formulation architecture (:mod:`man_sim.nav.strapdown`).

    Parameters
    ----------
    inputs : :class:`StrapdownInputs`
    arch : a ``strapdown`` name of :data:`man_sim.nav.registry.ARCHITECTURES`, or such an
        :class:`~man_sim.nav.registry.Architecture` (e.g. one
        :func:`man_sim.nav.tuning.carried` returned)
    airframe : the VDM's :class:`~man_sim.core.airframe.Airframe` (perturbed for coefficient error)
    x0 : (n,) initial state in the architecture's layout; P0 : (n,) variances or (n, n)
    tun : :class:`~man_sim.nav.tuning.Tuning` from :func:`man_sim.nav.tuning.derive`
    sigma : Merwe (α, β, κ)
    p9_every : keep the 9×9 navigation block of P every this many steps (NEES)
    t_consider : time (s) from which the consider blocks are frozen: the GPS outage (−inf:
        from the start, for a filter that never had GPS); the ``ALWAYS_CONSIDER`` blocks of
        :mod:`man_sim.nav.registry` are frozen from the start whatever it is

    The same arithmetic as stepping :class:`man_sim.nav.online.OnlineStrapdown` through the
    samples: both run :func:`man_sim.nav.strapdown.strapdown_steps` on a :func:`strapdown_setup`.
    """
    su = strapdown_setup(inputs, arch, airframe, x0, P0, tun, sigma, p9_every, t_consider)
    N = len(su.inp.t)
    x, P, w, X, Pd, P9, INN = SD.strapdown_start(su.cfg, su.x0, su.P0, N)
    code, kf = SD.strapdown_steps(1, N, su.inp, su.model, su.cfg, x, P, w, X, Pd, P9, INN)
    return strapdown_result(su, X, Pd, P9, INN, int(code), int(kf), int(SD.n_gated(w)))


@dataclass
class StrapdownSetup:
    """The strapdown kernel's arguments for one run (:func:`strapdown_setup`): the architecture,
    the kernel's :class:`~man_sim.nav.strapdown.Inputs`, :class:`~man_sim.nav.strapdown.Model`
    and :class:`~man_sim.nav.strapdown.Config`, the initial state ``x0`` (n,) and covariance
    ``P0`` (n, n), NED, and the run's ``meta`` (tuning, sigma-point parameters)."""

    arch: registry.Architecture
    inp: SD.Inputs
    model: SD.Model
    cfg: SD.Config
    x0: np.ndarray
    P0: np.ndarray
    meta: dict


def strapdown_setup(inputs, arch, airframe, x0, P0, tun, sigma, p9_every, t_consider):
    """The kernel's arguments (:class:`StrapdownSetup`) of :func:`run_strapdown`'s parameters, all
    required here, checked."""
    a = arch if isinstance(arch, registry.Architecture) else registry.get(arch)
    if a.formulation != "strapdown":
        raise ValueError(f"{a.name!r} is a {a.formulation} architecture: use run_man")
    n = a.n
    t = kernel_array(inputs.t)
    N = len(t)
    P0 = np.asarray(P0, dtype=np.float64)
    P0 = np.diag(P0) if P0.ndim == 1 else P0
    if P0.shape != (n, n) or np.shape(x0) != (n,) or np.shape(tun.q) != (n,):
        raise ValueError(f"{a.name}: x0, P0 and the tuning must have the layout's {n} states")
    flags = np.array([a.uses(r) for r, _ in L.ROW_KINDS], dtype=np.int64)
    Wm, Wc, lam = merwe_weights(n, *sigma)
    vdm = VDM(airframe)
    dv = _arr(inputs.dv, N, (3,))
    inp = SD.Inputs(
        t,
        dv,
        _arr(inputs.dth, N, (3,)),
        _arr(inputs.controls, N, (4,)),
        _arr(inputs.rho, N),
        measurement_matrix(inputs, t, dv),
    )
    model = SD.Model(
        kernel_array(vdm.cv),
        kernel_array(vdm.pv),
        kernel_array(tun.mag_ref),
        kernel_array(vdm.J.ravel()),
        kernel_array(vdm.Jinv.ravel()),
    )
    cons, t_cons = a.layout().consider_times(t_consider)
    cfg = SD.Config(
        a.layout().slots(),
        flags,
        kernel_array(tun.tune),
        kernel_array(tun.q),
        Wm,
        Wc,
        lam,
        a.layout().n_dynamic,
        int(p9_every),
        cons,
        t_cons,
        float(t_consider),
    )
    meta = {
        "q": tun.q.tolist(),
        "tune": dict(zip(L.TUNE_NAMES, tun.tune.tolist(), strict=True)),
        "sigma": dict(zip(("alpha", "beta", "kappa"), sigma, strict=True)),
        "p9_every": int(p9_every),
        "derivation": tun.notes,
    }
    return StrapdownSetup(a, inp, model, cfg, kernel_array(x0), kernel_array(P0), meta)


def strapdown_result(
    su: StrapdownSetup, X, Pd, P9, INN, code: int, k_fail: int, n_gated: int
) -> ManResult:
    """The :class:`ManResult` of a strapdown run from the kernel's outputs (rows 0 .. len(X) − 1;
    ``code`` the kernel's status at step ``k_fail``, ``n_gated`` the gated force samples)."""
    t = su.inp.t[: len(X)]
    status = _STATUS[code]
    t_fail = float(su.inp.t[k_fail]) if code else math.nan
    msg = f"{_WHY[code]} at t = {t_fail:.2f} s" if code else ""
    meta = dict(su.meta, force_gated=n_gated)
    return ManResult(
        t,
        X,
        Pd,
        INN,
        status,
        msg,
        su.arch.name,
        t_fail,
        meta,
        P9,
        su.arch.layout().labels,
        L.MEAS_NAMES,
    )


def measurement_matrix(inputs: StrapdownInputs, t: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """The kernel's measurements (N, M_MAX), one column per
    :data:`~man_sim.nav.layout.MEAS_NAMES` row, NaN where the sensor has no sample: the force
    rows Δv~/dt (from row 1), the air data, the altimeter, the magnetometer, GPS, the
    air-data EKF's pitot row and synthetic sideslip (0 at the pitot's samples), and the moment
    rows' differenced gyro rates."""
    N = len(t)
    z = np.full((N, L.M_MAX), np.nan)
    z[1:, L.M_FORCE : L.M_FORCE + 3] = dv[1:] / np.diff(t)[:, None]
    z[:, L.M_AIR] = _arr(inputs.tas, N)
    z[:, L.M_AIR + 1] = _arr(inputs.alpha, N)
    z[:, L.M_AIR + 2] = _arr(inputs.beta, N)
    z[:, L.M_BARO] = _arr(inputs.h, N)
    z[:, L.M_MAG : L.M_MAG + 3] = _arr(inputs.mag, N, (3,))
    z[:, L.M_GPS : L.M_GPS + L.N_GPS] = _arr(inputs.gps, N, (L.N_GPS,))
    z[:, L.M_PITOT] = z[:, L.M_AIR]  # the pitot alone, and β = 0 at its samples
    z[:, L.M_BETA0] = np.where(np.isfinite(z[:, L.M_AIR]), 0.0, np.nan)
    # the gyros' angular acceleration at t[k-1]: the difference of the interval-mean rates of
    # steps k-1 and k over the mean of their intervals (from row 2)
    if N > 2:
        h = np.diff(t)
        wbar = gyro_rates(t, _arr(inputs.dth, N, (3,)))[1:]
        z[2:, L.M_MOMENT : L.M_MOMENT + 3] = (
            np.diff(wbar, axis=0) / (0.5 * (h[1:] + h[:-1]))[:, None]
        )
    # <recipe: the measurement column of a new row kind>
    return z


def _arr(a, n, shape=None):
    """A kernel's float64 array of ``n`` rows (:func:`man_sim.core.jit.kernel_array`; NaN-filled
    when ``a`` is None)."""
    if a is None:
        return np.full((n,) if shape is None else (n,) + shape, np.nan)
    return kernel_array(a, shape=None if shape is None else (n,) + shape)


def run_man(
    inputs: ManInputs,
    arch: str,
    airframe: Airframe,
    x0,
    P0,
    q=None,
    r=None,
    tune: str = "man-sim",
    alpha: float = 1e-3,
    beta: float = 2.0,
    kappa: float = 0.0,
    wind=(0.0, 0.0, 0.0),
) -> ManResult:
    """Run the thesis-formulation MAN UKF over ``inputs`` (thesis §2.4.3).

    Parameters
    ----------
    inputs : :class:`ManInputs`
    arch : one of :data:`ARCHS`
    airframe : the VDM's :class:`~man_sim.core.airframe.Airframe` (perturbed for coefficient error)
    x0 : (12,) initial state (rates = inertial body rates)
    P0 : (12,) variances or (12, 12) initial covariance
    q, r : (12,) / (13,) diagonal variances per step; override ``tune``'s preset
    tune : ``"man-sim"`` (default) or ``"thesis"`` (Table 4.1), see
        :func:`man_sim.nav.tuning.thesis_tuning`
    alpha, beta, kappa : Merwe sigma-point parameters (filterpy's defaults for α = 1e-3)
    wind : assumed wind NED (m/s) for the VDM and the air-relative velocity (0 in GPS denial)

    Returns a :class:`ManResult`; a divergence returns status ``diverged`` with the time.
    """
    su = man_setup(inputs, arch, airframe, x0, P0, q, r, tune, alpha, beta, kappa, wind)
    N = len(su.arrays[0])
    x, P, X, Pd, INN = man_start(su.x0, su.P0, N)
    code, kf = man_steps(1, N, *su.arrays, *su.params, x, P, X, Pd, INN)
    return man_result(su, X, Pd, INN, int(code), int(kf))


@dataclass
class ManSetup:
    """The thesis kernel's arguments for one run (:func:`man_setup`): ``arrays`` the inputs
    (t, dv, gyro, controls, ρ, tas, α, β, h), ``x0`` (12,), ``P0`` (12, 12) and ``params`` the
    rest in :func:`~man_sim.nav.thesis.man_steps`'s order (Q, R, the rows used, the wind, the
    VDM, the sigma-point weights); ``meta`` the run's tuning."""

    arch: str
    arrays: tuple
    x0: np.ndarray
    P0: np.ndarray
    params: tuple
    meta: dict


def man_setup(inputs, arch, airframe, x0, P0, q, r, tune, alpha, beta, kappa, wind) -> ManSetup:
    """The kernel's arguments (:class:`ManSetup`) of :func:`run_man`'s parameters, all required
    here, checked."""
    if arch not in ARCHS:
        hint = (
            " (a strapdown architecture: use run_strapdown)"
            if arch in registry.ARCHITECTURES
            else ""
        )
        raise ValueError(
            f"unknown thesis architecture {arch!r}{hint}; expected one of {', '.join(ARCHS)}"
        )
    use_air, use_alt = ARCHS[arch]
    t = kernel_array(inputs.t)
    n = len(t)
    if q is None or r is None:  # the preset at the run's median step
        q0, r0 = thesis_tuning(tune, float(np.median(np.diff(t))) if n > 1 else 0.01)
        q, r = (q0 if q is None else q), (r0 if r is None else r)
    Qd = kernel_array(q, shape=(12,))
    Rd = kernel_array(r, shape=(13,))
    P0 = np.asarray(P0, dtype=np.float64)
    P0 = np.diag(P0) if P0.ndim == 1 else P0
    vdm = VDM(airframe)
    Wm, Wc, lam = merwe_weights(12, alpha, beta, kappa)
    arrays = (
        t,
        _arr(inputs.dv, n).reshape(n, 3),
        _arr(inputs.gyro, n).reshape(n, 3),
        _arr(inputs.controls, n).reshape(n, 4),
        _arr(inputs.rho, n),
        _arr(inputs.tas, n),
        _arr(inputs.alpha, n),
        _arr(inputs.beta, n),
        _arr(inputs.h, n),
    )
    params = (
        Qd,
        Rd,
        use_air,
        use_alt,
        np.asarray(wind, dtype=np.float64),
        vdm.cv,
        vdm.pv,
        vdm.J,
        vdm.Jinv,
        Wm,
        Wc,
        lam,
    )
    meta = {
        "q": Qd.tolist(),
        "r": Rd.tolist(),
        "tune": tune,
        "sigma": {"alpha": alpha, "beta": beta, "kappa": kappa},
    }
    return ManSetup(arch, arrays, kernel_array(x0, shape=(12,)), kernel_array(P0), params, meta)


def man_result(su: ManSetup, X, Pd, INN, code: int, k_fail: int) -> ManResult:
    """The :class:`ManResult` of a thesis run from the kernel's outputs (rows 0 .. len(X) − 1)."""
    t = su.arrays[0][: len(X)]
    status = _STATUS[code]
    t_fail = float(su.arrays[0][k_fail]) if code else math.nan
    msg = f"{_WHY[code]} at t = {t_fail:.2f} s" if code else ""
    return ManResult(t, X, Pd, INN, status, msg, su.arch, t_fail, dict(su.meta))


def filterpy_reference(
    arch: str,
    airframe: Airframe,
    x0,
    P0,
    q,
    r,
    alpha: float = 1e-3,
    beta: float = 2.0,
    kappa: float = 0.0,
    wind=(0.0, 0.0, 0.0),
):
    """A plain filterpy ``UnscentedKalmanFilter`` of the same MAN model (reference, not the
    hot loop): Python ``fx``/``hx`` per sigma point. Returns ``step(k, inputs)`` → the filter.

    filterpy's ``hx`` sees only the propagated sigma points; the thesis' h runs the VDM on the
    *prior* sigma points, so ``fx`` (called once per sigma point, in order) records each prior
    point and ``hx`` (called in the same order) takes the matching one. Yaw is handled with
    filterpy's hooks (``x_mean_fn`` unwraps about the central point, ``residual_x`` wraps,
    both with :func:`man_sim.core.attitude.wrap_pi_exact`) and wrapped after each update, the same
    arithmetic as :func:`~man_sim.nav.thesis.man_steps`. Uses every measurement row of ``arch`` each step.

    filterpy 2.0's ``predict`` ends by re-drawing ``sigmas_f`` from (x⁻, P⁻); those points have
    no prior counterpart for the VDM, so the reference restores the propagated points (the
    classic UKF of Wan & van der Merwe, which :func:`~man_sim.nav.thesis.man_steps` implements) before ``update``.
    """
    use_air, use_alt = ARCHS[arch]
    rows = list(range(9)) + ([9, 10, 11] if use_air else []) + ([12] if use_alt else [])
    vdm = VDM(airframe)
    wind = np.asarray(wind, dtype=np.float64)
    prior: list[np.ndarray] = []
    ctx: dict = {}

    propagated: list[np.ndarray] = []

    def fx(x, dt, dv):
        prior.append(np.array(x))
        y = ins_step(np.ascontiguousarray(x[:9]), dv, np.ascontiguousarray(x[9:12] * dt), dt)
        out = np.concatenate([y, x[9:12]])
        propagated.append(out)
        return out

    def hx(xf):
        xp = prior[ctx["i"]]
        ctx["i"] += 1
        y = vdm.predict(xp, ctx["u"], ctx["rho"], ctx["dt"], wind)[0]
        out = np.empty(13)
        m = _h_sigma(np.ascontiguousarray(xf), y, wind, use_air, use_alt, out)
        return out[:m]

    def x_mean(sigmas, Wm):
        s = np.array(sigmas)
        s[1:, 8] = s[0, 8] + wrap_pi_exact(s[1:, 8] - s[0, 8])
        return Wm @ s

    def residual_x(a, b):
        d = a - b
        d[8] = wrap_pi_exact(d[8])
        return d

    pts = MerweScaledSigmaPoints(12, alpha=alpha, beta=beta, kappa=kappa)
    ukf = UnscentedKalmanFilter(
        dim_x=12,
        dim_z=len(rows),
        dt=0.01,
        fx=fx,
        hx=hx,
        points=pts,
        x_mean_fn=x_mean,
        residual_x=residual_x,
    )
    ukf.x = np.array(x0, dtype=np.float64)
    P0 = np.asarray(P0, dtype=np.float64)
    ukf.P = np.diag(P0) if P0.ndim == 1 else P0.copy()
    ukf.Q = np.diag(np.asarray(q, dtype=np.float64))
    ukf.R = np.diag(np.asarray(r, dtype=np.float64)[rows])

    def step(k: int, inp: ManInputs):
        dt = float(inp.t[k] - inp.t[k - 1])
        prior.clear()
        propagated.clear()
        ukf.predict(dt=dt, dv=np.ascontiguousarray(inp.dv[k], dtype=np.float64))
        # filterpy 2.0 re-draws sigma points from (x⁻, P⁻) at the end of predict(); the MAN h
        # needs the propagated points that correspond to the prior ones, so put them back
        ukf.sigmas_f = np.array(propagated)
        ctx.update(
            i=0,
            dt=dt,
            u=0.5 * (inp.controls[k - 1] + inp.controls[k]),
            rho=0.5 * (inp.rho[k - 1] + inp.rho[k]),
        )
        z = np.zeros(13)
        z[6:9] = inp.gyro[k]
        if use_air:
            V, a, b = inp.tas[k], inp.alpha[k], inp.beta[k]
            z[9:12] = V * np.cos(a) * np.cos(b), V * np.sin(b), V * np.sin(a) * np.cos(b)
        if use_alt:
            z[12] = inp.h[k]
        ukf.update(z[rows])
        ukf.x[8] = wrap_pi_exact(ukf.x[8])  # as man_steps: the yaw estimate kept in [-π, π)
        return ukf

    return step
