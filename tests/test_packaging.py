"""The package's dependencies: every third-party import declared, one pin list."""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "src" / "primsel"


def normalise(name: str) -> str:
    """A distribution name in its canonical form (PEP 503: ``PyYAML`` -> ``pyyaml``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def requirement_name(spec: str) -> str:
    """The distribution of a requirement string (``numpy==2.4.6`` -> ``numpy``)."""
    return normalise(re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", spec.strip()).group(0))


def declared() -> set[str]:
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    specs = list(project["dependencies"])
    for extra in project.get("optional-dependencies", {}).values():
        specs += extra
    return {requirement_name(s) for s in specs}


def pins(path: Path) -> list[str]:
    """The requirement lines of a requirements file, in order."""
    lines = [line.split("#")[0].strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line]


def third_party_imports() -> dict[str, set[str]]:
    """Top-level module -> package files importing it, for every absolute import that is
    neither the standard library nor the package itself (imports in functions included)."""
    found: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top != "primsel" and top not in sys.stdlib_module_names:
                    found.setdefault(top, set()).add(str(path.relative_to(REPO)))
    return found


def test_the_import_reader_sees_imports_inside_functions():
    imports = third_party_imports()
    # cost_predictors imports scikit-learn only inside functions
    assert "src/primsel/selection/cost_predictors.py" in imports["sklearn"]
    assert "src/primsel/motion/planning.py" in imports["ompl"]
    assert {"numpy", "scipy", "numba"} <= set(imports)


def test_every_third_party_import_of_the_package_is_a_declared_dependency():
    """Each imported top-level module maps, through the installed distributions' metadata
    (``sklearn`` -> ``scikit-learn``), to a distribution in pyproject.toml."""
    provided_by = packages_distributions()
    deps = declared()
    missing = []
    for module, files in sorted(third_party_imports().items()):
        dists = {normalise(d) for d in provided_by.get(module, [])}
        assert dists, f"{module} (imported by {sorted(files)}) is not installed"
        if not dists & deps:
            missing.append(f"{module} ({' or '.join(sorted(dists))}), imported by {sorted(files)}")
    assert not missing, "undeclared in pyproject.toml: " + "; ".join(missing)


def test_every_declared_dependency_is_pinned_in_requirements_txt():
    pinned = {requirement_name(p) for p in pins(REPO / "requirements.txt")}
    assert declared() - pinned == set()
    assert all("==" in p for p in pins(REPO / "requirements.txt"))


def test_the_conda_environment_pins_exactly_requirements_txt():
    env = yaml.safe_load((REPO / "environment.yml").read_text())
    pip = [d["pip"] for d in env["dependencies"] if isinstance(d, dict) and "pip" in d]
    assert pip == [pins(REPO / "requirements.txt")]


def test_every_development_pin_is_used():
    """The development tools, each found where it is used (Makefile, CI, tests)."""
    make = (REPO / "Makefile").read_text()
    used = {
        "pytest": "$(BIN)/pytest" in make,
        "pytest-xdist": "-n $(CORES)" in make,
        "ruff": "$(BIN)/ruff check" in make,
        "snakefmt": "$(BIN)/snakefmt --check" in make,
    }
    assert {requirement_name(p) for p in pins(REPO / "requirements-dev.txt")} == set(used)
    assert all(used.values()), used
