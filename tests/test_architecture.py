"""The package's architecture, checked on its source (AST): layers, cycles, private names.

Every ``import`` statement of the package counts, at module level or inside a
function (a lazy import is still a dependency); examples in docstrings do
not, since they are strings.  The rules:

* **Layers.**  ``core < viz < linear < signals < nonlinear < metrics <
  identification < papers < cli``: a module imports only from its own layer
  and the layers before it.  ``nvhlib.errors`` and ``nvhlib.sweep`` may be
  imported from anywhere; the package's ``__init__`` (its public shortcuts)
  and ``__main__`` are not in a layer.
* **No cycles** between modules.
* **No private names across modules**: ``from nvhlib.x import _name`` and
  ``module._name`` on an imported nvhlib module are refused (a name that
  another module needs is public, documented, in that module's ``__all__``).
* **Size.**  In the layers this test was written with (``core``, ``linear``,
  ``signals``, ``nonlinear``, ``metrics``, the identification modules listed
  in :data:`SIZED`, ``sweep``, ``errors``), no module over 500 lines and no
  function over 60 lines of code (docstring excluded), unless the module's
  docstring says why.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "nvhlib"

#: Layers in order; a module may import from its own layer and earlier ones.
LAYERS = [
    "core",
    "viz",
    "linear",
    "signals",
    "nonlinear",
    "metrics",
    "identification",
    "papers",
    "cli",
]

#: Modules any layer may import.
ANYWHERE = {"nvhlib.errors", "nvhlib.sweep"}

#: Modules outside the layers (the package's public shortcuts and entry point).
UNLAYERED = {"nvhlib", "nvhlib.__main__"}

#: Modules held to the size limits.
SIZED_PACKAGES = ("core", "linear", "signals", "nonlinear", "metrics")
SIZED = {
    "nvhlib.sweep",
    "nvhlib.errors",
    "nvhlib.identification.effects",
    "nvhlib.identification.calibration",
    "nvhlib.identification.compare",
    "nvhlib.identification.synthetic",
    "nvhlib.identification.scenarios",
    "nvhlib.identification.diagnosis",
    "nvhlib.identification.simulation",
    "nvhlib.identification.operating_point",
    "nvhlib.identification.evidence",
    "nvhlib.identification.signatures",
    "nvhlib.identification.refit",
    "nvhlib.identification.timescales",
}
#: Outside this test's owners' files; kept to the rules they were written with.
UNSIZED = {"nvhlib.core.parameters"}
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 60


def _modules():
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _resolve(module, node):
    """Absolute name of the module an ImportFrom node imports from."""
    if node.level == 0:
        return node.module
    base = module.split(".")
    if not MODULES[module].name == "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(module):
    """``(imported module, line, private names)`` of every import in a module."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("nvhlib"):
                    found.append((alias.name, node.lineno, []))
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(module, node)
            if not target or not target.startswith("nvhlib"):
                continue
            names = [a.name for a in node.names]
            submodules = [f"{target}.{n}" for n in names if f"{target}.{n}" in MODULES]
            private = [
                n
                for n in names
                if n.startswith("_") and not n.endswith("__") and f"{target}.{n}" not in MODULES
            ]
            found.append((target, node.lineno, private))
            found += [(sub, node.lineno, []) for sub in submodules]
    return found


def _layer(module):
    parts = module.split(".")
    if module in ANYWHERE or module in UNLAYERED:
        return None
    if len(parts) >= 2 and parts[1] in LAYERS:
        return LAYERS.index(parts[1])
    raise AssertionError(f"module {module} is in no layer; add it to LAYERS or ANYWHERE")


def _known(target):
    """The module an import names (a package's attribute import resolves to the package)."""
    while target not in MODULES and "." in target:
        target = target.rsplit(".", 1)[0]
    return target


def test_every_module_is_in_a_layer():
    for module in MODULES:
        _layer(module)


@pytest.mark.parametrize("module", sorted(set(MODULES) - ANYWHERE - UNLAYERED))
def test_imports_respect_the_layers(module):
    mine = _layer(module)
    bad = []
    for target, line, _ in _imports(module):
        target = _known(target)
        theirs = _layer(target)
        if theirs is not None and theirs > mine:
            bad.append(f"line {line}: {target} ({LAYERS[theirs]} above {LAYERS[mine]})")
    assert not bad, f"{module} imports from a later layer: {bad}"


def test_errors_and_sweep_depend_only_on_errors():
    for module in ANYWHERE:
        deps = {_known(t) for t, _, _ in _imports(module)} - {module}
        assert deps <= {"nvhlib.errors"}, f"{module} imports {deps}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_names_across_modules(module):
    bad = [f"line {line}: {target} {names}" for target, line, names in _imports(module) if names]
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("nvhlib"):
                    aliases[a.asname or a.name] = a.name
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(module, node)
            for a in node.names:
                if target and f"{target}.{a.name}" in MODULES:
                    aliases[a.asname or a.name] = f"{target}.{a.name}"
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id in aliases
            and node.attr.startswith("_")
            and not node.attr.startswith("__")
        ):
            bad.append(f"line {node.lineno}: {aliases[node.value.id]}.{node.attr}")
    assert not bad, f"{module} uses private names of other modules: {bad}"


def test_no_import_cycles():
    graph = {m: sorted({_known(t) for t, _, _ in _imports(m)} - {m}) for m in MODULES}
    # a package's __init__ re-exporting its submodules is not a cycle with them
    for m, deps in graph.items():
        graph[m] = [d for d in deps if not (MODULES[d].name == "__init__.py" and m.startswith(d))]
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for d in graph[m]:
            if state.get(d) == "open":
                cycles.append(stack[stack.index(d) :] + [d])
            elif d not in state:
                visit(d)
        stack.pop()
        state[m] = "done"

    for m in graph:
        if m not in state:
            visit(m)
    assert not cycles, f"import cycles: {[' -> '.join(c) for c in cycles]}"


def _sized(module):
    if module in UNSIZED:
        return False
    parts = module.split(".")
    return module in SIZED or (len(parts) >= 2 and parts[1] in SIZED_PACKAGES)


def _reason_given(tree):
    doc = ast.get_docstring(tree) or ""
    return "longer than 500 lines because" in doc or "longer than 60 lines because" in doc


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _sized(m)))
def test_module_and_function_sizes(module):
    text = MODULES[module].read_text(encoding="utf-8")
    tree = ast.parse(text)
    lines = text.count("\n")
    if lines > MAX_MODULE_LINES:
        assert "longer than 500 lines because" in (ast.get_docstring(tree) or ""), (
            f"{module}: {lines} lines and no reason written at its top"
        )
    long = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                body = body[1:]  # the docstring does not count
            if not body:
                continue
            size = body[-1].end_lineno - body[0].lineno + 1
            doc = ast.get_docstring(node) or ""
            if size > MAX_FUNCTION_LINES and "longer than 60 lines because" not in doc:
                long.append(f"{node.name} ({size} lines, line {node.lineno})")
    assert not long, f"{module}: functions over {MAX_FUNCTION_LINES} lines: {long}"
