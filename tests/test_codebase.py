"""Code stamps: one file per module closure, rewritten exactly when one of its modules changes."""

from __future__ import annotations

import hashlib
import os

import pytest

from primsel import codebase


@pytest.fixture()
def package(tmp_path, monkeypatch):
    """A package ``primsel`` of three modules: ``a`` imports ``b``, ``c`` imports nothing."""
    pkg = tmp_path / "src" / "primsel"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from primsel import b\n")
    (pkg / "b.py").write_text("X = 1\n")
    (pkg / "c.py").write_text("Y = 2\n")
    monkeypatch.setattr(codebase, "PACKAGE_DIR", pkg)
    codebase.direct_imports.cache_clear()
    yield pkg
    codebase.direct_imports.cache_clear()


def sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_a_stamp_lists_each_module_of_the_closure_with_its_hash(package):
    name, text = codebase.code_stamp("primsel.a")
    lines = text.splitlines()
    assert lines[0].startswith("#")
    assert lines[1:] == [
        f"{sha(package / 'a.py')}  primsel/a.py",
        f"{sha(package / 'b.py')}  primsel/b.py",
    ]
    # one name per closure: the same set of modules, however asked for
    assert codebase.code_stamp("primsel.b", "primsel.a")[0] == name
    assert codebase.code_stamp("primsel.c")[0] != name


def test_a_stamp_is_rewritten_only_when_a_module_of_its_closure_changes(package, tmp_path):
    stamps = tmp_path / "results" / "code"
    a = codebase.write_code_stamp(stamps, "primsel.a")
    c = codebase.write_code_stamp(stamps, "primsel.c")
    for path in (a, c):
        os.utime(path, ns=(1_000_000_000, 1_000_000_000))  # as if written long ago
    assert codebase.write_code_stamp(stamps, "primsel.a") == a
    assert os.stat(a).st_mtime_ns == 1_000_000_000  # same code: left alone

    (package / "b.py").write_text("X = 3\n")  # imported by a only
    codebase.write_code_stamp(stamps, "primsel.a")
    codebase.write_code_stamp(stamps, "primsel.c")
    assert os.stat(a).st_mtime_ns > 1_000_000_000
    assert f"{sha(package / 'b.py')}  primsel/b.py" in open(a).read().splitlines()
    assert os.stat(c).st_mtime_ns == 1_000_000_000
    assert sorted(p.name for p in stamps.iterdir()) == sorted(
        os.path.basename(p) for p in (a, c)
    )  # no temporary left behind


def test_the_stamp_does_not_depend_on_where_the_package_is(package, tmp_path, monkeypatch):
    _, text = codebase.code_stamp("primsel.a")
    moved = tmp_path / "elsewhere" / "primsel"
    moved.parent.mkdir()
    package.rename(moved)
    monkeypatch.setattr(codebase, "PACKAGE_DIR", moved)
    codebase.direct_imports.cache_clear()
    assert codebase.code_stamp("primsel.a")[1] == text
