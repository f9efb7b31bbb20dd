"""System identification: the VDM's coefficients from flight data, by equation-error least squares.

The VDM (:mod:`man_sim.nav.vdm`) is linear in its 30 coefficients (:data:`man_sim.core.airframe.
COEFF_NAMES`), axis by axis. From measured flight data the nondimensional force and moment
coefficients are (Klein & Morelli 2006, *Aircraft System Identification*, §5.2 and ch. 6)::

    q̄ = ½ρV²,   C_X = (m f_x − T)/(q̄S),   C_Y = m f_y/(q̄S),   C_Z = m f_z/(q̄S)
    C_L = C_X sin α − C_Z cos α,           C_D = −C_X cos α − C_Z sin α
    [L M N] = J ω̇ + ω × Jω,   C_l = L/(q̄Sb),   C_m = M/(q̄Sc),   C_n = N/(q̄Sb)

with f the accelerometers' specific force at the CG, ω the gyros' rates, ω̇ their derivative, T
the thrust of the aircraft file's propulsion constants, m and J its mass and inertia (known: the
coefficients are what is identified). Each axis is a linear regression z = X θ + v on the
regressors its coefficients name — ``CL_alpha`` → α, ``Cl_p`` → p̂ = b p/(2V), ``CY_dr`` → δr,
``CL0`` → 1 (:func:`regressor_of`) — solved by ordinary least squares, θ̂ = (XᵀX)⁻¹Xᵀz.

**Standard errors.** The residuals of flight data are coloured, so the OLS covariance s²(XᵀX)⁻¹
is optimistic. Morelli & Klein's correction (J. Aircraft 34(1), 1997; Klein & Morelli 2006
eq. 5.81)::

    Cov θ̂ = D [Σ_i Σ_j x(i) R_vv(i − j) x(j)ᵀ] D,   D = (XᵀX)⁻¹,   R_vv(k) = (1/N) Σ_i v(i) v(i+k)

is evaluated exactly, with the sum over j a convolution done by FFT.

**Identifiability.** A coefficient is reported not identifiable when its regressor does not
move (a surface the sortie never deflects) or is nearly a combination of the others (variance
inflation factor above :data:`VIF_LIMIT`); it keeps the file's value and is listed with its
largest regressor correlation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType

import numpy as np
import pandas as pd

from man_sim.core import truth as T
from man_sim.core.airframe import COEFF_NAMES, Airframe
from man_sim.nav.vdm import forces_moments_batch, thrust_nb

#: The six coefficient axes, in the order of :data:`~man_sim.core.airframe.COEFF_NAMES`.
AXES: tuple[str, ...] = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
#: A coefficient's name suffix → its regressor (module docstring).
REGRESSORS: dict[str, str] = {
    "0": "one",
    "alpha": "alpha",
    "beta": "beta",
    "p": "phat",
    "q": "qhat",
    "r": "rhat",
    "de": "de",
    "da": "da",
    "dr": "dr",
}
#: Variance inflation factor 1/(1 − R²_j) above which a coefficient is not identifiable.
VIF_LIMIT = 1000.0
#: |correlation| between two regressors above which the command line warns of collinearity
#: (Klein & Morelli 2006 §5.4: above ~0.9 the estimates trade against each other).
COLLINEAR = 0.9
#: A regressor whose standard deviation is below this (its own units) does not move.
MIN_EXCITATION = 1e-9


def axis_of(name: str) -> str:
    """``CL_alpha`` → ``CL``; ``CL0`` → ``CL``."""
    return name.split("_", 1)[0] if "_" in name else name[:-1]


def regressor_of(name: str) -> str:
    """``CL_alpha`` → ``alpha``; ``CL0`` → ``one`` (:data:`REGRESSORS`)."""
    return REGRESSORS[name.split("_", 1)[1] if "_" in name else "0"]


@dataclass(frozen=True)
class FlightData:
    """Plain arrays (N,) at one rate: ``t`` s; ``V`` m/s, ``alpha``, ``beta`` rad (air data);
    ``p, q, r`` body rates relative to the air (rad/s); ``w`` (N, 3) the inertial body rates and
    ``wdot`` (N, 3) their derivative (rad/s, rad/s²); ``f`` (N, 3) specific force at the CG,
    m/s²; ``de, da, dr`` rad, ``throttle`` 0..1; ``rho`` kg/m³."""

    t: np.ndarray
    V: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    w: np.ndarray
    wdot: np.ndarray
    f: np.ndarray
    de: np.ndarray
    da: np.ndarray
    dr: np.ndarray
    throttle: np.ndarray
    rho: np.ndarray
    source: str = "truth"

    def select(self, keep: np.ndarray) -> FlightData:
        """The samples where ``keep`` is true."""
        kw = {k: (v[keep] if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items()}
        return FlightData(**kw)


def derivative(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """dx/dt by central differences (one-sided at the ends), along axis 0."""
    return np.gradient(np.asarray(x, dtype=np.float64), np.asarray(t, dtype=np.float64), axis=0)


def from_truth(truth) -> FlightData:
    """Noise-free flight data from a Truth: JSBSim's own specific force, rates, air data,
    surfaces and density (the aerodynamic rates are the Earth-relative ones less the
    turbulence's, what the aircraft file's aerodynamics reads)."""
    c = truth.col
    t = c("t")
    w = truth.cols(T.INERTIAL_RATES)
    aero = truth.cols(T.EARTH_RATES) - truth.cols(T.TURB_RATES)
    return FlightData(
        t=t,
        V=c("tas"),
        alpha=c("alpha"),
        beta=c("beta"),
        p=aero[:, 0],
        q=aero[:, 1],
        r=aero[:, 2],
        w=w,
        wdot=derivative(t, w),
        f=truth.cols(T.SPECIFIC_FORCE),
        de=c("de"),
        da=c("da"),
        dr=c("dr"),
        throttle=c("throttle"),
        rho=c("rho"),
        source="truth",
    )


def measured_coefficients(d: FlightData, af: Airframe) -> dict[str, np.ndarray]:
    """The six nondimensional coefficients of the data (module docstring), by axis."""
    qs = 0.5 * d.rho * d.V**2 * af.S
    # the VDM's own thrust model (its Python form, on arrays)
    T = thrust_nb.py_func(af.params_vector(), d.V, d.throttle, d.rho)
    cx = (af.mass * d.f[:, 0] - T) / qs
    cy = af.mass * d.f[:, 1] / qs
    cz = af.mass * d.f[:, 2] / qs
    sa, ca = np.sin(d.alpha), np.cos(d.alpha)
    J = np.asarray(af.inertia, dtype=np.float64)
    mom = d.wdot @ J.T + np.cross(d.w, d.w @ J.T)
    return {
        "CL": cx * sa - cz * ca,
        "CD": -cx * ca - cz * sa,
        "CY": cy,
        "Cl": mom[:, 0] / (qs * af.b),
        "Cm": mom[:, 1] / (qs * af.c),
        "Cn": mom[:, 2] / (qs * af.b),
    }


def regressors(d: FlightData, af: Airframe) -> dict[str, np.ndarray]:
    """The regressors of :data:`REGRESSORS` (rates nondimensional, b/(2V) and c/(2V))."""
    b2v, c2v = af.b / (2.0 * d.V), af.c / (2.0 * d.V)
    return {
        "one": np.ones_like(d.V),
        "alpha": d.alpha,
        "beta": d.beta,
        "phat": b2v * d.p,
        "qhat": c2v * d.q,
        "rhat": b2v * d.r,
        "de": d.de,
        "da": d.da,
        "dr": d.dr,
    }


def coloured_covariance(X: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Morelli & Klein's parameter covariance for coloured residuals (module docstring):
    D [Σ_i Σ_j x(i) R_vv(i − j) x(j)ᵀ] D, R_vv the residuals' biased autocorrelation, the sum
    over j a convolution of each regressor with R_vv (FFT)."""
    n, p = X.shape
    m = 1 << int(np.ceil(np.log2(2 * n)))
    V = np.fft.rfft(v, m)
    r = np.fft.irfft(V * np.conj(V), m)[:n] / n  # R_vv(0..n-1)
    kern = np.concatenate([r[::-1], r[1:]])  # R_vv(-(n-1)..n-1)
    K = np.fft.rfft(kern, m + n)
    conv = np.fft.irfft(np.fft.rfft(X, m + n, axis=0) * K[:, None], m + n, axis=0)
    RX = conv[n - 1 : 2 * n - 1]  # (R * x_b)(i) = Σ_j R(i − j) x_b(j)
    D = np.linalg.inv(X.T @ X)
    return D @ (X.T @ RX) @ D


@dataclass
class AxisFit:
    """One axis' regression: its coefficient names, estimates and standard errors (OLS and
    coloured-residual corrected), R², residual RMS, which coefficients are identifiable and the
    largest correlation of each with another regressor."""

    axis: str
    names: tuple[str, ...]
    theta: np.ndarray
    se_ols: np.ndarray
    se: np.ndarray
    r2: float
    resid_rms: float
    identifiable: tuple[bool, ...]
    max_corr: tuple[float, ...]
    partner: tuple[str, ...]


@dataclass
class Identification:
    """The identified coefficients of every axis (:func:`identify`), and ``structural``: the
    identified model's own force residual over its sortie (:func:`force_residual_sigma`), what
    a filter flying this model is told of its structural error."""

    fits: dict[str, AxisFit]
    airframe: Airframe
    n_samples: int
    source: str
    notes: dict = field(default_factory=dict)
    structural: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def coefficients(self) -> dict[str, float]:
        """Every identified coefficient's estimate (the file's value where not identifiable)."""
        return dict(self.airframe.coeffs)

    def table(self):
        """A pandas DataFrame: coefficient, axis, file value, estimate, σ (OLS), σ (coloured),
        identifiable, largest correlation and its partner."""
        rows = []
        for fit in self.fits.values():
            for i, n in enumerate(fit.names):
                rows.append(
                    {
                        "coefficient": n,
                        "axis": fit.axis,
                        "file": float(self.notes["file"][n]),
                        "estimate": float(fit.theta[i]),
                        "se_ols": float(fit.se_ols[i]),
                        "se": float(fit.se[i]),
                        "identifiable": bool(fit.identifiable[i]),
                        "max_corr": float(fit.max_corr[i]),
                        "partner": fit.partner[i],
                    }
                )
        return pd.DataFrame(rows)


def modelled(d: FlightData, af: Airframe) -> dict[str, np.ndarray]:
    """The six coefficients the airframe's linear model gives on the data's regressors."""
    reg = regressors(d, af)
    out = {}
    for axis in AXES:
        out[axis] = sum(
            af.coeffs[n] * reg[regressor_of(n)] for n in COEFF_NAMES if axis_of(n) == axis
        )
    return out


def identify(d: FlightData, af: Airframe, names: tuple[str, ...] = COEFF_NAMES) -> Identification:
    """Equation-error least squares of the coefficients ``names`` from the data ``d``, with the
    mass, inertia, geometry and thrust of ``af`` (module docstring). Returns the fits per axis and
    an :class:`~man_sim.core.airframe.Airframe` with the identified coefficients (the file's
    where a coefficient is not identifiable)."""
    z_all = measured_coefficients(d, af)
    reg = regressors(d, af)
    fits: dict[str, AxisFit] = {}
    new = dict(af.coeffs)
    for axis in AXES:
        cols = [n for n in names if axis_of(n) == axis]
        if not cols:
            continue
        X = np.column_stack([reg[regressor_of(n)] for n in cols])
        z = z_all[axis]
        ok = np.isfinite(z) & np.isfinite(X).all(axis=1)
        X, z = X[ok], z[ok]
        moving = np.array(
            [regressor_of(n) == "one" or X[:, i].std() > MIN_EXCITATION for i, n in enumerate(cols)]
        )
        vif, corr, partner = _collinearity(X, cols, moving)
        ident = moving & (vif < VIF_LIMIT)
        Xi = X[:, ident]
        # the unidentifiable terms at the file's values, out of the measurement
        fixed = np.array([af.coeffs[n] for n, k in zip(cols, ident, strict=True) if not k])
        zi = z - (X[:, ~ident] @ fixed if fixed.size else 0.0)
        theta_i, *_ = np.linalg.lstsq(Xi, zi, rcond=None)
        v = zi - Xi @ theta_i
        n_dof = max(len(zi) - Xi.shape[1], 1)
        s2 = float(v @ v) / n_dof
        se_ols_i = np.sqrt(np.diag(s2 * np.linalg.inv(Xi.T @ Xi)))
        se_i = np.sqrt(np.maximum(np.diag(coloured_covariance(Xi, v)), 0.0))
        theta = np.array([af.coeffs[n] for n in cols], dtype=np.float64)
        se_ols = np.full(len(cols), np.nan)
        se = np.full(len(cols), np.nan)
        theta[ident], se_ols[ident], se[ident] = theta_i, se_ols_i, se_i
        for n, x in zip(np.array(cols)[ident], theta_i, strict=True):
            new[n] = float(x)
        tot = float(np.sum((z - z.mean()) ** 2))
        fits[axis] = AxisFit(
            axis,
            tuple(cols),
            theta,
            se_ols,
            se,
            1.0 - float(v @ v) / tot if tot > 0 else float("nan"),
            float(np.sqrt(np.mean(v * v))),
            tuple(bool(x) for x in ident),
            tuple(float(x) for x in corr),
            tuple(partner),
        )
    out = replace(af, coeffs=MappingProxyType(new), perturbation={"identified": d.source})
    return Identification(
        fits, out, int(len(d.t)), d.source, {"file": dict(af.coeffs)}, force_residual_sigma(d, out)
    )


#: Window (s) of the moving mean that takes the accelerometers' white noise out of a force
#: residual before its RMS (:func:`force_residual_sigma`): what stays is correlated over more
#: than a second, the part the ``model_force`` block carries (a Gauss-Markov process of τ = 10 s,
#: :data:`man_sim.nav.tuning.TAU_MODEL_FORCE`).
RESIDUAL_WINDOW_S = 1.0


def force_residual_sigma(
    d: FlightData, af: Airframe, window_s: float = RESIDUAL_WINDOW_S
) -> tuple[float, float, float]:
    """(σ_x, σ_y, σ_z) m/s², body axes: the RMS over the data of the measured specific force
    less the airframe's, f − (F_aero + T x̂)/m at the data's own air data, air-relative rates and
    surfaces, each axis smoothed by a moving mean of ``window_s``. Measured data only: a user
    who identified the model has this, not its residual against the true aircraft."""
    F = forces_moments_batch(
        af.coeff_vector(),
        af.params_vector(),
        d.V,
        d.alpha,
        d.beta,
        d.p,
        d.q,
        d.r,
        d.de,
        d.da,
        d.dr,
        d.throttle,
        d.rho,
    )
    model = F[:, :3].copy()
    model[:, 0] += F[:, 6]
    v = d.f - model / af.mass
    ok = np.isfinite(v).all(axis=1)
    v = v[ok]
    n = max(1, int(round(window_s / float(np.median(np.diff(d.t))))))
    if n > 1 and len(v) > n:
        c = np.cumsum(np.vstack([np.zeros(3), v]), axis=0)
        v = (c[n:] - c[:-n]) / n
    return tuple(float(x) for x in np.sqrt(np.mean(v * v, axis=0)))


def _collinearity(X: np.ndarray, cols, moving) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Per column: variance inflation factor 1/(1 − R²) against the other moving columns
    (with the intercept), its largest absolute correlation with another column, and that
    column's name. The intercept and a column that does not move get VIF 1 and ∞."""
    p = X.shape[1]
    vif = np.ones(p)
    corr = np.zeros(p)
    partner = [""] * p
    var = [i for i in range(p) if moving[i] and X[:, i].std() > MIN_EXCITATION]
    if len(var) > 1:
        C = np.corrcoef(X[:, var], rowvar=False)
        np.fill_diagonal(C, 0.0)
        for a, i in enumerate(var):
            j = int(np.argmax(np.abs(C[a])))
            corr[i], partner[i] = float(abs(C[a, j])), cols[var[j]]
        Cf = np.corrcoef(X[:, var], rowvar=False)
        try:
            inv = np.linalg.inv(Cf)
            for a, i in enumerate(var):
                vif[i] = float(inv[a, a])
        except np.linalg.LinAlgError:
            for i in var:
                vif[i] = np.inf
    for i in range(p):
        if not moving[i]:
            vif[i] = np.inf
    return vif, corr, partner
