"""The design chain of Sections 6.1-6.3 checked end to end (`chain_check`): over the same speeds,
the bare deck, its 1-DOF equivalent with the damping the 2-DOF design gives, the retrofitted deck
with Kelvin dampers, with the fractional dampers, and the bare deck retuned to the coupled mode.
Re-exported by `vedlib.design`."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import _checks, rules as rules_mod, twodof, ved
from .beams import Beam
from .constants import N_AUX_MODES, N_DECK_MODES
from .coupled import assemble, kelvin_matrices
from .dynamics import envelope
from .retrofit import Retrofit

__all__ = ["chain_check", "ChainCheck"]


@dataclass(frozen=True)
class ChainCheck:
    """The envelopes of the design chain over the same speeds (`chain_check`).

    Attributes
    ----------
    speeds : ndarray, (n,)
        Train speeds [m/s].
    bare : ndarray, (n,)
        Peak midspan acceleration of the bare deck [m/s²].
    one_dof : ndarray, (n,)
        The bare deck with the damping ratio ``effective_damping``: the 1-DOF equivalent of the
        2-DOF design (Section 6.1) [m/s²].
    kelvin : ndarray, (n,)
        The retrofitted deck with linear Kelvin dampers (``kelvin_constants``) [m/s²].
    fractional : ndarray, (n,)
        The retrofitted deck with the fractional dampers at ``temperature`` [m/s²].
    coupled_one_dof : ndarray, (n,)
        The bare deck retuned to the coupled mode: its first frequency ``coupled_frequency`` (EI
        scaled, mass kept) and damping ratio ``coupled_damping`` [m/s²].
    temperature : float
        Damper temperature [°C].
    kelvin_constants : tuple
        (G_E [Pa], η [-]) of the Kelvin dampers and of the 2-DOF model.
    effective_damping : float
        ζ_1-DOF [-] of ``one_dof``.
    two_dof_damping : float
        ζ_1-DOF [-] of this retrofit in the 2-DOF model (Eq. 23, with μ, φ and ζ_D of Eqs 13-16
        from the retrofit's beam and dampers and the Kelvin constants): the 1-DOF with the same
        resonant amplification A_B^R (Eq. 19), a displacement divided by the bare deck's static
        deflection.
    two_dof_acceleration_damping : float
        The same formula applied to the resonant acceleration a_B^R (Eq. 21) [-]: the damping of
        the 1-DOF with the same resonant acceleration (a 1-DOF's peaks of A and a are both
        1/(2ζ√(1-ζ²))). The dampers stiffen the deck, which lowers A_B^R but not a_B^R, so this
        value is lower than ``two_dof_damping`` by about (ω_1-DOF/ω_B)².
    two_dof_frequency : float
        ω_1-DOF/2π [Hz] of Eq. (23), the frequency of the equivalent 1-DOF.
    deck_frequency : float
        The bare deck's f_1 [Hz].
    coupled_frequency : float
        Natural frequency |λ|/2π [Hz] of the deck-dominated complex mode of the Kelvin system.
    coupled_damping : float
        Its damping ratio -Re λ/|λ| [-].
    coach_length : float
        The train's most frequent distance between two axles (to 1 mm) [m]: the coach length D
        of an articulated train such as HSLM-A; resonance k of a frequency f sits at v = f D/k.
    bogie_spacing : float
        The train's most frequent distance between consecutive axles (to 1 mm) [m]: the axle
        spacing d of the bogies of HSLM-A.
    extrapolated : bool
        True if ``temperature`` is outside the temperature range of the dampers' material
        (`vedlib.ved.Material.temperature_range`): the fractional envelope (and the default
        Kelvin fit) extrapolate Eq. (3).
    rules : str
        The name of the rules of the check (`vedlib.rules`; "paper" by default).
    """

    speeds: np.ndarray
    bare: np.ndarray
    one_dof: np.ndarray
    kelvin: np.ndarray
    fractional: np.ndarray
    coupled_one_dof: np.ndarray
    temperature: float
    kelvin_constants: tuple
    effective_damping: float
    two_dof_damping: float
    two_dof_acceleration_damping: float
    two_dof_frequency: float
    deck_frequency: float
    coupled_frequency: float
    coupled_damping: float
    coach_length: float
    bogie_spacing: float
    extrapolated: bool = False
    rules: str = "paper"

    def resonance_order(self, name: str) -> np.ndarray:
        """f D / v [-] at each speed: the resonance order k of the envelope ``name`` (an integer
        at v = f D / k), with f = ``deck_frequency`` for "bare" and "one_dof" and
        ``coupled_frequency`` for "kelvin", "fractional" and "coupled_one_dof"."""
        f = self.deck_frequency if self._envelope(name) in ("bare", "one_dof") else self.coupled_frequency
        return f * self.coach_length / self.speeds

    def peak(self, name: str, order: int | None = None):
        """(peak [m/s²], speed [m/s]) of the envelope ``name`` ("bare", "one_dof", "kelvin",
        "fractional" or "coupled_one_dof"); with ``order`` = k, over the speeds whose
        resonance order (`resonance_order`) is within 1/2 of k only."""
        e = getattr(self, self._envelope(name))
        if order is None:
            keep = np.ones(e.size, bool)
        else:
            k = _checks.count("order", order)
            keep = np.abs(self.resonance_order(name) - k) < 0.5
            if not keep.any():
                raise ValueError(f"order must be a resonance order within the speeds (f D / v in "
                                 f"[{self.resonance_order(name).min():.2f}, "
                                 f"{self.resonance_order(name).max():.2f}]), got {order!r}")
        i = int(np.flatnonzero(keep)[np.argmax(e[keep])])
        return float(e[i]), float(self.speeds[i])

    @staticmethod
    def _envelope(name):
        if name not in ("bare", "one_dof", "kelvin", "fractional", "coupled_one_dof"):
            raise ValueError(f"name must be 'bare', 'one_dof', 'kelvin', 'fractional' or "
                             f"'coupled_one_dof', got {name!r}")
        return name


def chain_check(deck: Beam, train, speeds, retrofit, temperature: float = 20.0, kelvin=None,
                effective_damping: float | None = None, **options) -> ChainCheck:
    """The design chain of Sections 6.1-6.3 checked end to end, speed by speed.

    Over the same ``speeds`` [m/s]: (a) the 1-DOF target, the bare deck with the effective damping
    ζ_1-DOF that the 2-DOF design supplies (Section 6.1, Eq. 23); (b) the retrofitted deck with
    Kelvin dampers (the damper model of the 2-DOF design, in the time domain, Eq. 9 with Eq. 11
    per damper); (c) the retrofitted deck with the fractional dampers (Eqs 3-9). The bare deck
    and the deck retuned to the Kelvin system's coupled mode are returned alongside.

    Parameters
    ----------
    deck : Beam
    train : vedlib.trains.Train
    speeds : array_like, (n,)
        Speeds [m/s], > 0.
    retrofit : vedlib.retrofit.Retrofit
    temperature : float
        Damper temperature of the fractional model and of the default Kelvin fit [°C].
    kelvin : (float, float), optional
        (G_E [Pa], η [-]); default `vedlib.ved.kelvin_equivalent` of the retrofit's material at
        ``temperature``, the deck's f_1 and γ0 = 0.05 (Fig. 9).
    effective_damping : float, optional
        ζ_1-DOF [-] of the 1-DOF envelope, in [0, 1); default ``two_dof_damping``, this
        retrofit's own value in the 2-DOF model.
    **options
        Passed to `vedlib.dynamics.envelope` for both retrofitted envelopes (``n_modes``,
        ``n_aux_modes``, ``dt``, ``workers``, ...); ``n_modes`` and ``n_aux_modes`` also set the
        modes of the coupled eigen-analysis. ``rules`` (`vedlib.rules`; default the paper's):
        every step takes the deck's damping under them (its ζ plus the interaction damping Δζ:
        the 2-DOF model, the eigen-analysis and ζ_1-DOF, which is then the deck's whole damping)
        and every envelope counts the modes they count.

    Returns
    -------
    ChainCheck
    """
    if not isinstance(retrofit, Retrofit):
        raise ValueError(f"retrofit must be a vedlib.retrofit.Retrofit, got {type(retrofit).__name__}")
    for bad in ("damper_model", "kelvin", "retrofit", "temperature"):
        if bad in options:
            raise ValueError(f"option {bad!r} is set by chain_check itself, got {bad}={options[bad]!r}")
    rules = rules_mod.resolve(options.pop("rules", None))
    # Every step sees the deck's damping under the rules (its zeta plus the interaction damping):
    # the 2-DOF model and the eigen-analysis through `ruled`, the envelopes through rules that
    # count the same modes and add nothing more (zeta is already the deck's whole damping).
    ruled = rules.deck(deck)
    modes_only = rules_mod.Rules.of(rules, interaction_damping=False)
    T = _checks.finite("temperature", temperature, "degC")
    s = np.atleast_1d(np.asarray(speeds, dtype=float))
    if kelvin is None:
        ke = ved.kelvin_equivalent(retrofit.material, T, deck.frequency(1), 0.05)
        kelvin = (ke.storage_modulus, ke.loss_factor)
    if np.ndim(kelvin) != 1 or len(kelvin) != 2:
        raise ValueError(f"kelvin must be a pair (G_E [Pa], eta [-]), got {kelvin!r}")
    G_E = _checks.positive("kelvin G_E", kelvin[0], "Pa")
    eta = _checks.positive("kelvin eta", kelvin[1], "-")
    retrofit.check_deck(deck)
    # 2-DOF model of the retrofit (Eqs 11, 13-16) and its effective damping (Eq. 23)
    wB = deck.omega(1)
    model = twodof.TwoDof.of(ruled, retrofit, (G_E, eta))
    res_A = model.resonance("amplification")                                          # Eq. (19)
    res_a = model.resonance("acceleration")                                           # Eq. (21)
    zeta_2dof = float(twodof.effective_damping(res_A.value))                          # Eq. (23)
    zeta_2dof_a = float(twodof.effective_damping(res_a.value))
    f_2dof = float(twodof.equivalent_frequency(res_A.value, res_A.Omega, wB)) / (2.0 * np.pi)
    z1 = zeta_2dof if effective_damping is None else _checks.ratio("effective_damping",
                                                                   effective_damping)
    # complex modes of the Kelvin system: the one with the largest deck mode-1 share
    system = assemble(ruled, retrofit, options.get("n_modes") or N_DECK_MODES,
                      options.get("n_aux_modes", N_AUX_MODES))
    C, K = kelvin_matrices(system, retrofit, ruled, (G_E, eta))
    n = system.M.shape[0]
    Minv = np.diag(1.0 / np.diag(system.M))
    lam, vec = np.linalg.eig(np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]]))
    osc = lam.imag > 0
    u = vec[:n, osc]
    share = np.abs(u[0]) ** 2 * system.M[0, 0] / np.sum(np.abs(u) ** 2 * np.diag(system.M)[:, None],
                                                         axis=0)
    lam_c = lam[osc][int(np.argmax(share))]
    f_c = float(abs(lam_c) / (2.0 * np.pi))
    zeta_c = float(-lam_c.real / abs(lam_c))
    # the train's excitation lengths: most frequent distance between any two axles (D) and between
    # consecutive axles (d), to 1 mm
    x = np.asarray(train.axle_positions)
    lengths = []
    for dist in ((x[None, :] - x[:, None])[np.triu_indices(x.size, 1)], np.diff(x)):
        dist = np.round(dist[dist > 0], 3)
        vals, counts = np.unique(dist, return_counts=True)
        lengths.append(float(vals[int(np.argmax(counts))]) if dist.size else float("nan"))
    D, d_b = lengths
    # the envelopes
    bare_opts = {k: options[k] for k in ("dt", "cutoff_frequency", "tail", "workers") if k in options}
    bare = envelope(ruled, train, s, rules=modes_only, **bare_opts)
    one = envelope(dataclasses.replace(ruled, damping_ratio=z1), train, s, rules=modes_only,
                   **bare_opts)
    retuned = dataclasses.replace(ruled, damping_ratio=zeta_c,
                                  flexural_rigidity=deck.flexural_rigidity * (f_c / deck.frequency(1)) ** 2)
    one_c = envelope(retuned, train, s, rules=modes_only,
                     **{k: v for k, v in bare_opts.items() if k != "dt"})
    kel = envelope(ruled, train, s, retrofit=retrofit, temperature=T, rules=modes_only,
                   damper_model="kelvin", kelvin=(G_E, eta), **options)
    frac = envelope(ruled, train, s, retrofit=retrofit, temperature=T, rules=modes_only,
                    **options)
    return ChainCheck(s, bare, one, kel, frac, one_c, T, (G_E, eta), float(z1), zeta_2dof,
                      zeta_2dof_a, f_2dof, float(deck.frequency(1)), f_c, zeta_c, D, d_b,
                      retrofit.material.extrapolated(T), rules.name)
