"""Time integrators of the modal equations (Eq. 9), as numba kernels on arrays.

* `bare_exact`: the exact recurrence (Nigam–Jennings type) of uncoupled modal oscillators
  q̈ + 2ζω q̇ + ω² q = Q(t)/M for a load varying linearly between steps. Each step maps
  (q, q̇)_i to (q, q̇)_{i+1} with 2×2 matrices from the exponential of the oscillator augmented by
  the linear load (`exact_coefficients`).
* `newmark_linear`: the implicit Newmark average-acceleration step (γ = 1/2, β = 1/4) of a
  coupled linear system M ξ̈ + C ξ̇ + K ξ = Q(t), the step the fractional predictor–corrector of the
  retrofitted system builds on (`vedlib.coupled`).

Loads come from the prefix tables of `vedlib.moving_loads`; the response is the weighted sum
``w_out · ξ`` (the deck's midspan with the modes it counts).
"""
from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from ._jit import jit
from .modal import step_count
from .moving_loads import advance_window

__all__ = ["exact_coefficients", "LinearSystem"]


class LinearSystem(NamedTuple):
    """What `newmark_linear` reads of a linear modal system M ξ̈ + C ξ̇ + K ξ = Q(t)."""

    M: np.ndarray          # (n, n) mass [kg]
    C: np.ndarray          # (n, n) damping [N s/m]
    K: np.ndarray          # (n, n) stiffness [N/m]
    w_out: np.ndarray      # (n,) weights of the response w_out·ξ [-]


def exact_coefficients(omega, zeta, dt):
    """Exact-recurrence matrices of damped oscillators under piecewise-linear load.

    Returns ``A, B`` of shape (n, 2, 2) with (q, q̇)_{i+1} = A (q, q̇)_i + B (p_i, p_{i+1}),
    p = Q/M [m/s²], for circular frequencies ``omega`` [rad/s] and damping ratios ``zeta`` [-].
    The exponentials are numpy loops over the entries, all modes at once, neither scipy's
    (a BLAS call here would leave the BLAS library's threads spinning on the cores the envelope
    threads need next) nor a numba kernel (its compile would be half of a cold start's first
    envelope); each mode sees the same operations in the same order as a scalar loop.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
    zeta = np.broadcast_to(np.asarray(zeta, dtype=float), omega.shape)
    A, B = _coefficients(omega.tobytes(), np.ascontiguousarray(zeta).tobytes(), float(dt))
    return A.copy(), B.copy()


@functools.lru_cache(maxsize=256)
def _coefficients(omega_bytes, zeta_bytes, dt):
    """`exact_coefficients` of the frequencies and damping ratios given as float64 bytes,
    remembered: a sweep asks for the same deck's matrices at every case (about 1 ms each)."""
    omega = np.frombuffer(omega_bytes)
    zeta = np.frombuffer(zeta_bytes)
    F = np.zeros((omega.size, 4, 4))
    F[:, 0, 1] = dt
    F[:, 1, 0], F[:, 1, 1], F[:, 1, 2] = -omega * omega * dt, -2.0 * zeta * omega * dt, dt
    F[:, 2, 3] = dt                          # p' = r, r' = 0: load linear within the step
    E = _expm(F)
    A = np.ascontiguousarray(E[:, :2, :2])
    B = np.empty((omega.size, 2, 2))
    B[:, :, 0] = E[:, :2, 2] - E[:, :2, 3] / dt
    B[:, :, 1] = E[:, :2, 3] / dt
    return A, B


def _matmul(X, Y):
    """X @ Y of stacks of small square matrices (m, n, n), summed over the inner index in
    order (no BLAS)."""
    n = X.shape[-1]
    out = np.empty_like(X)
    for i in range(n):
        for j in range(n):
            acc = np.zeros(X.shape[0])
            for m in range(n):
                acc = acc + X[:, i, m] * Y[:, m, j]
            out[:, i, j] = acc
    return out


def _expm(F):
    """exp(F) of small square matrices F, (n, n) or a stack (m, n, n): scaling each to norm
    <= 1/2, Taylor series to round-off, squaring back."""
    F = np.asarray(F, dtype=float)
    single = F.ndim == 2
    F = F.reshape((-1,) + F.shape[-2:])
    n = F.shape[-1]
    norm = np.zeros(F.shape[0])              # 1-norm: largest column sum
    for j in range(n):
        c = np.zeros(F.shape[0])
        for i in range(n):
            c = c + np.abs(F[:, i, j])
        norm = np.maximum(norm, c)
    s = np.zeros(F.shape[0], dtype=np.int64)
    while np.any(norm > 0.5):
        big = norm > 0.5
        norm[big] *= 0.5
        s[big] += 1
    scale = 0.5 ** s
    E = np.repeat(np.eye(n)[None], F.shape[0], axis=0)
    T = E.copy()
    going = np.ones(F.shape[0], dtype=bool)  # the series of each matrix stops on its own
    for k in range(1, 30):                   # ||X||^k / k! < 1e-17 well before k = 30
        tmp = _matmul(T[going], F[going]) * scale[going, None, None] / k
        T[going] = tmp
        E[going] += tmp
        going[going] = np.abs(tmp).max(axis=(1, 2)) >= 1e-18   # E has entries of order 1
        if not going.any():
            break
    for r in range(int(s.max(initial=0))):
        sq = s > r
        E[sq] = _matmul(E[sq], E[sq])
    return E[0] if single else E


@jit(_nrt=False)
def start_phases(v, dt, L, zr, zi, rr, ri):
    """Phases e^{ijπs/L} = zr + i zi at s = 0 and their rotation per step rr + i ri =
    e^{ijπ v dt/L}, j = 1..zr.size (the moving-load factor of Eq. 10h)."""
    for j in range(zr.size):
        zr[j] = 1.0
        zi[j] = 0.0
        rr[j] = np.cos((j + 1) * np.pi * v * dt / L)
        ri[j] = np.sin((j + 1) * np.pi * v * dt / L)


@jit(_nrt=False, inline="always")
def next_phase(i, j, s, L, zr, zi, rr, ri):
    """The phase e^{i(j+1)πs/L} = zr + i zi of mode j + 1 at step i (front at s [m]) from that of
    step i - 1 by one rotation rr + i ri, recomputed from s every 256 steps (the rounding of the
    rotations does not accumulate); Eq. (10h)."""
    if i % 256 == 0:
        ang = (j + 1) * np.pi * s / L
        return np.cos(ang), np.sin(ang)
    return zr * rr - zi * ri, zr * ri + zi * rr


#: Steps of a block of `bare_exact`: each mode is stepped through a block in turn.
BLOCK = 4096


@jit(_nrt=False)
def window_sums(pos, pre_re, pre_im, j, first, last):
    """For the axles [first, last] on the span: the position of the next axle to enter (inf when
    none is left), of the first axle, the next to leave (inf when all have left), and the sum
    P_k e^{-ijπp_k/L} over them for mode j + 1 (Eq. 10h, from the prefix sums)."""
    n = pos.size
    p_in = pos[last + 1] if last + 1 < n else np.inf
    p_out = pos[first] if first < n else np.inf
    return p_in, p_out, pre_re[j, last + 1] - pre_re[j, first], pre_im[j, last + 1] - pre_im[j, first]


# Inlined (numba IR) into envelope_exact: one function to compile on a cold start, and its loop
# specialised to the envelope (no stored histories).
@jit(inline="always")
def bare_exact(arrays, tab, v, dt, n_steps, disp_out, acc_out):
    """Step uncoupled modes by the exact recurrence; return (peak |acc|, peak |disp|) of w_out·q.

    ``arrays``: the `vedlib.bare.ModalArrays` (A, B, omega, zeta, inv_mass, w_out) of the deck;
    ``tab``: the `vedlib.moving_loads.LoadTable` of the train on the span.
    ``disp_out``/``acc_out`` of length n_steps are filled when they have that length; else (size
    0) only the peaks are computed, in one block of memory (an envelope): ``disp_out`` of size 0
    skips the displacement (peak |disp| returned 0.0), of size 1 keeps its peak (not stored).
    Q_j at each step by Eq. (10h) through the prefix sums; the phase e^{ijπVt/L} by rotation,
    re-synchronised every 256 steps. The run [first, last] of axles on the span, and with it the
    prefix-sum difference, changes only when an axle enters or leaves: it is moved only at the
    steps where the next axle's position ``p_in`` or the first axle's ``p_out`` is passed (the
    same comparisons as `advance_window`, so the same steps).

    The modes are uncoupled: within a block of `BLOCK` steps each mode is stepped in turn, its
    state in registers, and added to the block's sums in the order of the modes (the sums of a
    mode-by-mode loop at each step, bit for bit); a mode of weight 0 (not counted) adds nothing
    and is skipped. Without stored histories the memory is one block, whatever n_steps.
    """
    A, B, omega, zeta = arrays.A, arrays.B, arrays.omega, arrays.zeta
    inv_mass, w_out = arrays.inv_mass, arrays.w_out
    pos, pre_re, pre_im, L = tab.positions, tab.re, tab.im, tab.length
    nm = omega.size
    # np.empty only (each other allocator is one more compile on a cold start)
    q, qd, p_old = np.empty(nm), np.empty(nm), np.empty(nm)
    zr, zi, rr, ri = np.empty(nm), np.empty(nm), np.empty(nm), np.empty(nm)
    first, last = np.empty(nm, dtype=np.int64), np.empty(nm, dtype=np.int64)
    for j in range(nm):                             # at rest, no axle on the span
        q[j], qd[j], p_old[j], first[j], last[j] = 0.0, 0.0, 0.0, 0, -1
    start_phases(v, dt, L, zr, zi, rr, ri)
    store = disp_out.size == n_steps
    keep_d = store or disp_out.size == 1             # the displacement is summed
    if store:
        dbuf, abuf = disp_out, acc_out
        dbuf[0] = 0.0
        abuf[0] = 0.0
    else:                                            # without it, dbuf is never read
        dbuf, abuf = np.empty(BLOCK if keep_d else 0), np.empty(BLOCK)
    peak_a = 0.0
    peak_d = 0.0
    for b0 in range(1, n_steps, BLOCK):
        b1 = min(b0 + BLOCK, n_steps)
        off = 0 if store else b0                    # index of step i in the buffers: i - off
        for i in range(b0 - off, b1 - off):
            abuf[i] = 0.0
            if keep_d:
                dbuf[i] = 0.0
        for j in range(nm):
            w = w_out[j]
            if w == 0.0:
                continue
            a00, a01, a10, a11 = A[j, 0, 0], A[j, 0, 1], A[j, 1, 0], A[j, 1, 1]
            b00, b01, b10, b11 = B[j, 0, 0], B[j, 0, 1], B[j, 1, 0], B[j, 1, 1]
            c1 = 2.0 * zeta[j] * omega[j]
            c2 = omega[j] * omega[j]
            cr, ci = rr[j], ri[j]
            pr, pi, qj, qdj, pj = zr[j], zi[j], q[j], qd[j], p_old[j]
            f, la = first[j], last[j]
            p_in, p_out, sr, si = window_sums(pos, pre_re, pre_im, j, f, la)
            for i in range(b0, b1):
                s = v * dt * i
                if p_in <= s or p_out < s - L:                  # an axle enters or leaves
                    f, la = advance_window(pos, s, L, f, la)
                    p_in, p_out, sr, si = window_sums(pos, pre_re, pre_im, j, f, la)
                pr, pi = next_phase(i, j, s, L, pr, pi, cr, ci)
                p_new = (pi * sr + pr * si) * inv_mass            # Q_j/M_j, Eq. (10h)
                q0 = qj
                qj = a00 * q0 + a01 * qdj + b00 * pj + b01 * p_new
                qdj = a10 * q0 + a11 * qdj + b10 * pj + b11 * p_new
                pj = p_new
                if keep_d:
                    dbuf[i - off] += w * qj
                abuf[i - off] += w * (p_new - c1 * qdj - c2 * qj)
            zr[j], zi[j], q[j], qd[j], p_old[j] = pr, pi, qj, qdj, pj
            first[j], last[j] = f, la
        for i in range(b0 - off, b1 - off):
            if abs(abuf[i]) > peak_a:
                peak_a = abs(abuf[i])
            if keep_d and abs(dbuf[i]) > peak_d:
                peak_d = abs(dbuf[i])
    return peak_a, peak_d


@jit
def envelope_exact(arrays, tab, speeds, dt, tail, peaks):
    """Peaks of `bare_exact` for each speed [m/s] (serial; callers split speeds on threads):
    ``peaks`` (1 or 2, n_speeds) gets the peak |acc| [m/s²] at ``speeds[k]`` in ``peaks[0, k]``
    and, if it has a second row, the peak |disp| [m] in ``peaks[1, k]``."""
    empty = np.empty(0)
    with_d = peaks.shape[0] > 1
    disp = np.empty(1 if with_d else 0)    # size 1: keep the displacement's peak
    for k in range(speeds.size):
        v = speeds[k]
        n_steps = step_count(tab.positions[-1], tab.length, v, dt, tail)
        pa, pd = bare_exact(arrays, tab, v, dt, n_steps, disp, empty)
        peaks[0, k] = pa
        if with_d:
            peaks[1, k] = pd


@jit
def lu_solve_inplace(Aw, b):
    """Solve Aw x = b by Gaussian elimination with partial pivoting; Aw and b are overwritten."""
    n = b.size
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(Aw[r, c]) > abs(Aw[p, c]):
                p = r
        if p != c:
            for k in range(n):
                t = Aw[c, k]
                Aw[c, k] = Aw[p, k]
                Aw[p, k] = t
            t = b[c]
            b[c] = b[p]
            b[p] = t
        for r in range(c + 1, n):
            f = Aw[r, c] / Aw[c, c]
            if f != 0.0:
                for k in range(c, n):
                    Aw[r, k] -= f * Aw[c, k]
                b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, n):
            s -= Aw[c, k] * b[k]
        b[c] = s / Aw[c, c]


@jit(_nrt=False)
def step_loads(i, v, dt, tab, window, phases, Q):
    """Q_j of Eq. (10h) at step i (front at s = v dt i [m]) for the deck modes j = 1..Q.size.

    ``window`` (int64, 2): the run [first, last] of axles on the span, moved to s; ``phases``
    (4, n): the rows zr, zi, rr, ri of `start_phases`, advanced by `next_phase`.
    ``tab``: the `vedlib.moving_loads.LoadTable`."""
    s = v * dt * i
    L = tab.length
    first, last = advance_window(tab.positions, s, L, window[0], window[1])
    window[0] = first
    window[1] = last
    for j in range(Q.size):
        zr, zi = next_phase(i, j, s, L, phases[0, j], phases[1, j], phases[2, j], phases[3, j])
        phases[0, j] = zr
        phases[1, j] = zi
        Q[j] = (zi * (tab.re[j, last + 1] - tab.re[j, first])
                + zr * (tab.im[j, last + 1] - tab.im[j, first]))


@jit
def load_state(v, dt, L, n):
    """(``phases``, ``window``) of `step_loads` at step 0 for n deck modes: phases e^{ijπs/L} at
    s = 0 with their rotation per step, and the empty run of axles on the span."""
    phases = np.empty((4, n))
    start_phases(v, dt, L, phases[0], phases[1], phases[2], phases[3])
    window = np.zeros(2, dtype=np.int64)
    window[1] = -1
    return phases, window


@jit
def newmark_rhs(M, C, state, a0, a1, Q, rhs):
    """rhs = Q + M (a0 u + 2 a1 v + a) + C (a1 u + v), Newmark's right side for the ``state``
    (u, v, a); Q on the first dofs."""
    u, vel, acc = state
    n = M.shape[0]
    nq = Q.size
    for r in range(n):
        x = 0.0
        for c in range(n):
            x += M[r, c] * (a0 * u[c] + 2.0 * a1 * vel[c] + acc[c]) + C[r, c] * (a1 * u[c] + vel[c])
        rhs[r] = x + (Q[r] if r < nq else 0.0)


@jit
def newmark_advance(unew, u, vel, acc, a0, a1, w_out):
    """Accept ξ_N = unew: ξ̇, ξ̈ by Newmark (γ = 1/2, β = 1/4); return (w_out·ξ, w_out·ξ̈)."""
    d = 0.0
    a = 0.0
    for r in range(u.size):
        du = unew[r] - u[r]
        an = a0 * du - 2.0 * a1 * vel[r] - acc[r]
        vel[r] = a1 * du - vel[r]
        acc[r] = an
        u[r] = unew[r]
        d += w_out[r] * u[r]
        a += w_out[r] * acc[r]
    return d, a


@jit
def newmark_linear(system, tab, v, dt, n_steps, disp_out, acc_out):
    """Newmark average acceleration for M ξ̈ + C ξ̇ + K ξ = Q(t), Q on the first deck modes.

    ``system``: the `LinearSystem` (M, C, K, w_out). The deck modes are the first
    ``tab.re.shape[0]`` unknowns. Returns (peak |acc|, peak |disp|) of w_out·ξ and fills the
    output arrays when they have length n_steps. ``tab``: the `vedlib.moving_loads.LoadTable`
    of the train on the span.
    """
    M, C, K, w_out = system.M, system.C, system.K, system.w_out
    n = M.shape[0]
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    Keff = K + a1 * C + a0 * M
    Kinv = np.linalg.inv(Keff)
    u = np.zeros(n)
    vel = np.zeros(n)
    acc = np.zeros(n)
    Q = np.zeros(tab.re.shape[0])
    rhs = np.zeros(n)
    tmp = np.zeros(n)
    phases, window = load_state(v, dt, tab.length, Q.size)
    store = disp_out.size == n_steps
    peak_a = 0.0
    peak_d = 0.0
    if store:
        disp_out[0] = 0.0
        acc_out[0] = 0.0
    for i in range(1, n_steps):
        step_loads(i, v, dt, tab, window, phases, Q)
        newmark_rhs(M, C, (u, vel, acc), a0, a1, Q, rhs)
        for r in range(n):
            s_ = 0.0
            for c in range(n):
                s_ += Kinv[r, c] * rhs[c]
            tmp[r] = s_
        d, a = newmark_advance(tmp, u, vel, acc, a0, a1, w_out)
        if store:
            disp_out[i] = d
            acc_out[i] = a
        if abs(a) > peak_a:
            peak_a = abs(a)
        if abs(d) > peak_d:
            peak_d = abs(d)
    return peak_a, peak_d
