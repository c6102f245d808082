"""``vedlib design``: the dimensioning procedure of Section 6, its report, and the chosen retrofit
written as a record that ``envelope --retrofit`` loads."""
from __future__ import annotations

import os
from pathlib import Path

from .. import constants
from .parsing import (EPILOG, KMH, LIMIT_HELP, add_bridge_train_speeds, add_command, add_refine, add_rules,
                      add_temperatures, check_output, check_run, finite_float, load_trains,
                      positive_int, rules_line)

__all__ = ["add_parser", "run"]


def add_parser(sub) -> None:
    """The ``design`` subcommand on the subparsers ``sub``."""
    p = add_command(sub, "design", "size the auxiliary beam and dampers (Section 6)",
                    "The dimensioning procedure of Section 6: a 2-DOF estimate of the "
                    "auxiliary-beam height h and damper area S, then fractional checks over "
                    "trains, speeds and temperatures until the worst peak is <= --limit; prints "
                    "every iteration.",
                    epilog=EPILOG + " Exit status 1 if no candidate meets the limit.")
    add_bridge_train_speeds(p)
    add_temperatures(p, " (default: 0,20,40)")
    p.add_argument("--limit", type=finite_float, help=LIMIT_HELP)
    p.add_argument("--required-damping", dest="required_damping", type=finite_float,
                   default=0.055, help="effective damping zeta_1-DOF [-] of the 2-DOF estimate "
                                       "(the paper's, under its rules)")
    p.add_argument("--sections", default="aashto_pci", metavar="NAME|PATH.toml",
                   help="section family A(h), I(h) of the auxiliary beam (data/sections)")
    p.add_argument("--base-retrofit", dest="base_retrofit", default="vinival-h107",
                   metavar="NAME|PATH.toml",
                   help="retrofit whose material, damper positions and thickness are used")
    p.add_argument("--modes", type=positive_int, metavar="N",
                   help=f"deck modes integrated, beside "
                        f"{constants.N_AUX_MODES} modes of the auxiliary "
                        f"beam (default: {constants.N_DECK_MODES}, as in "
                        f"the paper)")
    p.add_argument("--out", metavar="PATH.toml",
                   help="write the chosen retrofit to this file, a record in the schema of "
                        "data/retrofits/ that envelope --retrofit loads (not written, and exit "
                        "status 1, when no candidate meets the limit); it names the rules")
    add_refine(p, "each candidate is checked on")
    add_rules(p)
    p.set_defaults(func=run)


def run(args) -> int:
    speeds_kmh, limit, rules = check_run(args)
    temperatures = args.temperatures or [0.0, 20.0, 40.0]
    out = check_output("--out", args.out, ".toml") if args.out else None

    from .. import _data, beams, design, retrofit as retrofit_mod, sections

    deck = beams.load(args.bridge)
    trains = load_trains(args.train)
    family = sections.load(args.sections)
    base = retrofit_mod.load(args.base_retrofit)
    if base.dampers and any(not 0.0 < d.position < deck.length for d in base.dampers):
        bad = next(d.position for d in base.dampers if not 0.0 < d.position < deck.length)
        raise ValueError(f"{args.base_retrofit}: damper position must be inside the deck's span "
                         f"(0, {deck.length}) m, got {bad!r}")
    options = {} if args.modes is None else {"n_modes": args.modes}
    d = design.dimension(deck, trains, speeds_kmh * KMH, family, base,
                         temperatures=tuple(temperatures), limit=limit,
                         required_damping=args.required_damping, rules=rules,
                         refine=args.refine, **options)
    conditions = (f"trains: {', '.join(t.name for t in trains)}; speeds {speeds_kmh[0]:.1f} to "
                  f"{speeds_kmh[-1]:.1f} km/h ({speeds_kmh.size} speeds); temperatures "
                  f"{', '.join(f'{T:g}' for T in temperatures)} degC; limit {limit:g} m/s^2; "
                  f"{rules_line(rules, limit)}")
    print(f"design of the retrofit of bridge {deck.name or args.bridge} "
          f"(L = {deck.length:g} m, f1 = {deck.frequency(1):.3f} Hz)")
    print(conditions)
    print(d.report(rules=False))          # the rules are in the lines above
    if d.retrofit is None:
        if out is not None:
            print(f"--out {args.out} not written: no design met the limit")
        return 1
    if out is not None:
        base_raw = _data.read_toml(_data.resolve("retrofits", args.base_retrofit, ".toml"))
        header = (f"bridge {deck.name or args.bridge} (L = {deck.length:g} m); {conditions}; "
                  f"base retrofit {args.base_retrofit}")
        text = retrofit_mod.record(
            d.retrofit, deck, name=out.stem,
            material=retrofit_mod.reference(base_raw.get("material", "tsai-lee")),
            section_family=retrofit_mod.reference(args.sections),
            notes=f"vedlib design: h = {d.height:.3f} m, S = {d.shear_area:.4f} m^2; {header}",
            source=f"Retrofit chosen by the dimensioning procedure of Section 6 (vedlib design), "
                   f"design of {header}")
        _write_atomic(out, text)
        print(f"chosen retrofit written to {out} (vedlib envelope --retrofit {out})")
    return 0


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder: all or nothing."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "x", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
