"""The library's named constants, in plain Python (no numpy, no numba), so that the command line
reads them without importing the solvers. Each module that uses one re-exports it under the same
name (`vedlib.design.LIMIT_BALLASTED`, `vedlib.coupled.N_DECK_MODES`, ...)."""

__all__ = ["LIMIT_BALLASTED", "CUTOFF_FREQUENCY", "N_DECK_MODES", "N_AUX_MODES", "SPEED_GRID_KMH",
           "TWODOF_ZETA_B", "TWODOF_ZETA_b", "TWODOF_ETA", "RULES_PRESETS", "TRACKS", "MODES_RULES",
           "SIGNATURE_METHODS"]

#: Limit of the peak deck acceleration on ballasted track [m/s²] (the paper's Sections 1 and 6,
#: its ref. [5]; EN 1990 Annex A2, A2.4.4.2.1, as secondary sources quote it): the default of
#: every check against a limit.
LIMIT_BALLASTED = 3.5

#: Modes counted in the bare deck's response: those under this frequency [Hz] (the paper's
#: reading of the European standards, Section 6; chapter 6 compares max(30 Hz, 1.5 f1, f3)).
CUTOFF_FREQUENCY = 30.0

#: Modes of the paper's retrofitted model (Section 6.3): 4 of the deck, 2 of the auxiliary beam.
N_DECK_MODES = 4
N_AUX_MODES = 2

#: The speeds of the paper's Figs 7, 11 and 12 as (first, last, step) [km/h]: 144 to 306 km/h in
#: steps of 3.6 km/h (40 to 85 m/s in 1 m/s steps, 46 speeds).
SPEED_GRID_KMH = (144.0, 306.0, 3.6)

#: Defaults of the 2-DOF model of Section 5 (`vedlib.twodof`): the deck's and the auxiliary
#: beam's damping ratios ζ_B = 2 % and ζ_b = 0.5 % and the loss factor η = 1.2 of Figs 5-6.
TWODOF_ZETA_B = 0.02
TWODOF_ZETA_b = 0.005
TWODOF_ETA = 1.2

#: The presets of `vedlib.rules` by name, the tracks with a limit, and the named rules for the
#: modes counted (beside a number of modes), as the command line offers them.
RULES_PRESETS = ("paper", "en1990")
TRACKS = ("ballasted", "direct-fastened")
MODES_RULES = ("30 Hz", "en1990")

#: The estimates of `vedlib.signature` from a train's signature, by name (DER, LIR).
SIGNATURE_METHODS = ("der", "lir")
