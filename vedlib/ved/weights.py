"""The L1 weights of the "previous time effect" (Eq. 5), accurate at every lag, and their
sum-of-exponentials approximation for the fast history."""
from __future__ import annotations

import functools
import math

import numpy as np

from .. import _checks
from .._jit import jit
from .material import _alpha


#: Default relative tolerance of the sum-of-exponentials weights, and the number of direct lags.
SOE_TOL = 1e-10
SOE_K0 = 8

# --------------------------------------------------------------------------------------------
# Accurate L1 weights (Eq. 5)
# --------------------------------------------------------------------------------------------
@jit
def _l1_weight(k, nu, alpha):
    """Weight w_k of Eq. (5) for a lag k >= 1, without cancellation.

    k = 1: w_1 = 2^nu - 2 = 2 expm1(-alpha ln 2). k >= 2: the even binomial series
    w_k = k^nu [(1 + 1/k)^nu + (1 - 1/k)^nu - 2] = -2 k^nu sum_{m>=1} |binom(nu, 2m)| k^(-2m),
    whose terms all have the same sign; binom(nu, 2) = -nu alpha / 2 uses alpha itself, so the
    weights keep full relative precision also for alpha -> 0 or 1.
    """
    if k == 1:
        return 2.0 * math.expm1(-alpha * math.log(2.0))
    kf = float(k)
    x = 1.0 / (kf * kf)
    a = 0.5 * nu * alpha * x  # |binom(nu, 2)| k^-2
    total = a
    j = 2
    while j < 2000:
        a *= (j - nu) * (j + 1.0 - nu) / ((j + 1.0) * (j + 2.0)) * x
        j += 2
        total += a
        if a <= 1e-17 * total:
            break
    return -2.0 * kf**nu * total


@jit
def _l1_weight0(N, nu, alpha):
    """Weight w0(N) of gamma(0) in Eq. (5), N >= 1, without cancellation.

    w0(N) = (N - 1)^nu - N^nu + nu N^(-alpha) = -N^nu sum_{m>=2} |binom(nu, m)| N^(-m);
    w0(1) = -alpha.
    """
    if N == 1:
        return -alpha
    Nf = float(N)
    x = 1.0 / Nf
    a = 0.5 * nu * alpha * x * x  # |binom(nu, 2)| N^-2
    total = a
    m = 2
    while m < 4000:
        a *= (m - nu) / (m + 1.0) * x
        m += 1
        total += a
        if a <= 1e-17 * total:
            break
    return -(Nf**nu) * total


@jit
def _fill_weights(nu, alpha, out):
    """out[k] = w_k for k = 1 .. len(out) - 1 (Eq. 5); out[0] = 0 (unused)."""
    out[0] = 0.0
    for k in range(1, out.shape[0]):
        out[k] = _l1_weight(k, nu, alpha)


@jit
def _fill_weights0(nu, alpha, out):
    """out[N] = w0(N) for N = 1 .. len(out) - 1 (gamma(0) weight of Eq. 5); out[0] = 0."""
    out[0] = 0.0
    for N in range(1, out.shape[0]):
        out[N] = _l1_weight0(N, nu, alpha)


@jit
def _weights_at(ks, nu, alpha, out):
    """out[i] = w_{ks[i]} (Eq. 5) for lags ks[i] >= 1."""
    for i in range(ks.shape[0]):
        out[i] = _l1_weight(ks[i], nu, alpha)


def l1_weights(alpha: float, n: int) -> np.ndarray:
    """Accurate weights w_k of Eq. (5) for lags k = 0 .. n, shape (n + 1,) [-] (w_0 := 0).

    All w_k (k >= 1) are negative and sum to -1 over k = 1 .. infinity.
    """
    a = _alpha(alpha)
    n = _checks.count("n", n, 0)
    out = np.empty(n + 1)
    _fill_weights(1.0 - a, a, out)
    return out


# --------------------------------------------------------------------------------------------
# Sum-of-exponentials kernel
# --------------------------------------------------------------------------------------------
def soe_kernel(alpha: float, tol: float = SOE_TOL, n_max: int = 100_000, k0: int = SOE_K0):
    """Exponents and coefficients with w_k ~= sum_j c_j exp(-s_j k) for k0 <= k <= n_max.

    From k^nu = nu/Gamma(alpha) int_0^inf (1 - e^(-s k)) s^(alpha-2) ds (nu = 1 - alpha) and the
    second difference of 1 - e^(-s k) in k, for every lag k >= 1

        w_k = -nu/Gamma(alpha) int_0^inf 4 sinh^2(s/2) s^(alpha-2) e^(-s k) ds,

    evaluated by the trapezoid rule in x = ln s on nodes x_min + j h:
    c_j = -nu/Gamma(alpha) h 4 sinh^2(s_j/2) s_j^(alpha-1). The relative error budget ``tol`` is
    split as tol/4 per truncated tail and tol/2 for the trapezoid rule:

    * lower cut, worst at k = n_max (integrand ~ s^alpha e^(-s k)):
      (s_min n_max)^(1+alpha) / Gamma(2+alpha) = tol/4;
    * upper cut, worst at k = k0 (integrand <= s^(alpha-2) e^(-s (k0-1))):
      s_max^(alpha-2) e^(-s_max (k0-1)) / (k0-1) = tol/4 |w_k0| Gamma(alpha)/nu;
    * step: the integrand is analytic in the strip |Im x| < pi/2, the trapezoid error behaves as
      exp(-2 pi d/h); h = 2 pi d / ln(2/tol) with d = 1.2.

    The result is then checked against the accurate weights on every k in [k0, 1024] and on 800
    log-spaced k up to n_max (at large k the error oscillates in ln k with period h, about 0.3,
    sampled here every 0.01 or finer), and h is reduced by 10 % until the check passes. The number
    of exponentials J grows like ln(1/tol) ln(n_max / tol); for alpha = 0.6, tol = 1e-10,
    n_max = 1e5 it is 89. Results are cached on the arguments.

    Parameters
    ----------
    alpha : float
        Fractional order [-], in (0, 1).
    tol : float
        Maximum relative error of each weight w_k, k in [k0, n_max], in (0, 1e-2].
    n_max : int
        Largest lag (number of time steps) to be represented, >= 1.
    k0 : int
        Smallest lag represented by the exponentials (smaller lags are summed directly), >= 2.

    Returns
    -------
    s : ndarray, shape (J,)
        Exponents s_j [-] (per time step), increasing.
    c : ndarray, shape (J,)
        Coefficients c_j [-] (all negative). Empty arrays when n_max < k0.
    """
    a = _alpha(alpha)
    tol = _checks.positive("tol", tol, "-")
    if tol > 1e-2:
        raise ValueError(f"tol must be in (0, 1e-2], got {tol!r}")
    s, c = _soe_kernel(a, tol, _checks.count("n_max", n_max, 1), _checks.count("k0", k0, 2))
    return s.copy(), c.copy()


def soe_weights(s, c, k):
    """The sum-of-exponentials weights sum_j c_j exp(-s_j k) [-] at the lags ``k`` (array_like,
    shape (m,)) for exponents ``s`` and coefficients ``c`` of `soe_kernel` (shape (J,))."""
    return np.exp(-np.outer(k, s)) @ c


@jit
def _soe_error(s, c, ks, w_ref, tol):
    """max_i |sum_j c_j exp(-s_j ks[i]) / w_ref[i] - 1| [-], the check of `soe_kernel`, summed in
    the order of j; it returns as soon as one lag exceeds ``tol`` (the check has then failed,
    and that lag's error is returned). A loop, not `soe_weights`: no (m, J) matrix is made."""
    err = 0.0
    for i in range(ks.shape[0]):
        k = float(ks[i])
        x = 0.0
        for j in range(s.shape[0]):
            x += c[j] * math.exp(-s[j] * k)
        e = abs(x / w_ref[i] - 1.0)
        if e > err:
            err = e
            if err > tol:
                return err
    return err


# One entry per run length n_max (~1.5 kB): an envelope sweep meets one per train and speed, a
# catalogue deck a few hundred; 64 entries thrashed (no hit in a deck's loop over 200 keys).
@functools.lru_cache(maxsize=4096)
def _soe_kernel(a: float, tol: float, n_max: int, k0: int):
    """``soe_kernel`` on validated arguments; cached (callers must not modify the arrays)."""
    if n_max < k0:
        return np.empty(0), np.empty(0)
    nu = 1.0 - a
    pref = -nu / math.gamma(a)
    s_min = (0.25 * tol * math.gamma(2.0 + a)) ** (1.0 / (1.0 + a)) / n_max
    ref = abs(_l1_weight(k0, nu, a)) / (nu / math.gamma(a))
    target = math.log(0.25 * tol * ref * (k0 - 1))

    def upper_excess(s):  # log of the upper-tail bound minus its target: decreasing in s
        return (a - 2.0) * math.log(s) - s * (k0 - 1) - target

    lo, hi = 1e-6, 1e6
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if upper_excess(mid) > 0 else (lo, mid)
    s_max = hi

    ks = np.unique(np.concatenate([
        np.arange(k0, min(n_max, 1024) + 1),
        np.rint(np.geomspace(min(n_max, 1024), n_max, 800)).astype(np.int64),
    ]))
    w_ref = np.empty(ks.size)
    _weights_at(ks, nu, a, w_ref)
    h = 2.0 * math.pi * 1.2 / math.log(2.0 / tol)
    x_min, x_max = math.log(s_min), math.log(s_max)
    for _ in range(40):
        n = int(math.ceil((x_max - x_min) / h)) + 1
        s = np.exp(x_min + h * np.arange(n))
        c = pref * h * (2.0 * np.sinh(0.5 * s)) ** 2 * s ** (a - 1.0)
        err = _soe_error(s, c, ks, w_ref, tol)
        if err <= tol:
            s.flags.writeable = c.flags.writeable = False
            return s, c
        h *= 0.9
        x_min -= 0.5  # in case a tail estimate, not the step, was short
        x_max += 0.1
    raise RuntimeError(f"soe_kernel did not reach tol={tol!r} for alpha={a!r}, "
                       f"n_max={n_max!r}, k0={k0!r} (last error {err:.3g})")
