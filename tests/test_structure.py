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
    codebase.clear_caches()
    try:
        assert codebase.import_cycles() == [["primsel.sub.a", "primsel.sub.b"]]
        assert codebase.closure("primsel.c") == ["primsel.c", "primsel.sub.a", "primsel.sub.b"]
    finally:
        codebase.clear_caches()


#: The paper's parts: its selectors (with the others, by the registry), its two studies.
PAPER_PARTS = ("primsel.selection", "primsel.synthetic", "primsel.motion")
#: The studies beyond the paper, one package each.
STUDIES = ("primsel.online", "primsel.scaling", "primsel.difficulty", "primsel.sweeps")
REPORT = ("primsel.report",)


def _within(module: str, packages: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def _imports_into(sources: tuple[str, ...], targets: tuple[str, ...]) -> list[str]:
    return [
        f"{m} imports {sorted(up)}"
        for m in codebase.all_modules()
        if _within(m, sources)
        and (up := {d for d in codebase.direct_imports(m) if _within(d, targets)})
    ]


def test_the_paper_parts_do_not_import_the_studies_or_the_report():
    """Imports run one way: selection, synthetic and motion never reach up."""
    assert _imports_into(PAPER_PARTS, STUDIES + REPORT) == []


def test_motion_does_not_import_selection():
    """The collision-count selectors read motion geometry; motion never reads a selector."""
    assert _imports_into(("primsel.motion",), ("primsel.selection",)) == []


def test_the_studies_do_not_import_the_report():
    """A study computes; its Markdown and figures are rendered from its files."""
    assert _imports_into(STUDIES, REPORT) == []


def test_the_layering_check_sees_an_upward_import(tmp_path, monkeypatch):
    """An independent check of the layering helper on a package that breaks every rule."""
    pkg = tmp_path / "primsel"
    for sub in ("motion", "selection", "online", "report"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "motion" / "a.py").write_text("from primsel.selection import b\n")
    (pkg / "selection" / "b.py").write_text("def f():\n    import primsel.online.c\n")
    (pkg / "online" / "c.py").write_text("from primsel.report import d\n")
    (pkg / "report" / "d.py").write_text("")
    monkeypatch.setattr(codebase, "PACKAGE_DIR", pkg)
    codebase.clear_caches()
    try:
        assert _imports_into(PAPER_PARTS, STUDIES + REPORT) == [
            "primsel.selection.b imports ['primsel.online.c']"
        ]
        assert _imports_into(("primsel.motion",), ("primsel.selection",)) == [
            "primsel.motion.a imports ['primsel.selection.b']"
        ]
        assert _imports_into(STUDIES, REPORT) == ["primsel.online.c imports ['primsel.report.d']"]
    finally:
        codebase.clear_caches()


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
