"""``vedlib envelope``: peak deck acceleration per speed and train, the limit report, CSV and plot."""
from __future__ import annotations

import csv

from .. import constants
from ..constants import SIGNATURE_METHODS as METHODS
from .parsing import (KMH, LIMIT_HELP, UsageError, add_bridge_train_speeds, add_command,
                      add_refine, add_rules, add_temperatures, check_output, check_run, finite_float,
                      load_trains, need_matplotlib, png_axes, positive_int, rules_line)

__all__ = ["add_parser", "run"]


def add_parser(sub) -> None:
    """The ``envelope`` subcommand on the subparsers ``sub``."""
    p = add_command(sub, "envelope", "peak deck acceleration [m/s^2] per speed and train",
                    "Peak midspan acceleration [m/s^2] of the deck for each speed [km/h] and "
                    "train (and damper temperature with --retrofit); prints the rules applied, a "
                    "table, the maximum of each column and its speed, the peak midspan "
                    "displacement, and whether and where each column exceeds --limit.")
    add_bridge_train_speeds(p)
    p.add_argument("--retrofit", metavar="NAME|PATH.toml",
                   help="retrofit of data/retrofits (e.g. vinival-h107) or a TOML file; "
                        "default: the bare deck")
    add_temperatures(p, ", with --retrofit (default 20)")
    p.add_argument("--limit", type=finite_float,
                   help=LIMIT_HELP + "; the report says for each column whether and at which "
                        "speeds it is exceeded, drawn on --plot (the exit status stays 0)")
    p.add_argument("--modes", type=positive_int, metavar="N",
                   help=f"deck modes integrated (default: the modes under "
                        f"{constants.CUTOFF_FREQUENCY:g} Hz for the bare deck; "
                        f"{constants.N_DECK_MODES} with --retrofit, beside "
                        f"{constants.N_AUX_MODES} modes of the auxiliary "
                        f"beam, as in the paper)")
    p.add_argument("--csv", metavar="PATH",
                   help="write the table to a CSV file: '#' lines naming the bridge and the "
                        "rules, then a header with units; a peak acceleration [m/s^2] and a peak "
                        "midspan displacement [m] column per train (and temperature)")
    p.add_argument("--plot", metavar="PATH.png",
                   help="write a PNG plot of the envelopes: computed points marked, the limit "
                        "drawn, y axis from 0 (needs matplotlib: vedlib[plot])")
    p.add_argument("--method", choices=("integration",) + METHODS, default="integration",
                   help="integration: the time integration of the modes counted; der or lir: "
                        "the DER or LIR estimate of the first mode's peaks from the train's "
                        "signature (vedlib.signature; bare deck only, no time integration), "
                        "in the same table and CSV columns")
    add_refine(p, "the max, displacement and limit lines give (the table keeps the grid)")
    p.add_argument("--workers", type=positive_int, metavar="N",
                   help="threads (default: the CPUs available)")
    p.add_argument("--progress", action="store_true", help="progress bar on stderr")
    add_rules(p)
    p.set_defaults(func=run)


def run(args) -> int:
    speeds_kmh, limit, rules = check_run(args)
    if args.csv:
        check_output("--csv", args.csv)
    if args.plot:
        check_output("--plot", args.plot)
        need_matplotlib("--plot")
    if args.temperatures and args.retrofit is None:
        raise UsageError("--temperatures needs --retrofit (it is the dampers' temperature)")
    estimated = args.method != "integration"
    if estimated:
        for option, given in (("--retrofit", args.retrofit), ("--modes", args.modes),
                              ("--counted-modes", args.counted_modes)):
            if given is not None:
                raise UsageError(f"--method {args.method} estimates the first mode of the bare "
                                 f"deck: {option} applies to --method integration only")
        if args.refine:
            raise UsageError(f"--refine refines the time integration's maxima: it applies to "
                             f"--method integration only, not --method {args.method}")

    import numpy as np

    from .. import beams, retrofit as retrofit_mod, sweep

    deck = beams.load(args.bridge)
    trains = load_trains(args.train)
    rf = None
    if args.retrofit is not None:
        rf = retrofit_mod.load(args.retrofit)
        rf.check_deck(deck)
        temperatures = args.temperatures or [20.0]
    else:
        temperatures = [None]
    speeds = speeds_kmh * KMH

    if estimated:
        from .. import signature
        labels = [tr.name for tr in trains]
        peaks = [signature.estimate(rules.deck(deck), tr, speeds, method=args.method)
                 for tr in trains]
    else:
        cases = [sweep.Case(deck, tr, tuple(speeds), rf, 20.0 if T is None else T,
                            tr.name if rf is None else f"{tr.name} T={T:g}C", args.modes, rules)
                 for tr in trains for T in temperatures]
        labels = [c.label for c in cases]
        peaks = sweep.run_peaks(cases, progress=args.progress, workers=args.workers)
    columns = [(lab, np.asarray(p.acceleration, dtype=float)) for lab, p in zip(labels, peaks)]
    displacements = [np.asarray(p.displacement, dtype=float) for p in peaks]
    refined = None
    if args.refine:
        from .. import maxima
        refined = [maxima.maximum(c.deck, c.train, speeds, retrofit=c.retrofit,
                                  temperature=c.temperature, grid=p, n_modes=c.n_modes,
                                  rules=c.rules, workers=args.workers)
                   for c, p in zip(cases, peaks)]

    title = f"bridge {deck.name or args.bridge}: L = {deck.length:g} m, f1 = {deck.frequency(1):.3f} Hz"
    title += f", retrofit {rf.name or args.retrofit}" if rf is not None else ", bare deck"
    ruled = rules_line(rules, limit)
    applied = rules.on_deck(deck)
    if estimated:
        applied += (f"\n  method: {args.method.upper()} estimate of mode 1 from each train's "
                    f"signature (vedlib.signature, CALDINTAV 3.0's formulas)\n  no time "
                    f"integration: the rules' modes counted do not apply, their damping does")
    print(title)
    print(ruled)
    print(f"  {applied}")
    print("peak midspan acceleration [m/s^2]")
    width = max(14, *(len(lab) + 2 for lab, _ in columns))
    print(f"{'speed [km/h]':>12}" + "".join(f"{lab:>{width}}" for lab, _ in columns))
    for i, v in enumerate(speeds_kmh):
        print(f"{v:12.1f}" + "".join(f"{p[i]:{width}.4f}" for _, p in columns))
    for j, ((lab, p), d) in enumerate(zip(columns, displacements)):
        i, k = int(np.argmax(p)), int(np.argmax(d))
        if refined is None:
            print(f"max {lab}: {p[i]:.4f} m/s^2 at {speeds_kmh[i]:.1f} km/h, on the grid's "
                  f"speeds{_edge_note(i, speeds_kmh)}")
            print(f"  peak midspan displacement: {1e3 * d[k]:.3f} mm at {speeds_kmh[k]:.1f} km/h")
            continue
        m = refined[j]
        note = _edge_note(int(np.argmin(np.abs(speeds - m.speed))), speeds_kmh) if m.at_end else ""
        print(f"max {lab}: {m.acceleration:.4f} m/s^2 at {m.speed_kmh:.2f} km/h, maximum over "
              f"{speeds_kmh.min():g}-{speeds_kmh.max():g} km/h (speed to {3.6 * m.tolerance:g} "
              f"km/h; the grid's {p[i]:.4f} at {speeds_kmh[i]:.1f}){note}")
        print(f"  peak midspan displacement: {1e3 * m.displacement:.3f} mm at "
              f"{3.6 * m.displacement_speed:.2f} km/h (maximum over the interval)")
    for line in _limit_report(speeds_kmh, columns, limit, refined):
        print(line)

    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            notes = "".join(f"# {line.strip()}\n" for line in applied.splitlines())
            fh.write(f"# vedlib envelope: {title}\n# {ruled}\n{notes}")
            w = csv.writer(fh)
            w.writerow(["speed [km/h]", "speed [m/s]"]
                       + [f"{lab} peak acceleration [m/s^2]" for lab, _ in columns]
                       + [f"{lab} peak displacement [m]" for lab, _ in columns])
            for i, v in enumerate(speeds_kmh):
                w.writerow([f"{v:.6f}", f"{speeds[i]:.6f}"] + [repr(float(p[i])) for _, p in columns]
                           + [repr(float(d[i])) for d in displacements])
    if args.plot:
        _plot_envelope(args.plot, speeds_kmh, columns, title, limit)
    return 0


def _edge_note(i: int, speeds_kmh) -> str:
    """A maximum at the highest or lowest speed may lie outside the range: say so."""
    if speeds_kmh.size < 2:
        return ""
    if speeds_kmh[i] == speeds_kmh.max():
        return " (at the end of the range: widen --speeds)"
    if speeds_kmh[i] == speeds_kmh.min():
        return " (at the start of the range: widen --speeds)"
    return ""


def _limit_report(speeds_kmh, columns, limit: float, refined=None) -> list[str]:
    """For each column: whether its peaks exceed ``limit`` [m/s^2], at which grid speeds
    [km/h], and the margin of its maximum: the grid's, or with ``refined`` (a
    `vedlib.maxima.Maximum` per column) the maximum over the interval."""
    lines = [f"limit {limit:g} m/s^2:"]
    for j, (lab, p) in enumerate(columns):
        if refined is None:
            top, basis = float(p.max()), "on the grid's speeds"
        else:
            top = refined[j].acceleration
            basis = (f"at {refined[j].speed_kmh:.2f} km/h, maximum over "
                     f"{speeds_kmh.min():g}-{speeds_kmh.max():g} km/h")
        margin = abs(limit - top) / limit
        side = "under" if top <= limit else "over"
        maxed = f"max {top:.4f} m/s^2 {basis}, {margin:.1%} {side} the limit"
        over = [i for i in range(p.size) if p[i] > limit]
        if not over:
            where = "every speed of the grid" if refined is None else "every speed of the interval"
            lines.append(f"  {lab}: within the limit at {where} ({maxed})" if top <= limit
                         else f"  {lab}: EXCEEDED between the grid's speeds, every one of which is "
                              f"within it ({maxed})")
            continue
        runs, start = [], over[0]
        for a, b in zip(over, over[1:] + [None]):
            if b != a + 1:
                runs.append(f"{speeds_kmh[start]:.1f} km/h" if start == a
                            else f"{speeds_kmh[start]:.1f}-{speeds_kmh[a]:.1f} km/h")
                start = b
        lines.append(f"  {lab}: EXCEEDED at {', '.join(runs)} ({len(over)} of {p.size} speeds, "
                     f"{maxed})")
    return lines


def _plot_envelope(path, speeds_kmh, columns, title, limit) -> None:
    with png_axes(path, title) as ax:
        top = limit
        for lab, p in columns:
            ax.plot(speeds_kmh, p, marker="o", markersize=3, label=lab)
            top = max(top, float(p.max()))
        ax.axhline(limit, color="tab:red", linestyle="--", linewidth=1.2,
                   label=f"limit {limit:g} m/s$^2$")
        ax.set_ylim(0.0, 1.08 * top)
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel("peak midspan acceleration [m/s$^2$]")
