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
    codebase.clear_caches()
    yield pkg
    codebase.clear_caches()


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
    codebase.clear_caches()
    assert codebase.code_stamp("primsel.a")[1] == text


def test_init_parameters_from_the_source_equal_the_signatures_of_the_classes():
    """Every registered selector: the parameters read from the source are the ones
    ``inspect.signature`` finds on the imported class (an own ``__init__`` or a base's)."""
    import inspect

    from primsel.codebase import init_parameters
    from primsel.selection.registry import SELECTORS, selector_class

    for name, e in SELECTORS.items():
        cls = selector_class(name)
        expected = [p for p in inspect.signature(cls.__init__).parameters if p != "self"]
        assert init_parameters(e.module, e.cls) == expected, name


def test_init_parameters_follow_a_single_base_and_leave_the_rest_to_inspect(package):
    (package / "d.py").write_text(
        "from primsel.e import Base\n"
        "class Own:\n    def __init__(self, a, *args, b=1, **kw):\n        pass\n"
        "class Child(Base):\n    pass\n"
        "class Two(Base, Own):\n    pass\n"
        "class Bare:\n    pass\n"
    )
    (package / "e.py").write_text("class Base:\n    def __init__(self, x, y=2):\n        pass\n")
    assert codebase.init_parameters("primsel.d", "Own") == ["a", "args", "b", "kw"]
    assert codebase.init_parameters("primsel.d", "Child") == ["x", "y"]
    assert codebase.init_parameters("primsel.d", "Base") == ["x", "y"]  # imported there
    assert codebase.init_parameters("primsel.d", "Two") is None  # the MRO decides
    assert codebase.init_parameters("primsel.d", "Bare") is None  # object's
    assert codebase.init_parameters("primsel.d", "Missing") is None
