"""``vedlib catalogue``: which decks of a family exceed the limit, which a retrofit saves, and how
large it must be (`vedlib.catalogue`), stored in a Zarr store, on threads or a dask cluster."""
from __future__ import annotations

import time
from pathlib import Path

from ..constants import SIGNATURE_METHODS
from .parsing import (KMH, LIMIT_HELP, UsageError, add_command, add_refine, add_rules, finite_float, number,
                      parse_range, positive_int, rules_line, rules_of)

__all__ = ["add_parser", "run", "parse_spans", "parse_masses"]


def parse_spans(text: str, name: str = "--spans") -> list:
    """Spans [m] from ``START:STOP:STEP`` (STOP included) or a comma list ``L1,L2,...``."""
    return parse_range(text, name, "m", "spans", 10000)


def parse_masses(text: str, name: str = "--masses") -> list:
    """Masses per length [kg/m] from a comma list."""
    parts = [p for p in text.split(",") if p.strip()]
    if not parts:
        raise UsageError(f"{name} must be a comma list of masses per length [kg/m], got {text!r}")
    return [number(name, p) for p in parts]


def add_parser(sub) -> None:
    """The ``catalogue`` subcommand on the subparsers ``sub``."""
    p = add_command(sub, "catalogue", "which decks of a family need a retrofit, and how large",
                    "The catalogue of simply supported decks over span, first frequency (across "
                    "the band of EN 1991-2 Fig. 6.10) and mass per length: the bare peak per "
                    "train (HSLM-A1..A10 and the real trains) from 144 km/h to 1.2 x the line "
                    "speed; for the decks over --limit the automated design (auxiliary-beam "
                    "height, damper area) checked with the fractional dampers at 0, 20 and 40 "
                    "degC, or why none was found. Written to a Zarr store deck by deck: a rerun on "
                    "the same store computes only the missing decks; a summary at the end.")
    p.add_argument("--spans", default="5:30:1", metavar="START:STOP:STEP",
                   help="spans [m], STOP included, or a comma list (within 4-100 m)")
    p.add_argument("--frequencies", type=positive_int, default=5, metavar="N",
                   help="first frequencies per span, across the band of EN 1991-2 Fig. 6.10")
    p.add_argument("--masses", default="8000,12000,16000", metavar="M1,M2,...",
                   help="masses per length [kg/m]")
    p.add_argument("--deck-type", dest="deck_type", default="prestressed_concrete",
                   choices=["steel_composite", "prestressed_concrete", "reinforced_concrete"],
                   help="row of EN 1991-2 Table 6.6 for the damping")
    p.add_argument("--line-speed", dest="line_speed", type=finite_float, required=True,
                   metavar="KMH", help="line speed [km/h]; speeds up to 1.2 x this")
    p.add_argument("--speed-step", dest="speed_step", type=finite_float, default=3.6,
                   metavar="KMH", help="step of the speeds [km/h]")
    p.add_argument("--limit", type=finite_float, help=LIMIT_HELP)
    p.add_argument("--out", required=True, metavar="PATH.zarr",
                   help="the Zarr store: created, or resumed if it holds the same catalogue "
                        "(a store of another catalogue is refused, never overwritten)")
    p.add_argument("--screen-only", dest="screen_only", action="store_true",
                   help="only the bare screening, no retrofit study")
    p.add_argument("--screen", choices=SIGNATURE_METHODS,
                   help="clear decks without time integration when the margin x their largest "
                        "LIR or DER estimate (vedlib.signature) is within the limit; the margin "
                        "of data/catalogue/screen.toml, fitted on the grids it names; the "
                        "paper's rules only")
    p.add_argument("--screen-margin", dest="screen_margin", type=finite_float, metavar="X",
                   help="the screen's margin (>= 1), replacing the record's")
    p.add_argument("--check-ruled-out", dest="check_ruled_out", action="store_true",
                   help="then, for each deck the 2-DOF estimate rules out (never checked with "
                        "the fractional dampers), check the deepest girder with 1, 2 and 4 x "
                        "its 2-DOF damper area and print the worst peaks "
                        "(vedlib.catalogue.girder_check; with --scheduler, on the cluster); not "
                        "with --screen-only")
    add_refine(p, "every peak checked (bare, the design's candidates, the retrofitted peaks) is")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="address of a dask scheduler (needs vedlib[catalogue]); default threads")
    p.add_argument("--workers", type=positive_int, metavar="N",
                   help="threads (default: the CPUs available); not with --scheduler")
    p.add_argument("--progress", action="store_true", help="progress bar on stderr")
    add_rules(p)
    p.set_defaults(func=run)


def run(args) -> int:
    spans = parse_spans(args.spans)
    masses = parse_masses(args.masses)
    if not args.line_speed > 0:
        raise UsageError(f"--line-speed must be > 0 [km/h], got {args.line_speed!r}")
    if not args.speed_step > 0:
        raise UsageError(f"--speed-step must be > 0 [km/h], got {args.speed_step!r}")
    if args.limit is not None and not args.limit > 0:
        raise UsageError(f"--limit must be > 0 [m/s^2], got {args.limit!r}")
    rules = rules_of(args)
    if args.screen_margin is not None and args.screen is None:
        raise UsageError("--screen-margin needs --screen")
    if args.screen is not None and not rules.is_paper:
        raise UsageError("--screen is fitted under the paper's rules only "
                         "(data/catalogue/screen.toml): not with other --rules")
    if args.screen_margin is not None and not args.screen_margin >= 1:
        raise UsageError(f"--screen-margin must be >= 1, got {args.screen_margin!r}")
    if args.check_ruled_out and args.screen_only:
        raise UsageError("--check-ruled-out checks decks of the retrofit study: not with "
                         "--screen-only")
    if args.scheduler and args.workers:
        raise UsageError("--workers sizes the thread pool: give --workers or --scheduler, not both")
    out = Path(args.out)
    if out.suffix != ".zarr":
        raise UsageError(f"--out must name a .zarr store, got {args.out!r}")
    if not out.parent.is_dir():
        raise UsageError(f"--out: the folder {str(out.parent)!r} of {args.out!r} does not exist")

    from .. import catalogue

    grid = catalogue.Grid(spans=tuple(spans), frequencies=args.frequencies, masses=tuple(masses),
                          deck_type=args.deck_type)
    study = catalogue.Study(line_speed=args.line_speed * KMH, speed_step=args.speed_step * KMH,
                            limit=args.limit, screen_only=args.screen_only, rules=rules,
                            screen=args.screen, screen_margin=args.screen_margin,
                            refine=args.refine)
    print(f"catalogue of {len(grid)} decks: spans {spans[0]:g}-{spans[-1]:g} m ({len(spans)}), "
          f"{args.frequencies} frequencies per span, masses {', '.join(f'{m:g}' for m in masses)} "
          f"kg/m; {len(study.trains)} trains, {study.speeds.size} speeds up to "
          f"{study.speeds[-1] / KMH:.1f} km/h; "
          f"{'screening only' if args.screen_only else 'retrofit study at 0, 20, 40 degC'}")
    print(rules_line(rules, study.limit))
    if study.screen is not None:
        print(f"screen: {study.screen.upper()} estimates x {study.screen_margin:g} "
              f"(data/catalogue/screen.toml); cleared decks are not integrated")
    t0 = time.perf_counter()
    if args.scheduler:
        try:
            import distributed
        except ImportError:
            raise UsageError("--scheduler needs dask.distributed: pip install \"vedlib[catalogue]\"") from None
        with distributed.Client(args.scheduler) as client:
            ex = client.get_executor(pure=False)
            ds = catalogue.run(grid, study, store=out, progress=args.progress, executor=ex)
            print(catalogue.summary(ds))
            if args.check_ruled_out:                      # on the cluster too, a task a deck
                _check_ruled_out(catalogue, grid, study, ds, ex, 1)
    else:
        ds = catalogue.run(grid, study, store=out, progress=args.progress, workers=args.workers)
        print(catalogue.summary(ds))
        if args.check_ruled_out:
            from .._parallel import default_workers
            _check_ruled_out(catalogue, grid, study, ds, None, args.workers or default_workers())
    print(f"stored in {out} ({time.perf_counter() - t0:.1f} s); open it with "
          f"vedlib.catalogue.open({str(out)!r}) or xarray.open_zarr")
    return 0


#: Damper areas of --check-ruled-out, as multiples of the 2-DOF area of the deepest girder.
CHECK_FACTORS = (1.0, 2.0, 4.0)


def _check_ruled_out(catalogue, grid, study, ds, executor, workers) -> None:
    """The table of `vedlib.catalogue.girder_check` for the decks the 2-DOF estimate ruled out:
    one task a deck on ``executor`` (its envelopes on one thread), or here with the envelopes on
    ``workers`` threads."""
    idx = catalogue.ruled_out(ds)
    if not idx:
        print("no deck was ruled out by the 2-DOF estimate: nothing to check")
        return
    decks = grid.decks()
    print(f"the deepest girder on the {len(idx)} decks the 2-DOF estimate ruled out: worst peak "
          f"[m/s^2] with k x its 2-DOF damper area; ok: every train within {study.limit:g}; "
          f"(n): the n-th train checked (largest bare peak first) exceeds it")
    print(f"{'deck':<40} {'zeta_D':>7} {'S [m^2]':>8}  "
          + "  ".join(f"{k:g} x S".rjust(10) for k in CHECK_FACTORS))
    if executor is not None:
        futures = [executor.submit(catalogue.girder_check, decks[i], study, area_factors=CHECK_FACTORS,
                                   workers=workers) for i in idx]
        checks = [f.result() for f in futures]
    else:
        checks = [catalogue.girder_check(decks[i], study, area_factors=CHECK_FACTORS, workers=workers)
                  for i in idx]
    for i, c in zip(idx, checks):
        cells = [f"{p:6.2f} " + ("ok " if ok else f"({n})").ljust(3)
                 for p, ok, n in zip(c.peak, c.saved, c.trains_checked)]
        print(f"{decks[i].name:<40} {c.zeta_D:7.4f} {c.shear_area:8.4f}  "
              + "  ".join(x.rjust(10) for x in cells))
