"""vedlib: retrofit of simply supported railway bridges with viscoelastic dampers (VEDs).

A companion library of the paper "Retrofit of existing railway bridges of short to medium spans
for high-speed traffic using viscoelastic dampers". The library is general (any simply supported
deck, train, section family, damper material and layout); the paper's own studies are apart, in
`vedlib.paper`. Modules, one per concept, in the order data flows through them:

Records
- `vedlib.constants`: the named constants (limit, cut-off, modes, speed grid), plain Python.
- `vedlib.beams`: simply supported Bernoulli–Euler beams (deck, auxiliary beam), modes.
- `vedlib.trains`: axle lists: HSLM-A1..A10 of EN 1991-2 and the real trains of ``data/trains``.
- `vedlib.sections`: auxiliary-beam section families A(h), I(h) (Eq. 24).
- `vedlib.ved`: the fractional-derivative damper material of Tsai and Lee (Eqs 1–8), a package:
  `material` (record, Eq. 3), `weights` (Eq. 5), `history` (the step interface, `stress`),
  `kelvin` (Fig. 9).
- `vedlib.retrofit`: auxiliary beam + material + dampers records, and their TOML schema.

Loads
- `vedlib.moving_loads`: the modal force vector of moving axles (Eq. 10h).

Modal system
- `vedlib.modal`: what both solvers share: run defaults (`modal_setup`), step counts and their
  limit, the checks of trains and speeds, the `Passage` record.
- `vedlib.twodof`: the 2-DOF harmonic analytics of Section 5 (Eqs 11–23).
- `vedlib.tuned_mass`: a tuned mass's record and Den Hartog's tuning (closed forms).

Integrators
- `vedlib.integrate`: exact-recurrence and Newmark kernels of the modal equations.
- `vedlib.corrector`: the predictor–corrector step of Eq. (9) with fractional dampers (kernel).
- `vedlib.bare`: the bare deck assembled once (`BareModel`): passages and envelopes.
- `vedlib.coupled`: the retrofitted system (Eqs 9–10) assembled once, a package: `options`
  (`RunOptions`), `assembly` (M, C, K, R of the two beams, Eqs 10b–f), `records`, `model` (the
  base `RetrofittedModel`) and one module per kind of device (`fractional`, `kelvin`).
- `vedlib.energy`: the energy balance of a recorded retrofitted passage.

Passages and envelopes
- `vedlib.dynamics`: the one front door of every run, bare or retrofitted: passages, envelopes,
  repeated passages over the same dampers and the energy balance (``deck``, ``retrofit=``,
  ``rules=``; a retrofit goes to a `vedlib.coupled` model).
- `vedlib.maxima`: each train's largest peak over a continuous speed interval (`maximum`), found
  by refining the grid's envelope around its local maxima: the `Maximum` record, with its margin
  and verdict against a limit.
- `vedlib.signature`: a train's dynamic signature G(λ) and the estimates DER and LIR of the
  first mode's resonant peak (no time integration; a check of it and a screen).

Design, sweeps
- `vedlib.rules`: the rules of a check (modes counted, interaction damping Δζ, track limit):
  presets ``PAPER`` (the paper's) and ``EN1990``.
- `vedlib.design`: the dimensioning procedure of Section 6 (Figs 8, 10).
- `vedlib.chain`: the design chain of Sections 6.1-6.3 checked end to end (`design.chain_check`).
- `vedlib.sweep`: envelopes over trains × speeds × temperatures × designs, on any executor.
- `vedlib.catalogue`: which short and medium spans exceed the limit and what retrofit saves
  them, a package: `decks` (EN 1991-2 families), `study` (one deck), `store` (xarray/Zarr);
  ``run`` on any executor, a dask cluster included.

The paper's studies
- `vedlib.paper`: the paper's published numbers and speed grid (compared with ours; a few are
  inputs or targets), and `vedlib.paper.reconstruct`: the paper's unknown inputs (the auxiliary
  section as a function of h, the damper layer) calibrated to its published numbers, a package:
  `unknowns`, `admissible`, `fitting`, `limit_cases`, `calibrations` (``python -m
  vedlib.paper.reconstruct`` runs the fit).

Book, command line
- `vedlib.drawings`: schematic figures drawn from the records the computations use.
- `vedlib.interactive`: sliders that work in static pages (precomputed frames).
- `vedlib.cli`: the ``vedlib`` command, a package: `parsing` and one module a command
  (`envelope`, `twodof`, `design`, `trains`, `catalogue`).

The benchmarks and their baseline kernels are apart from the library, in ``benchmarks/``
(``python -m vedlib_benchmarks``).

All quantities in SI units: m, s, N, Pa, kg/m; temperatures in °C; speeds in m/s.
"""
from importlib import import_module as _import_module

_MODULES = ("constants", "beams", "trains", "sections", "ved", "retrofit", "paper", "moving_loads",
            "modal", "twodof", "tuned_mass", "integrate", "corrector", "coupled", "energy",
            "dynamics", "maxima", "signature", "rules", "design", "chain", "sweep", "catalogue",
            "drawings", "interactive")
__all__ = ["__version__", *_MODULES]


def _find_version() -> str:
    """The version of the installed distribution (the one number of ``pyproject.toml``)."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("vedlib")
    except PackageNotFoundError:      # a source tree on sys.path, never installed
        import tomllib
        from pathlib import Path
        pyproject = Path(__file__).resolve().parent.parent / "pyproject.toml"
        try:
            with open(pyproject, "rb") as fh:
                return str(tomllib.load(fh)["project"]["version"])
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "unknown"


def __getattr__(name: str):
    if name == "__version__":           # on first use: importlib.metadata costs 20 ms
        globals()[name] = _find_version()
        return globals()[name]
    # The modules load on first use (`vedlib.beams`, `from vedlib import beams`): numba and scipy
    # are imported only by what needs them, so that `import vedlib` and `vedlib --help` are quick.
    if name in _MODULES:
        module = _import_module(f"vedlib.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module 'vedlib' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_MODULES))
