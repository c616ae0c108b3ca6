"""Shared fixtures: the presets, the repository and the command-line binary."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

import axisym

REPO = Path(__file__).resolve().parents[4]

#: Every preset and its clustering, as in crates/axisym/tests/presets.rs.
EXPECTED = [
    ("tau-triangular", "3/2/1"),
    ("tau-quadrilateral", "3/2/1"),
    ("tau-parallel", "3/2/1"),
    ("symmetric-parallel", "2/2/2"),
    ("symmetric-quadrilateral", "2/2/2"),
    ("symmetric-triangular", "2/2/2"),
    ("triangular-411-a", "4/1/1"),
    ("triangular-411-b", "4/1/1"),
]
NAMES = [name for name, _ in EXPECTED]


@pytest.fixture(scope="session", params=NAMES)
def preset(request) -> axisym.Manipulator:
    """Each preset in turn."""
    return axisym.Manipulator.preset(request.param)


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `axisym` binary: $AXISYM_CLI, else target/release/axisym, built
    with cargo if needed (a no-op when .ci/run has built it)."""
    given = os.environ.get("AXISYM_CLI")
    if given:
        return Path(given)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "axisym-cli"],
        cwd=REPO,
        check=True,
    )
    binary = target / "release" / "axisym"
    assert binary.is_file(), binary
    return binary
