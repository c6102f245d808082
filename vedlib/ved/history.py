"""The strain history of the dampers step by step (`HistoryState` and its kernels, the public
contract a coupled integrator steps), whole histories (`stress`) and the damper Eqs (6)-(8)
on arrays."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from .. import _checks
from .._parallel import own_lines
from .._jit import jit
from .material import Material, _finite_or_array, check_range, l1_coefficient, modulus, softening
from .evaluations import fast_store, fast_sum, full_store, full_sum, window_store, window_sum
from .weights import SOE_K0, SOE_TOL, _fill_weights, _fill_weights0, soe_kernel


#: History evaluations: public names and the private codes the kernels branch on.
_HISTORIES = {"fast": 0, "full": 1, "window": 2}
_FAST, _FULL, _WINDOW = 0, 1, 2



@dataclass(frozen=True)
class HistoryMethod:
    """How `HistoryState` evaluates the history of Eq. (5): ``kind`` "fast" (sum of
    exponentials: lags 1 .. ``k0`` - 1 direct, beyond by exponentials meeting the relative
    tolerance ``tol``, see `vedlib.ved.soe_kernel`), "full" (every lag) or "window" (lags up to
    ``memory`` [s])."""

    kind: str = "fast"
    memory: float = 1.0
    tol: float = SOE_TOL
    k0: int = SOE_K0

    def __post_init__(self):
        if self.kind not in _HISTORIES:
            raise ValueError(f"history must be one of {list(_HISTORIES)}, got {self.kind!r}")
        object.__setattr__(self, "memory", _checks.positive("memory", self.memory, "s"))
        k0 = _checks.count("k0", self.k0, 2)
        if k0 & (k0 - 1):
            raise ValueError(f"k0 must be a power of two (ring buffer index by bit mask), "
                             f"got {k0!r}")
        object.__setattr__(self, "k0", k0)

    @classmethod
    def of(cls, method) -> "HistoryMethod":
        """``method`` itself, or the method of that ``kind`` name with the defaults."""
        return method if isinstance(method, cls) else cls(method)


#: Newton iteration on the energy W_N: relative tolerance of the remaining error, step limit.
_NEWTON_RTOL = 1e-14
_NEWTON_MAXIT = 50

# --------------------------------------------------------------------------------------------
# Step-wise state and kernels
#
# The step kernels below are compiled with ``_nrt=False``: they only index arrays they are given,
# and without it numba reference-counts every array of the state on each call, which costs more
# than the arithmetic of a step (about 200 ns against 100 ns).
# --------------------------------------------------------------------------------------------
class HistoryState(NamedTuple):
    """State of the strain history of ``n_dampers`` dampers, for a step-wise (coupled) integrator.

    A ``NamedTuple`` of scalars and preallocated float64/int64 arrays, so that it is passed as one
    argument to the numba kernels (and to a jitted integrator). Build it with
    ``HistoryState.new(...)``; the scalar fields are constants, the arrays are updated in place.

    Contract of a time step N (N = 1, 2, ..., with ``step[0] = N - 1`` committed steps before it)
    ----------------------------------------------------------------------------------------------
    1. ``step_history(st, H)`` writes ``H[d] = H_N`` of Eq. (5) for each damper d: the previous time
       effect, a linear function of the committed strains gamma_0 .. gamma_{N-1} only. It does not
       modify ``st``; call it once per step, before any trial.
    2. For a trial strain ``gamma`` (shape (n_dampers,)), ``step_trial(st, T, gamma, H, tau, W, G)``
       writes the stress tau_N [Pa], energy W_N [J/m^3] and modulus G_N [Pa] solving, per damper,

           tau_N = G(T, W_N) [(1 + c) gamma_N + c H_N]                          Eqs (3)-(4)
           W_N   = W_{N-1} + (tau_{N-1} + tau_N)(gamma_N - gamma_{N-1}) / 2     (trapezoid)

       implicitly by Newton's method on W_N (stopped when the estimated remaining error is below
       1e-15 relative: one step for beta = 0, two for the paper's material; a failure gives NaN).
       It does not modify ``st``: call it as often as the corrector iterates.
       The damper stiffness and history force of Eqs (7a)-(7b) then follow from G_N and H_N by
       the coupled integrator (`vedlib.coupled`): K_D = (S/h) G (1 + c),
       F_V = G c H S, and the force is F_D = K_D D + F_V (Eq. 6) with gamma = D/h (Eq. 8).
    3. ``step_commit(st, gamma, tau, W)`` accepts the step with the converged strain and the tau, W
       that ``step_trial`` gave for it: it stores the strain (ring buffer or record), advances the
       exponential sums, stores tau_N, W_N as the "last" values and increments ``step``. At most
       ``n_max`` steps can be committed (an IndexError is raised beyond).

    The temperature T [degC] is an argument of ``step_trial``, so it may change from step to step.
    ``state_modulus(st, T, W)`` gives G of Eq. (3), e.g. G(T, W_{N-1}) for a predictor. Kernels
    allocate nothing and hold no reference counts (shapes are fixed at construction); they release
    the GIL, so separate states can be stepped in separate threads.

    Fields
    ------
    mode : int
        History evaluation (private code: 0 fast, 1 full, 2 window).
    dt, alpha, nu, c : float
        Time step [s], order alpha [-], nu = 1 - alpha [-], c = dt^-alpha/Gamma(2-alpha) [s^-alpha].
    A0, amplitude, beta, theta, T0 : float
        Material constants of Eq. (3) (units as in ``Material``).
    n_max : int
        Maximum number of steps that can be committed.
    window : int
        Largest lag summed [steps]: memory/dt (window), n_max (full), k0 - 1 (fast, direct part).
    k0 : int
        First lag carried by the exponentials (fast); 0 otherwise.
    weights : ndarray, shape (n_w,)
        Accurate weights w_k of Eq. (5), k = 0 .. n_w - 1 (w_0 = 0 unused).
    weights0 : ndarray, shape (n_max + 1,), (window + 1,) or (1,)
        gamma(0) weights w0(N) of Eq. (5), N = 0 .. n_max (fast) or N = 0 .. window (full,
        window; the term is dropped beyond the window), or [0.0] when every initial strain is
        zero. ``weights0[0] = 0``: lags beyond the array read it.
    decay, shift, coef : ndarray, shape (J,)
        exp(-s_j), exp(-s_j k0) and c_j of the sum of exponentials (J = 0 unless fast).
    strain : ndarray, shape (n_dampers, k0), (n_dampers, n_ring) or (n_dampers, n_max + 1)
        Committed strains [-]: ring buffer indexed by n % k0 (fast; k0 a power of two), ring
        buffer indexed by n % n_ring (window; n_ring the least power of two > window, so that
        its memory does not grow with the number of steps), or full record indexed by n (full).
    soe : ndarray, shape (n_dampers, J)
        S_j = sum_{n=1}^{N-k0} exp(-s_j (N - n)) gamma_n, ready for the next step N.
    initial_strain : ndarray, shape (n_dampers,)
        gamma_0 [-], weighted by w0(N) of Eq. (5).
    last_strain, last_stress, energy : ndarray, shape (n_dampers,)
        gamma_{N-1} [-], tau_{N-1} [Pa] and W_{N-1} [J/m^3] of the last committed step.
    step : ndarray of int64, shape (1,)
        Number of committed steps (the index of the last committed strain).
    """

    mode: int
    dt: float
    alpha: float
    nu: float
    c: float
    A0: float
    amplitude: float
    beta: float
    theta: float
    T0: float
    n_max: int
    window: int
    k0: int
    weights: np.ndarray
    weights0: np.ndarray
    decay: np.ndarray
    shift: np.ndarray
    coef: np.ndarray
    strain: np.ndarray
    soe: np.ndarray
    initial_strain: np.ndarray
    last_strain: np.ndarray
    last_stress: np.ndarray
    energy: np.ndarray
    step: np.ndarray

    @classmethod
    def new(cls, mat: Material, dt: float, n_dampers: int, n_steps_max: int,
            history="fast", *, initial_strain=0.0, initial_energy=0.0,
            temperature: float | None = None) -> "HistoryState":
        """A fresh state (no committed step) for ``n_dampers`` dampers of material ``mat``.

        Parameters
        ----------
        mat : Material
        dt : float
            Time step [s], > 0, constant over the run.
        n_dampers : int
            Number of dampers, >= 1.
        n_steps_max : int
            Maximum number of steps to be committed, >= 1 (sizes the record, and the range of
            lags over which the exponentials meet ``tol``).
        history : HistoryMethod or {"fast", "full", "window"}
            History evaluation (see the module docstring): a `HistoryMethod` (its window
            ``memory`` [s] for "window": lags k <= round(memory/dt); its ``tol`` and ``k0`` for
            "fast") or the name of one with its defaults.
        initial_strain : float or array_like, shape (n_dampers,)
            gamma_0 [-]. Nonzero means a jump at t = 0 from a history-free state: it enters H_N
            with the gamma(0) weight of Eq. (5); tau_0 is Eq. (4) with H = 0,
            G (1 + c) gamma_0, and the work of the jump is not counted in W_0.
        initial_energy : float or array_like, shape (n_dampers,)
            W_0 [J/m^3], finite and >= 0: energy already absorbed (e.g. by earlier passages),
            which sets G of Eq. (3) at the first step; W then grows from it. Default 0 (virgin).
        temperature : float, optional
            Temperature [degC] setting G in tau_0; needed only for a nonzero initial strain.
        """
        if not isinstance(mat, Material):
            raise ValueError(f"mat must be a Material, got {mat!r}")
        dt = _checks.positive("dt", dt, "s")
        n_d = _checks.count("n_dampers", n_dampers, 1)
        n_max = _checks.count("n_steps_max", n_steps_max, 1)
        method = HistoryMethod.of(history)
        mode, memory = _HISTORIES[method.kind], method.memory
        g0 = np.array(np.broadcast_to(_finite_or_array("initial_strain", initial_strain, "-"),
                                      (n_d,)), dtype=np.float64)
        e0 = initial_energies(initial_energy, n_d)
        alpha, nu = mat.alpha, 1.0 - mat.alpha
        c = l1_coefficient(alpha, dt)
        if mode == _FAST:
            k0 = method.k0
            s, coef = soe_kernel(alpha, method.tol, n_max, k0)  # validated, cached, copied
            window, n_store, n_w = k0 - 1, k0, k0
        else:
            s, coef = np.empty(0), np.empty(0)
            window = n_max if mode == _FULL else max(1, int(round(memory / dt)))
            window = min(window, n_max)
            n_w = window + 1
            if mode == _FULL:
                n_store = n_max + 1
            else:  # ring of the last window + 1 strains, a power of two (index by bit mask)
                n_store = 1 << int(window).bit_length()
            k0 = 0
        weights = np.empty(n_w)
        _fill_weights(nu, alpha, weights)
        weights0 = np.zeros(1)
        tau0 = np.zeros(n_d)
        if np.any(g0 != 0.0):
            if temperature is None:
                raise ValueError("temperature must be given for a nonzero initial_strain "
                                 "(it sets the modulus in the stress at t = 0), got None")
            tau0 = modulus(mat, temperature, e0) * (1.0 + c) * g0  # Eq. (4) with H = 0
            # up to the window (fast: every step); beyond it step_history reads weights0[0] = 0
            weights0 = np.zeros((n_max if mode == _FAST else window) + 1)
            _fill_weights0(nu, alpha, weights0)
        strain = np.zeros((n_d, n_store))
        strain[:, 0] = g0
        # the arrays written at every step, each in its own cache lines: states of threads
        # running side by side share no line (own_lines)
        return _STATE_CLASSES[mode](mode=mode, dt=dt, alpha=alpha, nu=nu, c=c, A0=mat.A0, amplitude=mat.amplitude,
                   beta=mat.beta, theta=mat.theta, T0=mat.T0, n_max=n_max, window=window,
                   k0=k0, weights=weights, weights0=weights0, decay=np.exp(-s),
                   shift=np.exp(-s * k0), coef=coef,
                   strain=own_lines(strain), soe=own_lines(np.zeros((n_d, s.size))),
                   initial_strain=g0, last_strain=own_lines(g0), last_stress=own_lines(tau0),
                   energy=own_lines(e0), step=own_lines(np.zeros(1, dtype=np.int64)))

    @property
    def n_dampers(self) -> int:
        """Number of dampers."""
        return self.strain.shape[0]

    @property
    def n_exponentials(self) -> int:
        """Number J of exponentials (0 unless ``history="fast"``)."""
        return self.coef.shape[0]

    # Python conveniences over the kernels (same contract as above).
    def history(self) -> np.ndarray:
        """H_N of Eq. (5) for the next step, shape (n_dampers,) [-]; see ``step_history``."""
        H = np.empty(self.n_dampers)
        step_history(self, H)
        return H

    def trial(self, temperature: float, strain, H):
        """(tau [Pa], W [J/m^3], G [Pa]) for trial strains, shape (n_dampers,); see ``step_trial``."""
        T = _checks.finite("temperature", temperature, "degC")
        g = _checks.finite_array("strain", np.broadcast_to(strain, (self.n_dampers,)))
        H = _checks.finite_array("H", np.broadcast_to(H, (self.n_dampers,)))
        tau, W, G = (np.empty(self.n_dampers) for _ in range(3))
        step_trial(self, T, g, H, tau, W, G)
        return tau, W, G

    def commit(self, strain, stress, energy) -> None:
        """Accept the step; see ``step_commit``."""
        n = self.n_dampers
        step_commit(self, _checks.finite_array("strain", np.broadcast_to(strain, (n,))),
                _checks.finite_array("stress", np.broadcast_to(stress, (n,))),
                _checks.finite_array("energy", np.broadcast_to(energy, (n,))))


# The class of a state is its evaluation: a kernel is compiled for the class it is given, with
# that evaluation's lag sum and strain store only (`_lag_sum`, `_store`, chosen at compile time).
class _FastState(HistoryState):
    __slots__ = ()


class _WindowState(HistoryState):
    __slots__ = ()


class _FullState(HistoryState):
    __slots__ = ()


_STATE_CLASSES = {_FAST: _FastState, _WINDOW: _WindowState, _FULL: _FullState}
_SUMS = {_FastState: fast_sum, _WindowState: window_sum, _FullState: full_sum}
_STORES = {_FastState: fast_store, _WindowState: window_store, _FullState: full_store}


def _lag_sum(st, d, N):
    """Σ_k w_k γ_{N-k} of Eq. (5) for damper d, by the state's evaluation (kernels only)."""
    raise NotImplementedError("_lag_sum is compiled into the kernels, by the state's class")


def _store(st, d, N, gamma):
    """Keep γ_N of damper d as the state's evaluation keeps strains (kernels only)."""
    raise NotImplementedError("_store is compiled into the kernels, by the state's class")


@overload(_lag_sum)
def _lag_sum_of(st, d, N):
    f = _SUMS[st.instance_class]          # chosen at compile time, once per state class
    return lambda st, d, N: f(st, d, N)


@overload(_store)
def _store_of(st, d, N, gamma):
    f = _STORES[st.instance_class]
    return lambda st, d, N, gamma: f(st, d, N, gamma)


def initial_energies(value, n_dampers: int) -> np.ndarray:
    """W_0 [J/m^3] of ``n_dampers`` dampers from a scalar or one value per damper, shape (n_dampers,).

    Raises ValueError unless every value is finite and >= 0 and the shape is () or (n_dampers,).
    """
    if np.ndim(value) == 0:
        w = _checks.nonnegative("initial_energy", value.item() if isinstance(value, np.ndarray)
                                else value, "J/m^3")
        return np.full(n_dampers, w)
    w = _checks.finite_array("initial_energy", value, 1)
    if w.shape != (n_dampers,):
        raise ValueError(f"initial_energy must be a scalar or hold one value per damper "
                         f"({n_dampers}) [J/m^3], got shape {w.shape}")
    if np.any(w < 0):
        raise ValueError(f"initial_energy must be >= 0 [J/m^3], got {float(w[w < 0][0])!r} "
                         f"(damper {int(np.argmax(w < 0))})")
    return w.copy()


@jit(_nrt=False)
def state_modulus(st, temperature, energy):
    """G of Eq. (3) [Pa]."""
    return st.A0 * (1.0 + softening(st.amplitude, st.beta, st.theta, st.T0, temperature, energy))


@jit(_nrt=False)
def step_history(st, H):
    """H_N of Eq. (5) for the next step N = step + 1, from committed strains only; writes H.

    The lag sum is that of the state's evaluation, chosen when this kernel is compiled for the
    state's class (`_lag_sum`)."""
    N = st.step[0] + 1
    n_d = st.strain.shape[0]
    for d in range(n_d):
        h = _lag_sum(st, d, N)
        # gamma(0) term of Eq. (5), branch-free: weights0 = [0] if all gamma_0 = 0
        i0 = N if N < st.weights0.shape[0] else 0
        H[d] = h + st.weights0[i0] * st.initial_strain[d]


@jit(_nrt=False)
def _solve_step(st, temperature, gamma, H, d, W, e):
    """(tau_N, W_N, G_N, e_N) of damper d for strain gamma and history H (Eqs 3-4, trapezoid W),
    Newton's method started from the energy W with its softening e = e(W).

    With B = (1 + c) gamma + c H (the bracket of Eq. 4), a = W_{N-1} + tau_{N-1} dgamma / 2 and
    q = B dgamma / 2 the energy solves f(W) = W - a - q G(W) = 0, G(W) = A0 (1 + e(W)),
    e(W) = mu exp(-beta (W + theta (T - T0))) (Eq. 3). Newton's method from W_{N-1}: after a step
    dW the remaining error is f''/(2 f') dW^2 (f'' = -q A0 beta^2 e, f' = 1 + q A0 beta e), and the
    iteration stops when ten times this estimate is below 1e-14 (|W| + |W - W_{N-1}|): one step
    for beta = 0, two for the paper's material. e is carried along (e(W - dW) = e exp(beta dW),
    linearised when |beta dW| < 1e-8, exact to round-off). Returns NaN if f' <= 0 (no unique
    root) or after 50 steps without convergence.
    """
    dg = gamma - st.last_strain[d]
    B = (1.0 + st.c) * gamma + st.c * H  # bracket of Eq. (4)
    W_prev = st.energy[d]
    a = W_prev + 0.5 * st.last_stress[d] * dg
    q = 0.5 * B * dg
    A0, beta = st.A0, st.beta
    for _ in range(_NEWTON_MAXIT):
        fp = 1.0 + q * A0 * beta * e
        if not fp > 0.0:
            break
        inv = 1.0 / fp                                     # one division a Newton step
        dW = (W - a - q * A0 * (1.0 + e)) * inv
        W -= dW
        x = beta * dW
        if abs(x) < 1e-8:
            e *= 1.0 + x
        else:
            e = softening(st.amplitude, beta, st.theta, st.T0, temperature, W)
        remainder = 0.5 * abs(q) * A0 * beta * beta * e * dW * dW * inv
        if 10.0 * remainder <= _NEWTON_RTOL * (abs(W) + abs(W - W_prev)):
            G = A0 * (1.0 + e)
            return G * B, W, G, e
    return math.nan, math.nan, math.nan, math.nan


@jit(_nrt=False)
def step_trial(st, temperature, gamma, H, tau, W, G):
    """tau_N, W_N, G_N (n_d,) for trial strains gamma (n_d,) and histories H (n_d,).

    Does not modify the state."""
    for d in range(gamma.shape[0]):
        W0 = st.energy[d]
        e0 = softening(st.amplitude, st.beta, st.theta, st.T0, temperature, W0)  # Eq. (3)
        tau[d], W[d], G[d], _ = _solve_step(st, temperature, gamma[d], H[d], d, W0, e0)


@jit(_nrt=False)
def step_trial_from(st, temperature, gamma, H, W, e, tau, G):
    """`step_trial` with Newton's method started from the energies ``W`` (n_d,) and their
    softenings ``e`` = e(W) of Eq. (3) (n_d,), both overwritten with W_N and e(W_N).

    A corrector starts each trial from the energy of its previous trial, and the first trial of a
    step from the committed W_{N-1} with the e its last trial gave: no exponential where
    `step_trial` evaluates one. Same root to round-off. Does not modify the state."""
    for d in range(gamma.shape[0]):
        tau[d], W[d], G[d], e[d] = _solve_step(st, temperature, gamma[d], H[d], d, W[d], e[d])


@jit(_nrt=False)
def step_commit(st, gamma, tau, W):
    """Accept step N = step + 1 with strains gamma, stresses tau and energies W (each (n_d,)):
    the strains kept as the state's evaluation keeps them (`_store`)."""
    N = st.step[0] + 1
    if N > st.n_max:
        raise IndexError("HistoryState is full: n_steps_max steps already committed")
    n_d = st.strain.shape[0]
    for d in range(n_d):
        _store(st, d, N, gamma[d])
        st.last_strain[d] = gamma[d]
        st.last_stress[d] = tau[d]
        st.energy[d] = W[d]
    st.step[0] = N


@jit
def _run(st, temperature, strain, tau_out, W_out):
    """Drive a one-damper state through a whole strain history (strain[0] = gamma_0 of st)."""
    H = np.empty(1)
    g = np.empty(1)
    t = np.empty(1)
    w = np.empty(1)
    G = np.empty(1)
    tau_out[0] = st.last_stress[0]
    W_out[0] = st.energy[0]
    for N in range(1, strain.shape[0]):
        step_history(st, H)
        g[0] = strain[N]
        step_trial(st, temperature, g, H, t, w, G)
        step_commit(st, g, t, w)
        tau_out[N] = t[0]
        W_out[N] = w[0]


# --------------------------------------------------------------------------------------------
# Whole histories
# --------------------------------------------------------------------------------------------
def stress(mat: Material, strain, dt: float, temperature: float, history: str = "fast",
           memory: float = 1.0, return_energy: bool = False):
    """Shear stress of the fractional VE material for a strain history (Eqs 3-5).

    Steps are those of the state interface (``HistoryState``): per step the previous time effect
    H_N, then tau_N = G_N [(1 + c) gamma_N + c H_N] with G_N = G(T, W_N) and the trapezoid energy
    W_N = W_{N-1} + (tau_{N-1} + tau_N)(gamma_N - gamma_{N-1})/2 solved together by Newton's method
    on W_N (estimated remaining error below 1e-15 relative).

    Parameters
    ----------
    mat : Material
    strain : array_like, shape (n_steps,)
        Shear strain gamma_n = gamma(n dt) [-], finite. ``strain[0]`` is the strain at t = 0 and is
        normally 0 (unstrained start). A nonzero ``strain[0]`` is accepted as a jump at t = 0 from a
        history-free state: it enters H with the gamma(0) weight of Eq. (5), stress[0] is Eq. (4)
        with H = 0, and energy[0] = 0 (the work of the jump is not counted).
    dt : float
        Time step [s], > 0.
    temperature : float
        Ambient temperature T [degC], constant over the history.
    history : {"fast", "full", "window"}
        History evaluation: sum of exponentials (default, O(N J), weights to 1e-10 relative),
        exact sum (O(N^2)), or the paper's truncated memory.
    memory : float
        Window length [s] for ``history="window"``, > 0.
    return_energy : bool
        Also return the absorbed energy W [J/m^3].

    Returns
    -------
    stress : ndarray, shape (n_steps,)
        tau_n [Pa].
    energy : ndarray, shape (n_steps,)
        W_n [J/m^3], only if ``return_energy``.

    Warns
    -----
    ExtrapolationWarning
        If ``temperature`` is outside ``mat.temperature_range``.
    """
    check_range(mat, temperature, "ved.stress")
    return _stress(mat, strain, dt, temperature, history, memory, return_energy)


def _stress(mat, strain, dt, temperature, history="fast", memory=1.0, return_energy=False):
    """`stress` without the check of the temperature range."""
    g = _checks.finite_array("strain", strain, 1)
    if g.size < 1:
        raise ValueError(f"strain must hold at least one value, got shape {g.shape}")
    dt = _checks.positive("dt", dt, "s")
    T = _checks.finite("temperature", temperature, "degC")
    g = np.ascontiguousarray(g)
    st = HistoryState.new(mat, dt, 1, max(g.size - 1, 1), HistoryMethod(history, memory),
                          initial_strain=g[0], temperature=T)
    tau, W = np.empty(g.size), np.empty(g.size)
    _run(st, T, g, tau, W)
    if not np.all(np.isfinite(W)):
        bad = int(np.argmax(~np.isfinite(W)))
        raise RuntimeError(f"the implicit energy update did not converge at step {bad}: the "
                           "strain increment is too large for the softening rate beta; "
                           "reduce dt")
    return (tau, W) if return_energy else tau


# --------------------------------------------------------------------------------------------
# Damper (Eqs 6-8)
# --------------------------------------------------------------------------------------------
def _positive_array(name, value, unit):
    a = np.asarray(_finite_or_array(name, value, unit), dtype=float)
    if np.any(a <= 0):
        raise ValueError(f"{name} must be > 0 [{unit}], got {value!r}")
    return a


def shear_strain(elongation, thickness):
    """gamma = D / h_VED of Eq. (8) [-] (the paper writes h for the layer thickness there).

    Parameters
    ----------
    elongation : float or array_like
        Relative displacement D of the damper ends [m] (Eq. 7c).
    thickness : float or array_like
        Thickness h_VED of the VE layer [m], > 0.
    """
    D = np.asarray(_finite_or_array("elongation", elongation, "m"), dtype=float)
    h = _positive_array("thickness", thickness, "m")
    return D / h


@jit(_nrt=False)
def eq7_coefficients(G, c, H, area, thickness):
    """(K_D [N/m], F_V [N]) of Eqs (7a)-(7b) for one damper: K_D = (S/h_VED) G (1 + c),
    F_V = G c H S,
    with the L1 coefficient ``c`` of the step. The one source of Eq. 7 (kernels and
    `damper_coefficients` alike)."""
    return area / thickness * G * (1.0 + c), G * c * H * area


def damper_coefficients(modulus, history, alpha: float, dt: float, shear_area, thickness):
    """Damper stiffness K_D (Eq. 7a) and history force F_V (Eq. 7b).

    K_D = (S/h_VED) G (1 + c),  F_V = G c H S,  c = dt^(-alpha)/Gamma(2 - alpha).

    Parameters
    ----------
    modulus : float or array_like
        G_N [Pa] at the step (from the implicit update, see ``HistoryState``).
    history : float or array_like
        Previous time effect H_N [-] of Eq. (5).
    alpha : float
        Fractional order [-].
    dt : float
        Time step [s], > 0.
    shear_area : float or array_like
        Shear area S of the VE layers [m^2], > 0.
    thickness : float or array_like
        Thickness h_VED of the VE layers [m], > 0.

    Returns
    -------
    K_D : ndarray
        Stiffness [N/m], broadcast shape.
    F_V : ndarray
        History force [N], broadcast shape.
    """
    G = _positive_array("modulus", modulus, "Pa")
    H = np.asarray(_finite_or_array("history", history, "-"), dtype=float)
    S = _positive_array("shear_area", shear_area, "m^2")
    h = _positive_array("thickness", thickness, "m")
    c = l1_coefficient(alpha, dt)
    K, F = np.vectorize(eq7_coefficients, otypes=(float, float))(G, c, H, S, h)
    return K, F


def damper_force(elongation, modulus, history, alpha: float, dt: float, shear_area, thickness):
    """Damper force F_D = K_D D + F_V of Eq. (6) [N] (equal to S tau with gamma = D/h, Eq. 8).

    Parameters as in ``damper_coefficients``, plus ``elongation`` D [m] (Eq. 7c).
    """
    D = np.asarray(_finite_or_array("elongation", elongation, "m"), dtype=float)
    K, F = damper_coefficients(modulus, history, alpha, dt, shear_area, thickness)
    return K * D + F
