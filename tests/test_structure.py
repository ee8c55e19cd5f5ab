"""The layout's rules, checked on the source: import direction, thin scripts, words."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from primsel import codebase

REPO = Path(__file__).resolve().parents[1]
MAX_SCRIPT_LINES = 70


def test_no_import_cycle_counting_imports_inside_functions():
    assert codebase.import_cycles() == []


def test_the_cycle_finder_sees_a_cycle_through_a_function_level_import(tmp_path, monkeypatch):
    """An independent check of the graph reader: a package whose two modules import each
    other, one of them inside a function, is reported as one cycle."""
    pkg = tmp_path / "primsel"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "a.py").write_text("from primsel.sub import b\n")
    (pkg / "sub" / "b.py").write_text("def f():\n    from primsel.sub.a import x\n")
    (pkg / "c.py").write_text("import primsel.sub.a\n")
    monkeypatch.setattr(codebase, "PACKAGE_DIR", pkg)
    codebase.direct_imports.cache_clear()
    try:
        assert codebase.import_cycles() == [["primsel.sub.a", "primsel.sub.b"]]
        assert codebase.closure("primsel.c") == ["primsel.c", "primsel.sub.a", "primsel.sub.b"]
    finally:
        codebase.direct_imports.cache_clear()


def test_the_paper_parts_do_not_import_the_extensions_or_the_report():
    """Imports run one way: selection, synthetic and motion never reach up."""
    for module in codebase.all_modules():
        if module.startswith(("primsel.selection", "primsel.synthetic", "primsel.motion")):
            up = {
                m
                for m in codebase.direct_imports(module)
                if m.startswith(("primsel.extensions", "primsel.report", "primsel.sweeps"))
            }
            assert not up, f"{module} imports {sorted(up)}"


@pytest.mark.parametrize("path", sorted((REPO / "workflow" / "scripts").glob("*.py")), ids=str)
def test_workflow_scripts_stay_thin(path):
    assert len(path.read_text().splitlines()) <= MAX_SCRIPT_LINES


def test_no_tracker_numbers_in_the_project_words():
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    pattern = re.compile(r"\bissues?[-_ ]?#?\d", re.IGNORECASE)
    hits = []
    for name in files:
        path = REPO / name
        if path.suffix not in {".py", ".smk", ".md", ".rst", ".yaml", ".yml", ".toml", ".txt"}:
            if path.name not in {"Snakefile", "Makefile", "run"}:
                continue
        if not path.is_file() or path == Path(__file__):
            continue
        for i, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
            if pattern.search(line):
                hits.append(f"{name}:{i}: {line.strip()}")
    assert not hits, "\n".join(hits)


def test_no_package_module_imports_the_config_validator():
    """A job's code inputs are the import closure of its modules: the validator stays out, so
    that editing a config check (or what it imports) reruns no job."""
    for module in codebase.all_modules():
        if module != "primsel.config_checks":
            assert "primsel.config_checks" not in codebase.closure(module), module
