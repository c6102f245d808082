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
A step that does not converge is an error naming the step and the residual.

Its arguments are grouped in NamedTuples (`ModalMatrices`, `Dampers`, `Records`, the
`vedlib.moving_loads.LoadTable` and the `vedlib.ved.HistoryState`); `vedlib.coupled` builds them.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._jit import jit
from .integrate import load_state, lu_solve_inplace, newmark_advance, step_loads
from .ved import softening, state_modulus, step_commit, step_history, step_trial_from
from .ved.history import eq7_coefficients

__all__ = ["ModalMatrices", "Dampers", "Records", "predictor_corrector"]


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
    thickness: np.ndarray  # (n_dampers,) thickness h [m]


class Records(NamedTuple):
    """Arrays the kernel fills: histories of length n_steps, or of length 0 when not asked for."""

    disp: np.ndarray       # (n_steps,) midspan displacement [m]
    acc: np.ndarray        # (n_steps,) midspan acceleration [m/s²]
    u: np.ndarray          # (n_steps, n) modal displacements ξ [m]
    vel: np.ndarray        # (n_steps, n) modal velocities ξ̇ [m/s]
    Q: np.ndarray          # (n_steps, n) modal forces [N]
    W: np.ndarray          # (n_steps, n_dampers) damper energies [J/m³]
    F: np.ndarray          # (n_steps, n_dampers) damper forces [N]


@jit
def predictor_corrector(system, dampers, tab, v, dt, n_steps, st, temperature, tol, max_iter,
                        records, status):
    """Predictor–corrector of Eq. (9) with fractional dampers; returns (peak |acc|, peak |disp|).

    ``status`` (float64, 5): [0 ok / 1 no convergence / 2 energy update failed, step, iterations
    (the most of a step), residual, iterations of all steps]; on failure the run stops at that
    step. Records are filled when of length n_steps.
    The dampers start from the energies W_0 in ``st.energy`` (Eq. 3 sets G_0 from them).
    ``system``: `ModalMatrices` (M, C, K diagonal: modal, Eqs 10c–e); ``dampers``: `Dampers`;
    ``tab``: the `vedlib.moving_loads.LoadTable` of the train on the deck; ``records``: `Records`.

    The corrector iterates in the space of the dampers. With K0 = K + (2/dt) C + (4/dt²) M, the
    Newmark step (K0 + Rᵀ K_D R) ξ = r - Rᵀ F_V is, by the Woodbury identity, ξ = y - Z F_D with
    y = K0⁻¹ r, Z = K0⁻¹ Rᵀ and the damper forces F_D = K_D D + F_V; the elongations D = R ξ
    solve (I + S K_D) D = R y - S F_V with S = R Z (n_dampers × n_dampers, fixed for the run).
    y is one product per step; an iteration costs O(n_dampers²) instead of an n × n elimination.
    """
    M, C, K, R, w_out = system.M, system.C, system.K, system.R, system.w_out
    area, thick = dampers.area, dampers.thickness
    disp_out, acc_out = records.disp, records.acc
    rec_u, rec_v, rec_Q, rec_W, rec_F = records.u, records.vel, records.Q, records.W, records.F
    n = M.shape[0]
    nq = tab.re.shape[0]
    nd = R.shape[0]
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    m = np.empty(n)                                             # the diagonals (modal, Eqs 10c-e)
    c_ = np.empty(n)
    k0inv = np.empty(n)                                         # K0^-1
    for r in range(n):
        m[r] = M[r, r]
        c_[r] = C[r, r]
        k0inv[r] = 1.0 / (K[r, r] + a1 * C[r, r] + a0 * M[r, r])
    Z = np.empty((n, nd))                                       # K0^-1 R^T
    for r in range(n):
        for d in range(nd):
            Z[r, d] = k0inv[r] * R[d, r]
    S = np.zeros((nd, nd))                                      # R K0^-1 R^T
    for d in range(nd):
        for e in range(nd):
            for r in range(n):
                S[d, e] += R[d, r] * Z[r, e]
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
    store = disp_out.size == n_steps
    rec = rec_u.shape[0] == n_steps
    if rec:
        for d in range(nd):
            rec_W[0, d] = st.energy[d]
    peak_a = 0.0
    peak_d = 0.0
    max_it = 0
    status[0] = 0.0
    status[4] = 0.0
    if store:
        disp_out[0] = 0.0
        acc_out[0] = 0.0
    for i in range(1, n_steps):
        step_loads(i, v, dt, tab, window, phases, Q)            # Eq. (10h)
        for r in range(n):                                      # y = K0^-1 r (Newmark)
            x = m[r] * (a0 * u[r] + 2.0 * a1 * vel[r] + acc[r]) + c_[r] * (a1 * u[r] + vel[r])
            y[r] = k0inv[r] * (x + (Q[r] if r < nq else 0.0))
        for d in range(nd):                                     # R y
            x = 0.0
            for c in range(n):
                x += R[d, c] * y[c]
            Dy[d] = x
        step_history(st, H)                                     # Eq. (5), past strains only
        converged = False
        err = 0.0
        it = 0
        for it in range(1, max_iter + 1):
            for d in range(nd):                                 # Eqs (7a), (7b)
                KD[d], FV[d] = eq7_coefficients(G[d], st.c, H[d], area[d], thick[d])
            for d in range(nd):                                 # (I + S K_D) D = R y - S F_V
                x = Dy[d]
                for e in range(nd):
                    x -= S[d, e] * FV[e]
                    Aw[d, e] = S[d, e] * KD[e] + (1.0 if d == e else 0.0)
                D[d] = x
            if nd == 1:
                D[0] /= Aw[0, 0]
            else:
                lu_solve_inplace(Aw, D)                         # Eq. (9) at t_N
            for d in range(nd):                                 # Eq. (8)
                gam[d] = D[d] * inv_thick[d]
            step_trial_from(st, temperature, gam, H, W, ew, tau, Gn)   # Eq. (3), implicit W_N
            converged = True
            err = 0.0
            for d in range(nd):
                if not (Gn[d] > 0.0):
                    status[0] = 2.0
                    status[1] = i
                    status[2] = it
                    status[3] = math.nan
                    return peak_a, peak_d
                if abs(Gn[d] - G[d]) > tol * Gn[d]:             # |dG|/G > tol, no division
                    converged = False
                    err = max(err, abs(Gn[d] - G[d]) / Gn[d])
                G[d] = Gn[d]
            if converged:
                break
        if not converged:
            status[0] = 1.0
            status[1] = i
            status[2] = it
            status[3] = err
            return peak_a, peak_d
        if it > max_it:
            max_it = it
        status[4] += it
        step_commit(st, gam, tau, W)
        for d in range(nd):                                     # F_D of Eq. (6)
            FD[d] = KD[d] * D[d] + FV[d]
        for r in range(n):                                      # ξ = y - Z F_D
            x = y[r]
            for d in range(nd):
                x -= Z[r, d] * FD[d]
            unew[r] = x
        d_out, a_out = newmark_advance(unew, u, vel, acc, a0, a1, w_out)
        if store:
            disp_out[i] = d_out
            acc_out[i] = a_out
        if rec:
            for r in range(n):
                rec_u[i, r] = u[r]
                rec_v[i, r] = vel[r]
                rec_Q[i, r] = Q[r] if r < nq else 0.0
            for d in range(nd):
                rec_W[i, d] = W[d]
                rec_F[i, d] = area[d] * tau[d]
        if abs(a_out) > peak_a:
            peak_a = abs(a_out)
        if abs(d_out) > peak_d:
            peak_d = abs(d_out)
    status[2] = max_it
    return peak_a, peak_d
