"""Closed-form and slow reference solutions used as test oracles."""
import math

import numpy as np


def fryba_single_force(beam, P, v, t, n_modes=1, zeta=None):
    """Midspan displacement and acceleration under one force P [N] moving at v [m/s] (Frýba).

    Mode n obeys q̈ + 2ζω q̇ + ω² q = (2P/(mL)) sin(nπvt/L) while the force is on the span
    (0 ≤ t ≤ L/v), then vibrates freely. Closed form: the harmonic particular solution plus the
    damped homogeneous one that makes the start at rest, then the free damped vibration from the
    state at exit. Midspan response Σ_n q_n sin(nπ/2).
    """
    L, m = beam.length, beam.mass_per_length
    z = beam.damping_ratio if zeta is None else zeta
    t = np.asarray(t, dtype=float)
    t1 = L / v
    disp = np.zeros_like(t)
    acc = np.zeros_like(t)
    for n in range(1, n_modes + 1):
        w = beam.omega(n)
        wd = w * math.sqrt(1 - z * z)
        Om = n * math.pi * v / L
        a = 2 * P / (m * L)
        H = a / (w * w - Om * Om + 2j * z * w * Om)

        def part(tt):
            e = np.exp(1j * Om * tt)
            return (H * e).imag, (1j * Om * H * e).imag

        def free(tt, q0, v0):
            C1 = q0
            C2 = (v0 + z * w * C1) / wd
            ex = np.exp(-z * w * tt)
            q = ex * (C1 * np.cos(wd * tt) + C2 * np.sin(wd * tt))
            qd = ex * (-z * w * (C1 * np.cos(wd * tt) + C2 * np.sin(wd * tt))
                       + wd * (-C1 * np.sin(wd * tt) + C2 * np.cos(wd * tt)))
            return q, qd

        qp0, vp0 = part(0.0)
        on = t <= t1
        qp, vp = part(t[on])
        qh, vh = free(t[on], -qp0, -vp0)
        q = np.empty_like(t)
        qd = np.empty_like(t)
        q[on] = qp + qh
        qd[on] = vp + vh
        f = np.zeros_like(t)
        f[on] = a * np.sin(Om * t[on])
        qp1, vp1 = part(t1)
        qh1, vh1 = free(t1, -qp0, -vp0)
        qf, vf = free(t[~on] - t1, qp1 + qh1, vp1 + vh1)
        q[~on] = qf
        qd[~on] = vf
        qdd = f - 2 * z * w * qd - w * w * q
        s = math.sin(n * math.pi / 2)
        disp += s * q
        acc += s * qdd
    return disp, acc


def static_midspan_deflection(beam, axle_positions, axle_loads, front):
    """Static midspan deflection [m] of a simply supported Bernoulli–Euler beam under axles.

    The first axle is at ``front`` [m] from the left support (array, one value per instant), axle
    k at ``front - axle_positions[k]``; axles off the span carry nothing. A point load P at
    distance b from the nearer support deflects the midspan by P b (3L² − 4b²) / (48 EI)
    (b ≤ L/2; Maxwell's reciprocity on the midspan-load elastic line); the axles superpose.
    """
    L, EI = beam.length, beam.flexural_rigidity
    front = np.atleast_1d(np.asarray(front, dtype=float))
    out = np.zeros_like(front)
    for p, P in zip(np.asarray(axle_positions, float), np.asarray(axle_loads, float)):
        a = front - p
        on = (a >= 0.0) & (a <= L)
        b = np.minimum(a[on], L - a[on])
        out[on] += P * b * (3 * L * L - 4 * b * b) / (48.0 * EI)
    return out


def energy_terms(passage, system, retrofit):
    """Energy balance of a recorded retrofitted passage (`vedlib.dynamics.passage(..., record=True)`).

    Returns (work of the axle loads, kinetic energy at the end, strain energy at the end, work of
    the structural dashpots, work absorbed by the dampers) [J]. Each term is summed step by step
    with the trapezoid rule, which is exact for Newmark's average acceleration: the loads' work
    is Σ ½(Q_i + Q_{i+1})·Δξ, the dashpots' Σ v̄ᵀ C v̄ Δt (v̄ the mean velocity of the step); the
    dampers absorb Σ_d S_d h_d (W_d,end − W_d,start), W the energy per unit volume of each damper
    (its own trapezoid ∫τ dγ). With the beams starting at rest the first equals the sum of the
    other four.
    """
    u, v, Q = passage.modal_displacement, passage.modal_velocity, passage.modal_force
    du = np.diff(u, axis=0)
    work = np.sum(0.5 * (Q[1:] + Q[:-1]) * du)
    vbar = 0.5 * (v[1:] + v[:-1])
    damping = np.sum(np.einsum("ij,jk,ik->i", vbar, system.C, vbar)) * passage.dt
    kinetic = 0.5 * v[-1] @ system.M @ v[-1]
    strain = 0.5 * u[-1] @ system.K @ u[-1]
    ved = sum(d.shear_area * d.thickness
              * (passage.damper_energy[-1, i] - passage.damper_energy[0, i])
              for i, d in enumerate(retrofit.dampers))
    return work, kinetic, strain, damping, ved
