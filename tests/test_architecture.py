"""The layout of vedlib: no import cycle among its modules (imports inside functions count), no
underscore name imported across modules except from the private infrastructure, no source file
over 600 lines, no function over 8 parameters (records carry the rest)."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "vedlib"
#: Private infrastructure modules whose underscore names any vedlib module may import.
INFRASTRUCTURE = {"_jit", "_checks", "_data", "_parallel", "_progress"}
MAX_LINES = 600
MAX_PARAMETERS = 8


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict:
    return {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _package(name: str, path: Path) -> str:
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def _imports(name: str, path: Path, modules: dict):
    """(imported vedlib module, imported names, line) of every import in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = _package(name, path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "vedlib":
                    yield a.name, (), node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "vedlib":
                continue
            names = [a.name for a in node.names]
            # ``from . import coupled``: each name that is a module is an import of it
            subs = [f"{target}.{n}" for n in names if f"{target}.{n}" in modules]
            if subs:
                for s in subs:
                    yield s, (), node.lineno
                rest = [n for n in names if f"{target}.{n}" not in modules]
                if rest:
                    yield target, tuple(rest), node.lineno
            else:
                yield target, tuple(names), node.lineno


def _graph():
    modules = _modules()
    graph = {m: set() for m in modules}
    for name, path in modules.items():
        for target, _, _ in _imports(name, path, modules):
            if target in modules and target != name and not name.startswith(target + "."):
                graph[name].add(target)
    return graph


def _cycle(graph):
    """One import cycle of ``graph`` as a list of modules, or None."""
    state = {}

    def visit(m, stack):
        state[m] = 1
        stack.append(m)
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                return stack[stack.index(t):] + [t]
            if t not in state:
                found = visit(t, stack)
                if found:
                    return found
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state:
            found = visit(m, [])
            if found:
                return found
    return None


def test_the_checker_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_among_vedlib_modules():
    graph = _graph()
    assert "vedlib.coupled" in graph and "vedlib.dynamics" in graph
    assert _cycle(graph) is None, f"import cycle: {' -> '.join(_cycle(graph))}"


def _in_ved(module: str) -> bool:
    return module == "vedlib.ved" or module.startswith("vedlib.ved.")


def test_no_underscore_import_across_modules():
    modules = _modules()
    bad = []
    for name, path in modules.items():
        for target, names, line in _imports(name, path, modules):
            last = target.rpartition(".")[2]
            if last in INFRASTRUCTURE:
                continue
            if _in_ved(name) and _in_ved(target):
                continue                                    # within the ved package
            for n in names:
                if n.startswith("_") and not n.startswith("__"):
                    bad.append(f"{path.name}:{line} imports {n} from {target}")
            if last.startswith("_") and target not in {f"vedlib.{m}" for m in INFRASTRUCTURE} \
                    and target != "vedlib.__main__":
                bad.append(f"{path.name}:{line} imports the private module {target}")
    assert not bad, "\n".join(bad)


def test_one_source_for_the_speed_grid_and_the_step_count():
    import numpy as np

    from vedlib import beams, modal, paper, trains
    from vedlib.paper import reconstruct
    assert paper.SPEEDS.size == 46 and paper.SPEEDS[0] == 40.0
    assert abs(paper.SPEEDS[-1] - 85.0) < 1e-12 and not paper.SPEEDS.flags.writeable
    assert np.array_equal(reconstruct.paper_setting().speeds, paper.SPEEDS)
    deck, A2 = beams.load("vinival"), trains.hslm_a(2)
    setup = modal.modal_setup(deck)
    n = modal.n_steps(A2, deck.length, 60.0, setup.dt, setup.tail)
    assert n == modal.step_count(float(A2.axle_positions[-1]), deck.length, 60.0, setup.dt,
                                 setup.tail)
    assert (n - 1) * setup.dt >= (A2.axle_positions[-1] + deck.length) / 60.0 + setup.tail


def _parameters(node, method: bool = False) -> int:
    """Parameters a caller passes to the function ``node``: every argument, ``*args`` and
    ``**kwargs`` one each, less the ``self`` or ``cls`` of a ``method``."""
    a = node.args
    n = (len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) + (a.vararg is not None)
         + (a.kwarg is not None))
    first = (a.posonlyargs + a.args)[:1]
    is_static = any(getattr(d, "id", "") == "staticmethod" for d in node.decorator_list)
    return n - 1 if method and first and not is_static and first[0].arg in ("self", "cls") else n


def _functions(tree):
    """(function node, defined in a class body) of every function of ``tree``."""
    methods = {id(f) for c in ast.walk(tree) if isinstance(c, ast.ClassDef) for f in c.body
               if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))}
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node, id(node) in methods


def _over(tree, limit):
    return [(node.name, node.lineno, _parameters(node, m)) for node, m in _functions(tree)
            if _parameters(node, m) > limit]


def test_the_parameter_count_sees_every_kind_of_parameter():
    tree = ast.parse("def f(a, b, /, c, *d, e, **g): pass\n"
                     "class K:\n"
                     "    def m(self, a, b, c, d, e, f, g, h): pass\n"
                     "    @classmethod\n"
                     "    def n(cls, a, b, c, d, e, f, g, h, i): pass\n"
                     "    @staticmethod\n"
                     "    def s(self, a, b, c, d, e, f, g, h): pass\n")
    assert [(n, k) for n, _, k in _over(tree, 5)] == [("f", 6), ("m", 8), ("n", 9), ("s", 9)]
    assert [n for n, _, _ in _over(tree, MAX_PARAMETERS)] == ["n", "s"]


def test_no_function_over_eight_parameters():
    bad = []
    for name, path in _modules().items():
        for fn, line, k in _over(ast.parse(path.read_text(encoding="utf-8")), MAX_PARAMETERS):
            bad.append(f"{name.removeprefix('vedlib.')}.{fn} ({path.name}:{line}): {k}")
    assert not bad, "\n".join(bad)


def test_no_source_file_over_600_lines():
    long = {str(p.relative_to(ROOT)): n for p in ROOT.rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"over {MAX_LINES} lines: {long}"


def test_the_ved_package_keeps_its_public_names():
    from vedlib import ved
    for name in ved.__all__:
        assert getattr(ved, name).__module__.startswith("vedlib.ved"), name
    assert ved.load().name and callable(ved.step_trial) and callable(ved.state_modulus)



#: The run functions of the one front door, `vedlib.dynamics`.
FRONT_DOOR = {"passage", "envelope", "peaks", "envelopes", "repeated_passages", "energy_balance"}


def test_one_front_door_for_every_run():
    """Every bare or retrofitted run enters through `vedlib.dynamics`: no other module of the
    solvers (`bare`, the `coupled` package) defines a module-level run function of a deck
    (``passage(deck, ...)``; `bare.peaks` of assembled models is the model's), and only
    `dynamics` imports the assembled models (`BareModel`, `RetrofittedModel`) outside their own
    rooms."""
    modules = _modules()
    solvers = [m for m in modules if m == "vedlib.bare" or m.startswith("vedlib.coupled")]
    assert "vedlib.coupled.model" in solvers
    doors = []
    for name in solvers:
        tree = ast.parse(modules[name].read_text(encoding="utf-8"))
        doors += [f"{name}.{node.name}" for node in tree.body
                  if isinstance(node, ast.FunctionDef) and node.name in FRONT_DOOR
                  and node.args.args and node.args.args[0].arg in ("deck", "beam", "passage")]
    assert not doors, f"a second front door: {doors}"
    importers = sorted({name for name, path in modules.items()
                        for target, names, _ in _imports(name, path, modules)
                        if {"BareModel", "RetrofittedModel"} & set(names)
                        and not name.startswith("vedlib.coupled")})
    assert importers == ["vedlib.dynamics"], importers
    from vedlib import dynamics
    assert FRONT_DOOR <= set(dynamics.__all__)


def test_the_coupled_package_has_one_module_per_kind_of_device():
    """`vedlib.coupled`: options, assembly, records, the model base, and one module per kind of
    device, named after it, holding its one registered model class."""
    from vedlib import coupled
    from vedlib.coupled.model import RetrofittedModel
    rooms = {p.stem for p in (ROOT / "coupled").glob("*.py")} - {"__init__"}
    kinds = coupled.DAMPER_MODELS
    assert rooms == {"options", "assembly", "records", "model"} | set(kinds), rooms
    for kind, cls in kinds.items():
        assert issubclass(cls, RetrofittedModel) and cls.kind == kind
        assert cls.__module__ == f"vedlib.coupled.{kind}", (kind, cls.__module__)
    for name in coupled.__all__:
        if callable(getattr(coupled, name)):                # classes and functions
            assert getattr(coupled, name).__module__.startswith("vedlib.coupled."), name


#: The run functions that `vedlib.coupled` offered as a second front door before issue 38.
OLD_DOOR = ("passage", "envelope", "peaks", "repeated_passages", "energy_balance")
BOOK = ROOT.parent / "book"


def second_door_calls(source: str) -> list[str]:
    """The uses of the old second door in the Python ``source``: calls ``coupled.passage(...)``
    (or ``vedlib.coupled.passage(...)``) of the `OLD_DOOR` names, and imports of those names
    from a ``coupled`` module; each as "line N: coupled.name"."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            owner = node.func.value
            owner = owner.id if isinstance(owner, ast.Name) else getattr(owner, "attr", None)
            if owner == "coupled" and node.func.attr in OLD_DOOR:
                found.append(f"line {node.lineno}: coupled.{node.func.attr}")
        elif isinstance(node, ast.ImportFrom) and "coupled" in (node.module or "").split("."):
            found += [f"line {node.lineno}: coupled.{a.name}" for a in node.names
                      if a.name in OLD_DOOR]
    return found


def _code_of_cell(cell) -> str:
    """A code cell's source without its IPython lines (magics, shell escapes)."""
    return "\n".join(ln for ln in "".join(cell["source"]).splitlines()
                     if not ln.lstrip().startswith(("%", "!")))


def test_the_second_door_scan_finds_calls_and_imports():
    src = ("from vedlib import coupled\nfrom vedlib.coupled import energy_balance\n"
           "a = coupled.passage(deck, t, v, rf)\nb = [vedlib.coupled.envelope(d, t, s, rf)]\n"
           "c = dynamics.passage(deck, t, v, retrofit=rf)\nS = coupled.assemble(deck, rf)\n")
    assert second_door_calls(src) == ["line 2: coupled.energy_balance",
                                      "line 3: coupled.passage", "line 4: coupled.envelope"]


def test_nobody_calls_the_old_second_door():
    """`vedlib.dynamics` is the one front door (issue 38): no module of vedlib but `dynamics`
    and the `coupled` package itself, and no chapter of the book (its code cells), calls
    ``coupled.passage/envelope/peaks/repeated_passages/energy_balance`` or imports them."""
    import json

    calls = [f"{name}, {c}" for name, path in _modules().items()
             if name != "vedlib.dynamics" and not name.startswith("vedlib.coupled")
             for c in second_door_calls(path.read_text(encoding="utf-8"))]
    chapters = sorted(BOOK.glob("*.ipynb"))
    assert chapters
    for path in chapters:
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        calls += [f"{path.name}, cell {k}, {c}" for k, cell in enumerate(cells)
                  if cell["cell_type"] == "code"
                  for c in second_door_calls(_code_of_cell(cell))]
    assert not calls, "the old second door, not vedlib.dynamics:\n" + "\n".join(calls)
