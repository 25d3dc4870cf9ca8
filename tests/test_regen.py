"""The regenerated files are current: ``python tools/regen.py --check TARGET`` exits 0."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO


@pytest.mark.parametrize("target", ["schemas", "encodings", "pictures"])
def test_regenerated_files_are_current(target: str):
    done = subprocess.run([sys.executable, str(REPO / "tools" / "regen.py"), "--check", target],
                          capture_output=True, text=True, cwd=REPO)
    assert done.returncode == 0, done.stdout + done.stderr
