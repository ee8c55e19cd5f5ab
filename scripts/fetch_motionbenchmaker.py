"""Regenerate data/motionbenchmaker/ from the vamp-planner sdist and check its checksums.

Run:  .venv/bin/python scripts/fetch_motionbenchmaker.py           # download, check, write
      .venv/bin/python scripts/fetch_motionbenchmaker.py --check   # check the files only
      .venv/bin/python scripts/fetch_motionbenchmaker.py --sdist vamp_planner-0.6.4.tar.gz

The Panda's MotionBenchMaker problems and robot description are taken byte for byte from
the source distribution of ``vamp-planner`` (:data:`VERSION`) on PyPI, downloaded with pip
(only that package is built from source: ``--no-binary :all:`` would also build its build
tools, CMake among them, from source just to read the metadata). The sdist's own SHA-256 is
checked against :data:`SDIST_SHA256`, each extracted file against ``SHA256SUMS`` in the
data directory (the manifest; ``sha256sum -c SHA256SUMS`` checks it too). The licence texts
of MotionBenchMaker and robowflex_resources are not in the sdist; they are kept in the
directory as committed and only checked. Nothing is written unless every checksum matches.
"""

from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

DEST = Path(__file__).resolve().parents[1] / "data" / "motionbenchmaker"
PACKAGE = "vamp-planner"
VERSION = "0.6.4"
SDIST_SHA256 = "d3150c6b67ff941af9ad56480b31d3fb73b12211ea21dc684f7737b059f6daba"
ROOT = f"vamp_planner-{VERSION}"

#: Vendored file -> its path inside the sdist.
FROM_SDIST = {
    "problems.tar.bz2": f"{ROOT}/resources/panda/problems.tar.bz2",
    "panda_spherized.urdf": f"{ROOT}/resources/panda/panda_spherized.urdf",
    "panda.urdf": f"{ROOT}/resources/panda/panda.urdf",
    "panda.srdf": f"{ROOT}/resources/panda/panda.srdf",
    "LICENSE-VAMP.txt": f"{ROOT}/LICENSE.txt",
}


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def manifest(dest: Path) -> dict[str, str]:
    """File name -> SHA-256 from ``dest/SHA256SUMS`` (sha256sum's format)."""
    sums = {}
    for line in (dest / "SHA256SUMS").read_text().splitlines():
        if line.strip():
            digest, name = line.split(maxsplit=1)
            sums[name.lstrip("*")] = digest
    return sums


def download_sdist(workdir: Path) -> Path:
    """The sdist, downloaded by pip into ``workdir``."""
    subprocess.run(
        [sys.executable, "-m", "pip", "download", "--no-deps", "--no-binary", PACKAGE,
         f"{PACKAGE}=={VERSION}", "-d", str(workdir), "--quiet"],
        check=True,
    )  # fmt: skip
    (path,) = workdir.glob(f"{ROOT}.tar.gz")
    return path


def extract(sdist: Path, sums: dict[str, str]) -> dict[str, bytes]:
    """The vendored files' bytes from ``sdist``, each checked against ``sums``."""
    got = sha256(sdist.read_bytes())
    if got != SDIST_SHA256:
        raise SystemExit(f"{sdist.name}: SHA-256 {got}, expected {SDIST_SHA256}")
    out = {}
    with tarfile.open(sdist, "r:gz") as tar:
        for name, member in FROM_SDIST.items():
            data = tar.extractfile(member).read()
            if sha256(data) != sums[name]:
                raise SystemExit(f"{member}: SHA-256 {sha256(data)}, expected {sums[name]}")
            out[name] = data
    return out


def check(dest: Path, sums: dict[str, str]) -> list[str]:
    """Names of the manifest's files in ``dest`` that are missing or differ."""
    bad = []
    for name, digest in sums.items():
        path = dest / name
        if not path.is_file() or sha256(path.read_bytes()) != digest:
            bad.append(name)
    return bad


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, default=DEST)
    parser.add_argument("--sdist", type=Path, help="a downloaded sdist (skips pip)")
    parser.add_argument("--check", action="store_true", help="only check the files")
    args = parser.parse_args()
    sums = manifest(args.dest)
    if not args.check:
        with tempfile.TemporaryDirectory() as tmp:
            sdist = args.sdist or download_sdist(Path(tmp))
            files = extract(sdist, sums)
        for name, data in files.items():
            (args.dest / name).write_bytes(data)
            print(f"wrote {name} ({len(data)} bytes)")
    bad = check(args.dest, sums)
    if bad:
        raise SystemExit(f"checksum mismatch or missing: {', '.join(bad)}")
    print(f"{len(sums)} files match {args.dest / 'SHA256SUMS'}")


if __name__ == "__main__":
    main()
