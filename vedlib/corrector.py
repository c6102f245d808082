"""The step of the retrofitted bridge (Eq. 9) with fractional dampers, as a numba kernel.

Each step N is a Newmark average-acceleration step (implicit, second order, the same as the bare
deck's `vedlib.integrate.newmark_linear`) of

    M ξ̈ + C ξ̇ + K ξ + Rᵀ K_D(G_N) R ξ + Rᵀ F_V(G_N, H_N) = Q(t_N),        Eq. (9)

1. H_N of every damper from its committed strain history (Eq. 5; `vedlib.ved` state interface);
2. predictor: G_N = G_{N-1};
3. solve the linear step for ξ_N with K_D(G_N), F_V(G_N) (in the space of the dampers: the
   beams' M, C, K are diagonal, and the Woodbury identity leaves an n_dampers × n_dampers system
   per iteration, see `predictor_corrector`);
4. strains γ_N = (R ξ_N)/h (Eq. 8); new G_N, τ_N, W_N solved implicitly per damper (Eq. 3 with the
   trapezoid energy, `vedlib.ved.step_trial_from`: Newton's method from the previous trial's W);
5. corrector: repeat 3–4 until max_d |ΔG_N|/G_N ≤ ``tol`` (default 1e-10), at most ``max_iter``
   times; then commit the strains, stresses and energies and advance velocities and accelerations.
A step that does not converge stops the run; the kernel reports it in its status array, read as
a `CorrectorStatus`, and the caller raises an error naming the step and the residual.

The kernel `predictor_corrector` is the time loop; each of its stages is a named function inlined
into it (`_woodbury` once a run; per step `_predictor` (3, before the iterations), `_elongations`
(3), `_corrector_check` (5), `_displacements` and `_record`). Its arguments are grouped in
NamedTuples (`ModalMatrices`, `Dampers`, `Records`, the `vedlib.moving_loads.LoadTable` and the
`vedlib.ved.HistoryState`); `vedlib.coupled.FractionalModel` builds them.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ._jit import jit
from ._parallel import own_lines
from .integrate import load_state, lu_solve_inplace, newmark_advance, step_loads
from .ved import softening, state_modulus, step_commit, step_history, step_trial_from
from .ved.history import eq7_coefficients

__all__ = ["ModalMatrices", "Dampers", "Settings", "Records", "Outcome", "CorrectorStatus", "predictor_corrector"]

# The slots of the float64 ``status`` array the kernel writes (read by `CorrectorStatus.read`).
_OUTCOME, _STEP, _ITERATIONS, _RESIDUAL, _TOTAL = 0, 1, 2, 3, 4
_SLOTS = 5


class ModalMatrices(NamedTuple):
    """The arrays of a `vedlib.coupled.System` that the kernel reads (Eqs 10b–10f)."""

    M: np.ndarray          # (n, n) mass [kg]
    C: np.ndarray          # (n, n) damping [N s/m]
    K: np.ndarray          # (n, n) stiffness [N/m]
    R: np.ndarray          # (n_dampers, n) elongations D = R ξ [m]
    w_out: np.ndarray      # (n,) midspan weights of the counted deck modes [-]


class Dampers(NamedTuple):
    """Geometry of the dampers, one entry per damper."""

    area: np.ndarray       # (n_dampers,) shear area S [m²]
    thickness: np.ndarray  # (n_dampers,) layer thickness h_VED [m]


class Settings(NamedTuple):
    """The scalars of one run of the kernel."""

    speed: float           # train speed v [m/s]
    dt: float              # time step [s]
    n_steps: int           # steps of the passage, counting t = 0
    temperature: float     # ambient temperature of the dampers [°C]
    tol: float             # corrector: max |dG|/G [-] that ends the iterations of a step
    max_iter: int          # corrector: most iterations of a step


class Woodbury(NamedTuple):
    """The fixed matrices of a run (`_woodbury`): the diagonals of the modal M and C, K0^-1 of
    K0 = K + (2/dt) C + (4/dt²) M, Z = K0^-1 R^T and S = R Z."""

    m: np.ndarray          # (n,) [kg]
    c: np.ndarray          # (n,) [N s/m]
    k0inv: np.ndarray      # (n,) [m/N]
    Z: np.ndarray          # (n, n_dampers) [m/N]
    S: np.ndarray          # (n_dampers, n_dampers) [m/N]


class Records(NamedTuple):
    """Arrays the kernel fills: histories of length n_steps, or of length 0 when not asked for."""

    disp: np.ndarray       # (n_steps,) midspan displacement [m]
    acc: np.ndarray        # (n_steps,) midspan acceleration [m/s²]
    u: np.ndarray          # (n_steps, n) modal displacements ξ [m]
    vel: np.ndarray        # (n_steps, n) modal velocities ξ̇ [m/s]
    Q: np.ndarray          # (n_steps, n) modal forces [N]
    W: np.ndarray          # (n_steps, n_dampers) damper energies [J/m³]
    F: np.ndarray          # (n_steps, n_dampers) damper forces [N]


class Outcome(enum.IntEnum):
    """How a run of `predictor_corrector` ended."""

    CONVERGED = 0               # every step converged
    NOT_CONVERGED = 1           # a step's corrector reached max_iter with |dG|/G > tol
    ENERGY_UPDATE_FAILED = 2    # a damper's implicit energy update had no root (G not > 0)


@dataclass(frozen=True)
class CorrectorStatus:
    """What the kernel reports of a run through its ``status`` array (`new_status`).

    Attributes
    ----------
    outcome : Outcome
    step : int
        The step that failed (0 when converged).
    iterations : int
        Corrector iterations: the most taken by a step, or those of the failed step.
    residual : float
        max |ΔG|/G [-] of the failed step's last iteration (NaN when the energy update failed).
    total_iterations : float
        Iterations of all steps.
    """

    outcome: Outcome
    step: int
    iterations: int
    residual: float
    total_iterations: float

    @staticmethod
    def new_status() -> np.ndarray:
        """The zeroed array a kernel writes at every step, alone in its cache lines."""
        return own_lines(np.zeros(_SLOTS))

    @classmethod
    def read(cls, status: np.ndarray) -> "CorrectorStatus":
        """The record of the array a run of `predictor_corrector` wrote."""
        return cls(Outcome(int(status[_OUTCOME])), int(status[_STEP]), int(status[_ITERATIONS]),
                   float(status[_RESIDUAL]), float(status[_TOTAL]))

    def mean_iterations(self, n_steps: int) -> float:
        """Corrector iterations per step of a run of ``n_steps`` steps (step 0 is the start)."""
        return self.total_iterations / max(n_steps - 1, 1)

    def raise_if_failed(self, dt: float, speed: float, temperature: float, tol: float) -> None:
        """RuntimeError naming the step, time, speed, temperature and residual of a failure."""
        if self.outcome == Outcome.CONVERGED:
            return
        why = ("the corrector did not converge" if self.outcome == Outcome.NOT_CONVERGED else
               "the implicit energy update of a damper failed")
        raise RuntimeError(
            f"{why} at step {self.step} (t = {self.step * dt:.4f} s, speed {speed:.3f} m/s, "
            f"T = {temperature} degC) after {self.iterations} iterations, max |dG|/G = "
            f"{self.residual:.3e} > tol = {tol:.1e}: reduce dt or raise max_iter")


@jit(inline="always")
def _woodbury(system, a0, a1):
    """The `Woodbury` matrices of ``system`` (`ModalMatrices`, M, C, K diagonal: Eqs 10c-e) for
    K0 = K + a1 C + a0 M."""
    M, C, K, R = system.M, system.C, system.K, system.R
    n = M.shape[0]
    nd = R.shape[0]
    m = np.empty(n)
    c_ = np.empty(n)
    k0inv = np.empty(n)
    Z = np.empty((n, nd))
    S = np.empty((nd, nd))
    for r in range(n):
        m[r] = M[r, r]
        c_[r] = C[r, r]
        k0inv[r] = 1.0 / (K[r, r] + a1 * C[r, r] + a0 * M[r, r])
    for r in range(n):
        for d in range(nd):
            Z[r, d] = k0inv[r] * R[d, r]
    for d in range(nd):
        for e in range(nd):
            S[d, e] = 0.0
            for r in range(n):
                S[d, e] += R[d, r] * Z[r, e]
    return Woodbury(m, c_, k0inv, Z, S)


@jit(_nrt=False, inline="always")
def _predictor(wb, state, a0, a1, Q, R, y, Dy):
    """y = K0^-1 r of the Newmark step (r: the loads Q on the deck modes and the committed
    ``state`` (u, v, a)), and the elongations R y it alone would give (``wb``: `Woodbury`)."""
    m, c_, k0inv = wb.m, wb.c, wb.k0inv
    u, vel, acc = state
    nq = Q.shape[0]
    for r in range(m.shape[0]):
        x = m[r] * (a0 * u[r] + 2.0 * a1 * vel[r] + acc[r]) + c_[r] * (a1 * u[r] + vel[r])
        y[r] = k0inv[r] * (x + (Q[r] if r < nq else 0.0))
    for d in range(R.shape[0]):
        x = 0.0
        for c in range(y.shape[0]):
            x += R[d, c] * y[c]
        Dy[d] = x


@jit(_nrt=False, inline="always")
def _elongations(S, KD, FV, Dy, Aw, D):
    """D of (I + S K_D) D = R y - S F_V, Eq. (9) at t_N in the space of the dampers."""
    nd = D.shape[0]
    for d in range(nd):
        x = Dy[d]
        for e in range(nd):
            x -= S[d, e] * FV[e]
            Aw[d, e] = S[d, e] * KD[e] + (1.0 if d == e else 0.0)
        D[d] = x
    if nd == 1:
        D[0] /= Aw[0, 0]
    else:
        lu_solve_inplace(Aw, D)


@jit(_nrt=False, inline="always")
def _corrector_check(G, Gn, tol):
    """Compare the trial moduli Gn with the previous G and take them (G = Gn): returns the
    `Outcome` code (CONVERGED if max |dG|/G <= tol, ENERGY_UPDATE_FAILED if a Gn is not > 0,
    NOT_CONVERGED otherwise) and max |dG|/G."""
    outcome = 0
    err = 0.0
    for d in range(G.shape[0]):
        if not (Gn[d] > 0.0):
            return 2, math.nan
        if abs(Gn[d] - G[d]) > tol * Gn[d]:                     # |dG|/G > tol, no division
            outcome = 1
            err = max(err, abs(Gn[d] - G[d]) / Gn[d])
        G[d] = Gn[d]
    return outcome, err


@jit(_nrt=False, inline="always")
def _displacements(y, Z, KD, D, FV, FD, unew):
    """The damper forces F_D = K_D D + F_V of Eq. (6) and ξ_N = y - Z F_D (Woodbury)."""
    for d in range(D.shape[0]):
        FD[d] = KD[d] * D[d] + FV[d]
    for r in range(y.shape[0]):
        x = y[r]
        for d in range(D.shape[0]):
            x -= Z[r, d] * FD[d]
        unew[r] = x


@jit(_nrt=False, inline="always")
def _record(i, u, vel, Q, W, tau, area, records):
    """Row i of the modal and damper records."""
    nq = Q.shape[0]
    for r in range(u.shape[0]):
        records.u[i, r] = u[r]
        records.vel[i, r] = vel[r]
        records.Q[i, r] = Q[r] if r < nq else 0.0
    for d in range(W.shape[0]):
        records.W[i, d] = W[d]
        records.F[i, d] = area[d] * tau[d]


@jit(_nrt=False, inline="always")
def _fail(status, outcome, step, iterations, residual):
    status[_OUTCOME] = outcome
    status[_STEP] = step
    status[_ITERATIONS] = iterations
    status[_RESIDUAL] = residual


@jit
def predictor_corrector(system, dampers, tab, st, settings, records, status):
    """Predictor–corrector of Eq. (9) with fractional dampers; returns (peak |acc|, peak |disp|).

    ``status``: the array of `CorrectorStatus.new_status`, written at every step and read
    back by `CorrectorStatus.read`; on failure the run stops at that step. Records are filled
    when of length n_steps.
    The dampers start from the energies W_0 in ``st.energy`` (Eq. 3 sets G_0 from them).
    ``system``: `ModalMatrices` (M, C, K diagonal: modal, Eqs 10c–e); ``dampers``: `Dampers`;
    ``tab``: the `vedlib.moving_loads.LoadTable` of the train on the deck; ``st``: the
    `vedlib.ved.HistoryState`; ``settings``: `Settings`; ``records``: `Records`.

    The corrector iterates in the space of the dampers. With K0 = K + (2/dt) C + (4/dt²) M, the
    Newmark step (K0 + Rᵀ K_D R) ξ = r - Rᵀ F_V is, by the Woodbury identity, ξ = y - Z F_D with
    y = K0⁻¹ r, Z = K0⁻¹ Rᵀ and the damper forces F_D = K_D D + F_V; the elongations D = R ξ
    solve (I + S K_D) D = R y - S F_V with S = R Z (n_dampers × n_dampers, fixed for the run).
    y is one product per step; an iteration costs O(n_dampers²) instead of an n × n elimination.
    """
    v, dt, n_steps = settings.speed, settings.dt, settings.n_steps
    temperature, tol, max_iter = settings.temperature, settings.tol, settings.max_iter
    M, R, w_out = system.M, system.R, system.w_out
    area, thick = dampers.area, dampers.thickness
    n = M.shape[0]
    nq = tab.re.shape[0]
    nd = R.shape[0]
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    wb = _woodbury(system, a0, a1)
    u = np.zeros(n)
    vel = np.zeros(n)
    acc = np.zeros(n)
    unew = np.zeros(n)
    y = np.zeros(n)
    Q = np.zeros(nq)
    phases, window = load_state(v, dt, tab.length, nq)
    Aw = np.zeros((nd, nd))
    Dy = np.zeros(nd)
    D = np.zeros(nd)
    H = np.zeros(nd)
    G = np.empty(nd)
    Gn = np.empty(nd)
    gam = np.zeros(nd)
    tau = np.zeros(nd)
    W = np.zeros(nd)
    KD = np.zeros(nd)
    FV = np.zeros(nd)
    FD = np.zeros(nd)
    ew = np.empty(nd)                                           # e(W) of the last trial
    inv_thick = 1.0 / thick
    for d in range(nd):                                         # Eq. (3) at W_0
        G[d] = state_modulus(st, temperature, st.energy[d])
        W[d] = st.energy[d]
        ew[d] = softening(st.amplitude, st.beta, st.theta, st.T0, temperature, W[d])
    store = records.disp.size == n_steps
    rec = records.u.shape[0] == n_steps
    if rec:
        for d in range(nd):
            records.W[0, d] = st.energy[d]
    peak_a = 0.0
    peak_d = 0.0
    max_it = 0
    status[_OUTCOME] = 0.0
    status[_TOTAL] = 0.0
    if store:
        records.disp[0] = 0.0
        records.acc[0] = 0.0
    for i in range(1, n_steps):
        step_loads(i, v, dt, tab, window, phases, Q)            # Eq. (10h)
        _predictor(wb, (u, vel, acc), a0, a1, Q, R, y, Dy)
        step_history(st, H)                                     # Eq. (5), past strains only
        outcome = 1
        err = 0.0
        it = 0
        for it in range(1, max_iter + 1):
            for d in range(nd):                                 # Eqs (7a), (7b)
                KD[d], FV[d] = eq7_coefficients(G[d], st.c, H[d], area[d], thick[d])
            _elongations(wb.S, KD, FV, Dy, Aw, D)
            for d in range(nd):                                 # Eq. (8)
                gam[d] = D[d] * inv_thick[d]
            step_trial_from(st, temperature, gam, H, W, ew, tau, Gn)   # Eq. (3), implicit W_N
            outcome, err = _corrector_check(G, Gn, tol)
            if outcome != 1:
                break
        if outcome != 0:
            _fail(status, outcome, i, it, err)
            return peak_a, peak_d
        if it > max_it:
            max_it = it
        status[_TOTAL] += it
        step_commit(st, gam, tau, W)
        _displacements(y, wb.Z, KD, D, FV, FD, unew)
        d_out, a_out = newmark_advance(unew, u, vel, acc, a0, a1, w_out)
        if store:
            records.disp[i] = d_out
            records.acc[i] = a_out
        if rec:
            _record(i, u, vel, Q, W, tau, area, records)
        if abs(a_out) > peak_a:
            peak_a = abs(a_out)
        if abs(d_out) > peak_d:
            peak_d = abs(d_out)
    status[_ITERATIONS] = max_it
    return peak_a, peak_d
