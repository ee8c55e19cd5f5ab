"""The compiled-code cache follows the sources: an edited inlined function is recompiled."""

from __future__ import annotations

import os
import subprocess
import sys

import numba

import primsel
from primsel.compiled import compiled_cache_dir, compiled_sources, source_key


def _package(root):
    pkg = root / "pkg"
    (pkg / "motion").mkdir(parents=True)
    (pkg / "motion" / "kernel.py").write_text("import numba\n\ndef f():\n    return 1\n")
    (pkg / "motion" / "helper.py").write_text("import numba\n\ndef g():\n    return 2\n")
    (pkg / "plain.py").write_text("def h():\n    return 3\n")
    return pkg


def test_the_key_changes_with_any_compiled_source_and_only_with_them(tmp_path):
    pkg = _package(tmp_path)
    files = compiled_sources(pkg)
    assert [f.name for f in files] == ["helper.py", "kernel.py"]
    before = compiled_cache_dir(pkg, base=str(tmp_path / "cache"))
    (pkg / "plain.py").write_text("def h():\n    return 4\n")  # not compiled: same cache
    assert compiled_cache_dir(pkg, base=str(tmp_path / "cache")) == before
    (pkg / "motion" / "helper.py").write_text("import numba\n\ndef g():\n    return 5\n")
    after = compiled_cache_dir(pkg, base=str(tmp_path / "cache"))
    assert after != before and after.parent == before.parent == tmp_path / "cache"


def test_the_key_does_not_depend_on_where_the_package_lies(tmp_path):
    a, b = _package(tmp_path / "a"), _package(tmp_path / "b")
    assert source_key(compiled_sources(a), a) == source_key(compiled_sources(b), b)


def test_numba_caches_in_the_directory_of_the_current_sources():
    expected = compiled_cache_dir()
    assert numba.config.CACHE_DIR == str(expected)
    assert expected.name.startswith("primsel-") and primsel.__version__


def test_a_subprocess_derives_its_directory_from_the_same_base(tmp_path):
    code = "import numba, primsel; print(numba.config.CACHE_DIR)"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "mine")}
    env.pop("PRIMSEL_NUMBA_BASE", None)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out.startswith(str(tmp_path / "mine" / "primsel-"))


def _run(pkg_parent, cache_dir):
    code = "import os, sys; sys.path.insert(0, sys.argv[1]); from pkg.kernel import f; print(f())"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache_dir)}
    out = subprocess.run(
        [sys.executable, "-c", code, str(pkg_parent)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return int(out.stdout.strip())


def test_an_edited_inlined_helper_is_recompiled_with_the_keyed_cache(tmp_path):
    """numba keys a cached kernel by its own file: keyed by every source, the edit shows."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    helper = "import numba\n\n@numba.njit(inline='always')\ndef g():\n    return {}\n"
    (pkg / "helper.py").write_text(helper.format(1))
    (pkg / "kernel.py").write_text(
        "import numba\nfrom pkg.helper import g\n\n@numba.njit(cache=True)\ndef f():\n"
        "    return g()\n"
    )
    plain = tmp_path / "plain-cache"
    assert _run(tmp_path, plain) == 1
    assert _run(tmp_path, compiled_cache_dir(pkg, base=str(tmp_path / "keyed"))) == 1
    (pkg / "helper.py").write_text(helper.format(2))
    # numba alone runs the stale kernel: the reason for the keyed cache
    assert _run(tmp_path, plain) == 1
    assert _run(tmp_path, compiled_cache_dir(pkg, base=str(tmp_path / "keyed"))) == 2
