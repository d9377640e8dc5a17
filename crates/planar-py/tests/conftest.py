"""Shared fixtures of the Python package's tests: the repository's configs
and, where built, the `planar` binary whose answers the package must give.

The binary is `$PLANAR_BIN`, else the newer of target/release/planar
and target/debug/planar of the repository; tests comparing with it are skipped
when there is none (`cargo build -p planar-cli` makes one).
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
CONFIGS = ROOT / "configs"


def planar_bin():
    """The path of the `planar` binary, or None."""
    given = os.environ.get("PLANAR_BIN")
    if given:
        return pathlib.Path(given)
    built = [ROOT / "target" / p / "planar" for p in ("release", "debug")]
    built = [p for p in built if p.exists()]
    # The newer of the two: the one built from the code at hand.
    return max(built, key=lambda p: p.stat().st_mtime, default=None)


@pytest.fixture
def cli():
    """Runs `planar ARGS...`: returns (exit code, stdout, stderr)."""
    path = planar_bin()
    if path is None:
        pytest.skip("no planar binary (cargo build -p planar-cli, or set PLANAR_BIN)")

    def run(*args, stdin=None):
        done = subprocess.run(
            [str(path), *map(str, args)],
            input=stdin,
            capture_output=True,
            text=True,
            timeout=300,
        )
        return done.returncode, done.stdout, done.stderr

    return run


@pytest.fixture
def robots():
    return CONFIGS / "robots"


@pytest.fixture
def scenes():
    return CONFIGS / "scenes"
