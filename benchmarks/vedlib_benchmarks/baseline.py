"""Kernels kept as the baselines and oracles of `vedlib_benchmarks.benchmark` (which times the
library's kernels beside them and checks that they agree) and of the tests that compare the
library's kernels with them bit for bit. Not part of vedlib.

`coupled_fractional_v1`: the predictor–corrector of Eq. (9) that solved the full n × n Newmark
system (K0 + Rᵀ K_D R) ξ = rhs by Gaussian elimination at every corrector iteration and evaluated
the modal loads of Eq. (10h) with two trigonometric calls per deck mode and step.
"""
from __future__ import annotations

import math

import numpy as np

from vedlib._jit import jit
from vedlib.corrector import Records
from vedlib.coupled import N_AUX_MODES, N_DECK_MODES, FractionalModel, assemble
from vedlib.integrate import lu_solve_inplace, newmark_advance, start_phases
from vedlib.modal import modal_setup, n_steps as step_total, step_count
from vedlib.moving_loads import load_table
from vedlib.moving_loads import advance_window
from vedlib.ved import HistoryState, state_modulus, step_trial
from vedlib.ved.history import _FAST, _WINDOW, eq7_coefficients

__all__ = ["coupled_fractional_v1", "coupled_passage_v1", "bare_exact_v1", "envelope_exact_v1",
           "envelope_plain", "signature_numpy"]


@jit(_nrt=False)
def advance_phases(i, s, L, zr, zi, rr, ri):
    """Phases at step i (front at s [m]) from those at step i - 1 by one rotation, recomputed
    from s every 256 steps (the rounding of the rotations does not accumulate)."""
    for j in range(zr.size):
        if i % 256 == 0:
            ang = (j + 1) * np.pi * s / L
            zr[j] = np.cos(ang)
            zi[j] = np.sin(ang)
        else:
            t = zr[j] * rr[j] - zi[j] * ri[j]
            zi[j] = zr[j] * ri[j] + zi[j] * rr[j]
            zr[j] = t


@jit
def deck_forces(pos, pre_re, pre_im, L, s, first, last, out):
    """Q_j(s) of Eq. (10h) for the deck modes j = 1..out.size at front position s [m]."""
    for j in range(out.size):
        ang = (j + 1) * np.pi * s / L
        sr = pre_re[j, last + 1] - pre_re[j, first]
        si = pre_im[j, last + 1] - pre_im[j, first]
        out[j] = np.sin(ang) * sr + np.cos(ang) * si


# The library kernels the elimination kernel called, frozen as it called them: the library has
# since changed them (the history evaluation chosen by the state's class, the Newmark state as
# one argument), which made this baseline 2.4x faster and its ratio no longer the one stated.
@jit
def newmark_rhs_v1(M, C, u, vel, acc, a0, a1, Q, rhs):
    """`vedlib.integrate.newmark_rhs` as the elimination kernel used it: rhs = Q + M (a0 u +
    2 a1 v + a) + C (a1 u + v), Newmark's right side; Q on the first dofs."""
    n = M.shape[0]
    nq = Q.size
    for r in range(n):
        x = 0.0
        for c in range(n):
            x += M[r, c] * (a0 * u[c] + 2.0 * a1 * vel[c] + acc[c]) + C[r, c] * (a1 * u[c] + vel[c])
        rhs[r] = x + (Q[r] if r < nq else 0.0)


@jit(_nrt=False)
def step_history_v1(st, H):
    """`vedlib.ved.step_history` as the elimination kernel used it: the evaluation chosen by
    ``st.mode`` at every step. H_N of Eq. (5) for the next step N = step + 1, from committed strains only; writes H."""
    N = st.step[0] + 1
    n_d = st.strain.shape[0]
    for d in range(n_d):
        h = 0.0
        if st.mode == _FAST:
            k0 = st.k0
            kmax = min(k0 - 1, N - 1)
            mask = k0 - 1  # k0 is a power of two: ring slot of n is n & mask
            for k in range(1, kmax + 1):  # direct lags, n = N - k >= 1
                h += st.weights[k] * st.strain[d, (N - k) & mask]
            # lags >= k0: sum_j c_j S_j, four partial sums (the loop is latency-bound)
            J = st.coef.shape[0]
            s0 = s1 = s2 = s3 = 0.0
            j = 0
            while j + 4 <= J:
                s0 += st.coef[j] * st.soe[d, j]
                s1 += st.coef[j + 1] * st.soe[d, j + 1]
                s2 += st.coef[j + 2] * st.soe[d, j + 2]
                s3 += st.coef[j + 3] * st.soe[d, j + 3]
                j += 4
            while j < J:
                s0 += st.coef[j] * st.soe[d, j]
                j += 1
            h += (s0 + s1) + (s2 + s3)
        elif st.mode == _WINDOW:
            kmax = min(N - 1, st.window)
            mask = st.strain.shape[1] - 1  # ring of a power of two > window: slot of n is n & mask
            for k in range(1, kmax + 1):  # Eq. (5), n = N - k; truncated at the window
                h += st.weights[k] * st.strain[d, (N - k) & mask]
        else:
            kmax = min(N - 1, st.window)
            for k in range(1, kmax + 1):  # Eq. (5), n = N - k, the whole history
                h += st.weights[k] * st.strain[d, N - k]
        # gamma(0) term of Eq. (5), branch-free: weights0 = [0] if all gamma_0 = 0
        i0 = N if N < st.weights0.shape[0] else 0
        H[d] = h + st.weights0[i0] * st.initial_strain[d]


@jit(_nrt=False)
def step_commit_v1(st, gamma, tau, W):
    """`vedlib.ved.step_commit` as the elimination kernel used it (``st.mode`` at every step).
    Accept step N = step + 1 with strains gamma, stresses tau and energies W (each (n_d,))."""
    N = st.step[0] + 1
    if N > st.n_max:
        raise IndexError("HistoryState is full: n_steps_max steps already committed")
    n_d = st.strain.shape[0]
    for d in range(n_d):
        if st.mode == _FAST:
            k0 = st.k0
            mask = k0 - 1
            st.strain[d, N & mask] = gamma[d]
            if N + 1 - k0 >= 1:  # gamma_{N+1-k0} reaches lag k0 at the next step
                g = st.strain[d, (N + 1 - k0) & mask]
                for j in range(st.coef.shape[0]):
                    st.soe[d, j] = st.decay[j] * st.soe[d, j] + st.shift[j] * g
        elif st.mode == _WINDOW:
            st.strain[d, N & (st.strain.shape[1] - 1)] = gamma[d]
        else:
            st.strain[d, N] = gamma[d]
        st.last_strain[d] = gamma[d]
        st.last_stress[d] = tau[d]
        st.energy[d] = W[d]
    st.step[0] = N


@jit
def coupled_fractional_v1(system, dampers, tab, v, dt, n_steps, st, temperature, tol, max_iter,
                          records, status):
    """Predictor–corrector of Eq. (9) with fractional dampers; returns (peak |acc|, peak |disp|).

    ``status`` (float64, 4): [0 ok / 1 no convergence / 2 energy update failed, step, iterations,
    residual]; on failure the run stops at that step. Records are filled when of length n_steps.
    The dampers start from the energies W_0 in ``st.energy`` (Eq. 3 sets G_0 from them).
    ``system``: `ModalMatrices`; ``dampers``: `Dampers`; ``tab``: the
    `vedlib.moving_loads.LoadTable` of the train on the deck; ``records``: `Records`.
    """
    M, C, K, R, w_out = system.M, system.C, system.K, system.R, system.w_out
    area, thick = dampers.area, dampers.thickness
    pos, pre_re, pre_im, L = tab.positions, tab.re, tab.im, tab.length
    disp_out, acc_out = records.disp, records.acc
    rec_u, rec_v, rec_Q, rec_W, rec_F = records.u, records.vel, records.Q, records.W, records.F
    n = M.shape[0]
    nq = pre_re.shape[0]
    nd = R.shape[0]
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    K0 = K + a1 * C + a0 * M
    u = np.zeros(n)
    vel = np.zeros(n)
    acc = np.zeros(n)
    unew = np.zeros(n)
    Q = np.zeros(nq)
    rhs0 = np.zeros(n)
    Aw = np.zeros((n, n))
    H = np.zeros(nd)
    G = np.empty(nd)
    Gn = np.empty(nd)
    gam = np.zeros(nd)
    tau = np.zeros(nd)
    W = np.zeros(nd)
    KD = np.zeros(nd)
    FV = np.zeros(nd)
    for d in range(nd):                                         # Eq. (3) at W_0
        G[d] = state_modulus(st, temperature, st.energy[d])
    store = disp_out.size == n_steps
    rec = rec_u.shape[0] == n_steps
    if rec:
        for d in range(nd):
            rec_W[0, d] = st.energy[d]
    first, last = 0, -1
    peak_a = 0.0
    peak_d = 0.0
    max_it = 0
    status[0] = 0.0
    if store:
        disp_out[0] = 0.0
        acc_out[0] = 0.0
    for i in range(1, n_steps):
        s = v * dt * i
        first, last = advance_window(pos, s, L, first, last)
        deck_forces(pos, pre_re, pre_im, L, s, first, last, Q)
        newmark_rhs_v1(M, C, u, vel, acc, a0, a1, Q, rhs0)
        step_history_v1(st, H)                                  # Eq. (5), past strains only
        converged = False
        err = 0.0
        it = 0
        for it in range(1, max_iter + 1):
            for d in range(nd):                                 # Eqs (7a), (7b)
                KD[d], FV[d] = eq7_coefficients(G[d], st.c, H[d], area[d], thick[d])
            for r in range(n):
                unew[r] = rhs0[r]
                for d in range(nd):
                    unew[r] -= R[d, r] * FV[d]
                for c in range(n):
                    x = K0[r, c]
                    for d in range(nd):
                        x += R[d, r] * KD[d] * R[d, c]
                    Aw[r, c] = x
            lu_solve_inplace(Aw, unew)                          # Eq. (9) at t_N
            for d in range(nd):                                 # Eqs (10f), (8)
                D = 0.0
                for c in range(n):
                    D += R[d, c] * unew[c]
                gam[d] = D / thick[d]
            step_trial(st, temperature, gam, H, tau, W, Gn)     # Eq. (3) implicit in W_N
            err = 0.0
            for d in range(nd):
                if not (Gn[d] > 0.0):
                    status[0] = 2.0
                    status[1] = i
                    status[2] = it
                    status[3] = math.nan
                    return peak_a, peak_d
                e = abs(Gn[d] - G[d]) / Gn[d]
                if e > err:
                    err = e
                G[d] = Gn[d]
            if err <= tol:
                converged = True
                break
        if not converged:
            status[0] = 1.0
            status[1] = i
            status[2] = it
            status[3] = err
            return peak_a, peak_d
        if it > max_it:
            max_it = it
        step_commit_v1(st, gam, tau, W)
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


@jit
def bare_exact_v1(A, B, omega, zeta, inv_mass, w_out, tab, v, dt, n_steps, disp_out, acc_out):
    """Step uncoupled modes by the exact recurrence; return (peak |acc|, peak |disp|) of w_out·q.

    ``tab``: the `vedlib.moving_loads.LoadTable` of the train on the span.

    ``disp_out``/``acc_out`` of length n_steps are filled when they have that length (else size 0).
    Q_j at each step by Eq. (10h) through the prefix sums; the phase e^{ijπVt/L} by rotation,
    re-synchronised every 256 steps.
    """
    pos, pre_re, pre_im, L = tab.positions, tab.re, tab.im, tab.length
    nm = omega.size
    q = np.zeros(nm)
    qd = np.zeros(nm)
    p_old = np.zeros(nm)
    zr, zi, rr, ri = np.empty(nm), np.empty(nm), np.empty(nm), np.empty(nm)
    start_phases(v, dt, L, zr, zi, rr, ri)
    store = disp_out.size == n_steps
    first, last = 0, -1
    peak_a = 0.0
    peak_d = 0.0
    if store:
        disp_out[0] = 0.0
        acc_out[0] = 0.0
    for i in range(1, n_steps):
        s = v * dt * i
        first, last = advance_window(pos, s, L, first, last)
        advance_phases(i, s, L, zr, zi, rr, ri)
        d = 0.0
        a = 0.0
        for j in range(nm):
            sr = pre_re[j, last + 1] - pre_re[j, first]
            si = pre_im[j, last + 1] - pre_im[j, first]
            p_new = (zi[j] * sr + zr[j] * si) * inv_mass          # Q_j/M_j, Eq. (10h)
            q0 = q[j]
            q[j] = A[j, 0, 0] * q0 + A[j, 0, 1] * qd[j] + B[j, 0, 0] * p_old[j] + B[j, 0, 1] * p_new
            qd[j] = A[j, 1, 0] * q0 + A[j, 1, 1] * qd[j] + B[j, 1, 0] * p_old[j] + B[j, 1, 1] * p_new
            p_old[j] = p_new
            qdd = p_new - 2.0 * zeta[j] * omega[j] * qd[j] - omega[j] * omega[j] * q[j]
            d += w_out[j] * q[j]
            a += w_out[j] * qdd
        if store:
            disp_out[i] = d
            acc_out[i] = a
        if abs(a) > peak_a:
            peak_a = abs(a)
        if abs(d) > peak_d:
            peak_d = abs(d)
    return peak_a, peak_d


@jit
def envelope_exact_v1(A, B, omega, zeta, inv_mass, w_out, tab, speeds, dt, tail, peaks):
    """Peak |acc| of `bare_exact_v1` for each speed [m/s] (serial; callers split speeds on threads)."""
    empty = np.zeros(0)
    for k in range(speeds.size):
        v = speeds[k]
        n_steps = step_count(tab.positions[-1], tab.length, v, dt, tail)
        pa, pd = bare_exact_v1(A, B, omega, zeta, inv_mass, w_out, tab, v, dt, n_steps, empty, empty)
        peaks[k] = pa


@jit
def envelope_plain(A, B, omega, zeta, inv_mass, w_out, axles, L, speeds, dt, tail, peaks):
    """The plain loop: the exact recurrence of `bare_exact_v1` with Q_j of Eq. (10h) summed
    directly over every axle at every step, one sine per axle on the span. ``axles``: (axle
    positions [m], axle loads [N])."""
    positions, loads = axles
    nm = omega.size
    q = np.zeros(nm)
    qd = np.zeros(nm)
    p_old = np.zeros(nm)
    for k in range(speeds.size):
        v = speeds[k]
        n_steps = step_count(positions[-1], L, v, dt, tail)
        q[:] = 0.0
        qd[:] = 0.0
        p_old[:] = 0.0
        peak = 0.0
        for i in range(1, n_steps):
            s = v * dt * i
            a = 0.0
            for j in range(nm):
                p_new = 0.0
                for m in range(positions.size):
                    x = s - positions[m]
                    if 0.0 <= x <= L:
                        p_new += loads[m] * np.sin((j + 1) * np.pi * x / L)
                p_new *= inv_mass
                q0 = q[j]
                q[j] = A[j, 0, 0] * q0 + A[j, 0, 1] * qd[j] + B[j, 0, 0] * p_old[j] + B[j, 0, 1] * p_new
                qd[j] = A[j, 1, 0] * q0 + A[j, 1, 1] * qd[j] + B[j, 1, 0] * p_old[j] + B[j, 1, 1] * p_new
                p_old[j] = p_new
                a += w_out[j] * (p_new - 2.0 * zeta[j] * omega[j] * qd[j] - omega[j] ** 2 * q[j])
            if abs(a) > peak:
                peak = abs(a)
        peaks[k] = peak


def coupled_passage_v1(deck, train, speed: float, retrofit, temperature: float = 20.0):
    """Peak |midspan acceleration| [m/s²] of one retrofitted passage by `coupled_fractional_v1`,
    with the defaults of `vedlib.dynamics.passage` (4 + 2 modes, fast history, tol 1e-10) and the
    histories stored as it stores them: the baseline of the benchmark's retrofitted passage."""
    setup = modal_setup(deck, N_DECK_MODES, None)
    system = assemble(deck, retrofit, setup.n_modes, N_AUX_MODES)
    tab = load_table(train, deck.length, system.n_deck)
    n = step_total(train, deck.length, speed, setup.dt, setup.tail)
    nd = len(retrofit.dampers)
    st = HistoryState.new(retrofit.material, setup.dt, nd, n)
    m, dampers = FractionalModel.kernel_arrays(system, retrofit)
    e, f = np.zeros((0, system.M.shape[0])), np.zeros((0, nd))
    status = np.zeros(4)
    pa, _ = coupled_fractional_v1(m, dampers, tab, float(speed), setup.dt, n, st, float(temperature),
                                  1e-10, 50, Records(np.empty(n), np.empty(n), e, e, e, f, f), status)
    if status[0] != 0:
        raise RuntimeError(f"the baseline kernel failed at step {int(status[1])}")
    return pa



def signature_numpy(train, lam):
    """The undamped signature max_k |Σ_{i<=k} P_i exp(2πi x_i/λ)| [N] at the wavelengths ``lam``
    [m] as plain numpy writes it: a (λ, axles) array of phasors and its cumulative sum (the
    baseline of `vedlib.signature.signature`)."""
    z = train.axle_loads * np.exp(2j * np.pi * train.axle_positions[None, :] / lam[:, None])
    return np.abs(np.cumsum(z, axis=1)).max(axis=1)
