"""Shared fixtures: the vendored real captures and the `pushgrasp` CLI to compare with.

ctest sets PYTHONPATH to the module's folder in the build tree, PUSHGRASP_CLI to the CLI built
beside it and PUSHGRASP_REAL_DATA_DIR to data/real; run by hand, data/real is found from here.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("PUSHGRASP_REAL_DATA_DIR", REPO / "data" / "real"))
GRABBER = DATA / "pcl" / "grabber_sequences"
FRAMES = sorted(p.name[: -len("_depth.tiff")] for p in (GRABBER / "tiff").glob("*_depth.tiff"))


def grabber_files(frame):
    """(depth TIFF, organized PCD, grabber XML) of one frame of the vendored PCL sequence."""
    return (
        GRABBER / "tiff" / f"{frame}_depth.tiff",
        GRABBER / "pcd" / f"{frame}.pcd",
        GRABBER / "intrinsics" / f"{frame}.xml",
    )


@pytest.fixture(scope="session")
def cli():
    """Runs `pushgrasp <args>` and returns its stdout; skips when the CLI is not built."""
    path = os.environ.get("PUSHGRASP_CLI", str(REPO / "build" / "release" / "apps" / "pushgrasp"))
    if not Path(path).is_file():
        pytest.skip(f"the pushgrasp CLI is not built ({path})")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_detect(cli):
    """`pushgrasp detect ... --json` as a dict."""
    return lambda *args: json.loads(cli("detect", *args, "--json"))
