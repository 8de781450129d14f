"""pip install --no-build-isolation . (issue 7), offline, into a fresh
virtual environment with Debian's packages (numpy, setuptools) visible; the
module built in this build folder (RANGEBREP_BUILD_DIR) is reused, so the
test checks the packaging, not a second build of the library."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("RANGEBREP_SOURCE_DIR",
                             Path(__file__).resolve().parents[2]))
BUILD = os.environ.get("RANGEBREP_BUILD_DIR")


@pytest.mark.skipif(BUILD is None, reason="RANGEBREP_BUILD_DIR is not set "
                    "(CTest sets it): no build folder to install from")
def test_pip_installs_the_module_offline(tmp_path):
    # A copy of the checkout: pip builds in the tree it is given.
    source = tmp_path / "src"
    shutil.copytree(SOURCE, source, ignore=shutil.ignore_patterns(
        "build*", ".git", "out", "*.tmp-*"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages",
                    str(venv)], check=True)
    python = str(venv / "bin" / "python")
    environment = dict(os.environ, RANGEBREP_BUILD_DIR=BUILD,
                       PIP_NO_INDEX="1", PYTHONPATH="")
    install = subprocess.run(
        [python, "-m", "pip", "install", "--no-build-isolation",
         "--no-index", "--no-deps", str(source)],
        capture_output=True, text=True, env=environment)
    assert install.returncode == 0, install.stdout + install.stderr
    check = subprocess.run(
        [python, "-c", "import rangebrep, numpy as np; "
         "print(rangebrep.__file__); "
         "d = np.tile(10000 + 12 * np.minimum(np.arange(64), "
         "63 - np.arange(64)), (64, 1)); "
         "c = dict(model='orthographic', width=64, height=64, cx=31.5, "
         "cy=31.5, pixel_size=1.0, depth_scale=0.05); "
         "print(len(rangebrep.reconstruct(d, c).faces))"],
        capture_output=True, text=True, env=environment, cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    where, faces = check.stdout.split()
    assert where.startswith(str(venv)), where
    assert faces == "2"
