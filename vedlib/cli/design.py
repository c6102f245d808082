"""``vedlib design``: the dimensioning procedure of Section 6, its report, and the chosen retrofit
written as a record that ``envelope --retrofit`` loads."""
from __future__ import annotations

import os
from pathlib import Path

from .. import constants
from .parsing import (EPILOG, KMH, LIMIT_BALLASTED, LIMIT_HELP, add_bridge_train_speeds,
                      add_command, add_temperatures, check_output, check_run, finite_float,
                      load_trains, positive_int)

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
    p.add_argument("--limit", type=finite_float, default=LIMIT_BALLASTED, help=LIMIT_HELP)
    p.add_argument("--required-damping", dest="required_damping", type=finite_float,
                   default=0.055, help="effective damping zeta_1-DOF [-] of the 2-DOF estimate")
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
                        "status 1, when no candidate meets the limit)")
    p.set_defaults(func=run)


def run(args) -> int:
    speeds_kmh, limit = check_run(args)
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
                         required_damping=args.required_damping, **options)
    conditions = (f"trains: {', '.join(t.name for t in trains)}; speeds {speeds_kmh[0]:.1f} to "
                  f"{speeds_kmh[-1]:.1f} km/h ({speeds_kmh.size} speeds); temperatures "
                  f"{', '.join(f'{T:g}' for T in temperatures)} degC; limit {limit:g} m/s^2")
    print(f"design of the retrofit of bridge {deck.name or args.bridge} "
          f"(L = {deck.length:g} m, f1 = {deck.frequency(1):.3f} Hz)")
    print(conditions)
    print(_design_table(d, temperatures, limit))
    if d.retrofit is None:
        if out is not None:
            print(f"--out {args.out} not written: no design met the limit")
        return 1
    if out is not None:
        base_raw = _data.read_toml(_data.resolve("retrofits", args.base_retrofit, ".toml"))
        text = _retrofit_record(d, deck, out.stem, _reference(base_raw.get("material", "tsai-lee")),
                                _reference(args.sections), header=(
                                    f"bridge {deck.name or args.bridge} (L = {deck.length:g} m); "
                                    f"{conditions}; base retrofit {args.base_retrofit}"))
        _check_record(text, d.retrofit, deck, retrofit_mod)
        _write_atomic(out, text)
        print(f"chosen retrofit written to {out} (vedlib envelope --retrofit {out})")
    return 0


def _design_table(d, temperatures, limit) -> str:
    """The iterations of `vedlib.design.dimension`, one column of worst peaks per temperature."""
    lines = []
    if d.start:
        lines.append(f"start (2-DOF, Kelvin): h = {d.start[0]:.3f} m, zeta_D = {d.start[1]:.4f}, "
                     f"S = {d.start[2]:.4f} m^2")
    lines.append("worst peak over trains and speeds [m/s^2] at each damper temperature:")
    cols = [f"T={T:g}C" for T in temperatures]
    w = max(9, *(len(c) + 2 for c in cols))
    lines.append(f"{'h [m]':>7} {'S [m^2]':>8}" + "".join(f"{c:>{w}}" for c in cols)
                 + f"  <= {limit:g}")
    for it in d.iterations:
        lines.append(f"{it.height:7.3f} {it.shear_area:8.4f}"
                     + "".join(f"{pk:{w}.4f}" for pk in it.peaks)
                     + f"  {'yes' if it.accepted else 'no'}")
    if d.retrofit is None:
        lines.append("no candidate met the limit")
    else:
        lines.append(f"chosen: h = {d.height:.3f} m, S = {d.shear_area:.4f} m^2")
    return "\n".join(lines)


def _reference(name_or_path: str) -> str:
    """A record as a written file refers to it: a bundled name as is, a user's file by full path."""
    p = Path(str(name_or_path))
    return str(p.resolve()) if p.suffix == ".toml" and p.is_file() else str(name_or_path)


def _toml_string(text: str) -> str:
    import json
    return json.dumps(str(text), ensure_ascii=False)     # a JSON string is a TOML basic string


def _retrofit_record(d, deck, name: str, material: str, section_family: str, header: str) -> str:
    """The chosen retrofit of a `Design` as a TOML record in the schema of ``data/retrofits/``."""
    from .. import __version__
    rf = d.retrofit
    lines = [
        "# Retrofit chosen by the dimensioning procedure of Section 6 (vedlib design).",
        "# Schema (that of data/retrofits/): name; notes; material (a name in data/materials/ or a path);",
        "#   [auxiliary_beam]: section_family (a name in data/sections/ or a path), height [m], length [m];",
        "#   [[dampers]]: position [m from the left support, same section on deck and auxiliary beam],",
        "#     shear_area [m^2], thickness [m].",
        f"# Source: vedlib {__version__}, design of {header}.",
        f"name = {_toml_string(name)}",
        f"material = {_toml_string(material)}",
        f"notes = {_toml_string(f'vedlib design: h = {d.height:.3f} m, S = {d.shear_area:.4f} m^2; ' + header)}",
        "",
        "[auxiliary_beam]",
        f"section_family = {_toml_string(section_family)}",
        f"height = {float(d.height)!r}",
        f"length = {float(deck.length)!r}",
    ]
    for damper in rf.dampers:
        lines += ["", "[[dampers]]", f"position = {float(damper.position)!r}",
                  f"shear_area = {float(damper.shear_area)!r}",
                  f"thickness = {float(damper.thickness)!r}"]
    return "\n".join(lines) + "\n"


def _check_record(text: str, chosen, deck, retrofit_mod) -> None:
    """The record read back must be the retrofit that was checked, field for field."""
    import tomllib
    back = retrofit_mod.from_dict(tomllib.loads(text), source="the record of --out")
    same = (back.auxiliary_beam.length == chosen.auxiliary_beam.length
            and back.auxiliary_beam.mass_per_length == chosen.auxiliary_beam.mass_per_length
            and back.auxiliary_beam.flexural_rigidity == chosen.auxiliary_beam.flexural_rigidity
            and back.auxiliary_beam.damping_ratio == chosen.auxiliary_beam.damping_ratio
            and back.material == chosen.material and back.dampers == chosen.dampers)
    if not same:                                  # pragma: no cover - a bug, not a user mistake
        raise RuntimeError("the retrofit record written by --out does not read back as the design")
    back.check_deck(deck)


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
