"""The package's own import graph, read from its source without importing anything.

The workflow gives every job, as one input, a code stamp of the package modules the job runs
(:func:`write_code_stamp`), so that editing a module reruns exactly the jobs that execute it
(Snakemake tracks only the script named in ``script:``). The modules are the transitive
closure of the job's ``primsel`` imports, found here from the source text, so they cannot
drift from the code. The same graph backs the structural tests (no import cycles).

Package ``__init__`` modules count as a dependency only when they are imported by name
(``from primsel.selection import make_learner``), not as parents of a submodule: they hold
re-exports, and counting them would make every learner depend on every other.
"""

from __future__ import annotations

import ast
import hashlib
from functools import cache
from pathlib import Path

from primsel.io import atomic_path

PACKAGE_DIR = Path(__file__).resolve().parent
PACKAGE = "primsel"


def module_name(path: Path) -> str:
    """Dotted name of a package file (``.../primsel/motion/arm.py`` -> ``primsel.motion.arm``).

    Parameters
    ----------
    path : pathlib.Path
        A ``.py`` file under the package folder (an ``__init__.py`` names its package).

    Returns
    -------
    str

    Raises
    ------
    ValueError
        If ``path`` is not under the package's parent folder.
    """
    rel = path.resolve().relative_to(PACKAGE_DIR.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def module_path(name: str) -> Path:
    """Source file of a dotted module name of the package; ``ValueError`` if there is none.

    Parameters
    ----------
    name : str
        ``primsel`` or a dotted name below it.

    Returns
    -------
    pathlib.Path
        ``<name>.py``, or the package's ``__init__.py``.

    Raises
    ------
    ValueError
        If ``name`` is outside the package or names no file.
    """
    if name != PACKAGE and not name.startswith(PACKAGE + "."):
        raise ValueError(f"{name!r} is not a module of {PACKAGE}")
    base = PACKAGE_DIR.parent.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    raise ValueError(f"no module {name!r} under {PACKAGE_DIR}")


def all_modules() -> list[str]:
    """Every module of the package, sorted."""
    return sorted(module_name(p) for p in PACKAGE_DIR.rglob("*.py"))


def _is_module(name: str) -> bool:
    try:
        module_path(name)
    except ValueError:
        return False
    return True


@cache
def _module_tree(name: str) -> ast.Module:
    """The parsed source of package module ``name`` (read once per process)."""
    path = module_path(name)
    return ast.parse(path.read_text(), filename=str(path))


#: The fields of the nodes that hold statements: an import is a statement, so it is found
#: at any depth by descending these alone, without visiting any expression.
_STATEMENT_FIELDS = ("body", "orelse", "finalbody", "handlers", "cases")


def _import_statements(statements: list[ast.AST]):
    """Every ``import`` and ``from ... import`` among ``statements`` and the statements they
    contain (function and class bodies, branches, handlers, ``match`` cases)."""
    for node in statements:
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
            continue
        for field in _STATEMENT_FIELDS:
            inner = getattr(node, field, None)
            if inner:
                yield from _import_statements(inner)


@cache
def direct_imports(name: str) -> frozenset[str]:
    """Package modules that ``name`` imports anywhere in its source (functions included).

    Parameters
    ----------
    name : str
        A module of the package.

    Returns
    -------
    frozenset of str
        Dotted names of the imported package modules, ``name`` itself excluded; for
        ``from primsel.x import y`` the submodule ``primsel.x.y`` if it exists and
        ``primsel.x`` when some imported name is not a submodule.
    """
    is_pkg = module_path(name).name == "__init__.py"
    found: set[str] = set()
    for node in _import_statements(_module_tree(name).body):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == PACKAGE)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative import
                anchor = name.split(".")
                anchor = anchor if is_pkg else anchor[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if base.split(".")[0] != PACKAGE:
                continue
            # ``from primsel.x import y``: y is a submodule or a name defined in x.
            subs = [f"{base}.{a.name}" for a in node.names if _is_module(f"{base}.{a.name}")]
            found.update(subs)
            if len(subs) < len(node.names):
                found.add(base)
    return frozenset(m for m in found if _is_module(m) and m != name)


def closure(*names: str) -> list[str]:
    """The given modules and every package module they import, transitively; sorted.

    Parameters
    ----------
    *names : str
        Dotted module names of the package.

    Returns
    -------
    list of str

    Raises
    ------
    ValueError
        Naming the first module reached that does not exist.
    """
    seen: set[str] = set()
    stack = list(names)
    while stack:
        m = stack.pop()
        if m in seen:
            continue
        module_path(m)  # fails with the name if there is no such module
        seen.add(m)
        stack.extend(direct_imports(m) - seen)
    return sorted(seen)


def code_stamp(*names: str) -> tuple[str, str]:
    """Name and text of the code stamp of ``closure(*names)``.

    Parameters
    ----------
    *names : str
        Dotted module names of the package.

    Returns
    -------
    name : str
        ``<16 hex digits>.txt``, from the SHA-256 of the closure's sorted module names: one
        name per distinct closure, the same wherever the package is installed.
    text : str
        One line per module of the closure: the SHA-256 of its file's bytes and its path
        relative to the package's parent folder, sorted by module name.
    """
    modules = closure(*names)
    key = hashlib.sha256("\n".join(modules).encode()).hexdigest()[:16]
    lines = [
        "# primsel modules one job runs, with the SHA-256 of each file "
        "(primsel.codebase.write_code_stamp)",
    ]
    for m in modules:
        path = module_path(m)
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        lines.append(f"{digest}  {path.relative_to(PACKAGE_DIR.parent).as_posix()}")
    return f"{key}.txt", "\n".join(lines) + "\n"


def write_code_stamp(folder, *names: str) -> str:
    """Write the code stamp of ``closure(*names)`` into ``folder``, if its text changed.

    A job that takes the stamp as its one code input reruns, by Snakemake's modification-time
    rule, exactly when a module it runs changes: the file is rewritten only then (atomically,
    so a concurrent reader never sees half of it), and left untouched otherwise. A stamp whose
    text changes and changes back is newer but equal to its recorded checksum, which
    Snakemake does not count as a change.

    Parameters
    ----------
    folder : str or path-like
        Folder of the stamps (created if missing), relative to the working directory or
        absolute.
    *names : str
        Dotted module names of the package.

    Returns
    -------
    str
        The stamp's path: ``folder`` joined with its name (:func:`code_stamp`).
    """
    name, text = code_stamp(*names)
    path = Path(folder) / name
    try:
        unchanged = path.read_text() == text
    except FileNotFoundError:
        unchanged = False
    if not unchanged:
        with atomic_path(path) as tmp:
            tmp.write_text(text)
    return str(path)


def _imported_name(module: str, name: str) -> tuple[str, str] | None:
    """(module, name) that ``name`` refers to in ``module``: a class defined there, or one
    imported by ``from primsel... import name``; None if it is neither."""
    tree = _module_tree(module)
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == name:
            return module, name
        if isinstance(node, ast.ImportFrom) and not node.level and node.module:
            for alias in node.names:
                if (alias.asname or alias.name) == name and _is_module(node.module):
                    return node.module, alias.name
    return None


def init_parameters(module: str, cls: str) -> list[str] | None:
    """The parameter names of ``cls.__init__`` without ``self``, read from the source.

    The class's own ``__init__`` or, failing that, its base's, where the class has one base,
    a class of the package named plainly (``class A(B)``). The workflow checks selector
    parameters with it when it parses its rules, without importing the selectors (and SciPy
    and the compiled kernels with them).

    Parameters
    ----------
    module : str
        The dotted module of the class.
    cls : str
        The class name.

    Returns
    -------
    list of str or None
        In signature order (positional, ``*args``, keyword-only, ``**kwargs``); None when
        the source does not settle it (several bases, a base from outside the package, no
        ``__init__`` up to a class without bases), so the caller must inspect the class.
    """
    target = _imported_name(module, cls)
    if target is None or target[0] != module:
        return None if target is None else init_parameters(*target)
    node = next(
        n for n in _module_tree(module).body if isinstance(n, ast.ClassDef) and n.name == cls
    )
    for item in node.body:
        if isinstance(item, ast.FunctionDef) and item.name == "__init__":
            a = item.args
            names = [x.arg for x in (*a.posonlyargs, *a.args)]
            if a.vararg:
                names.append(a.vararg.arg)
            names += [x.arg for x in a.kwonlyargs]
            if a.kwarg:
                names.append(a.kwarg.arg)
            return names[1:]
    # no __init__ of its own: the one it inherits, followed through a single base only
    # (with several, the method resolution order is not read from the source)
    if len(node.bases) != 1 or node.keywords or not isinstance(node.bases[0], ast.Name):
        return None
    found = _imported_name(module, node.bases[0].id)
    return None if found is None else init_parameters(*found)


def clear_caches() -> None:
    """Forget the parsed sources and import sets, for a process whose sources changed."""
    _module_tree.cache_clear()
    direct_imports.cache_clear()


def import_cycles() -> list[list[str]]:
    """Strongly connected groups of more than one module in the package's import graph."""
    graph = {m: sorted(direct_imports(m)) for m in all_modules()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    groups: list[list[str]] = []
    counter = 0

    def visit(v: str) -> None:  # Tarjan's algorithm
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1 or v in graph[v]:
                groups.append(sorted(group))

    for v in graph:
        if v not in index:
            visit(v)
    return groups
