"""Build and run the C unit tests (tests/unit/*.c) of every test configuration.

Each unit-test program prints one line per check (measured value and bound) and
exits non-zero if any check failed; here each program is one pytest case."""

import pathlib
import subprocess

import pytest

from tests.cbuild import REPO, build_unit_tests, all_configs

CASES = [(cfg, exe) for cfg in all_configs() for exe in build_unit_tests(cfg)]


@pytest.mark.parametrize("cfg,exe", CASES, ids=[f"{c.stem}:{pathlib.Path(e).name}" for c, e in CASES])
def test_unit(cfg, exe):
    """The unit-test program passes all its checks."""
    proc = subprocess.run([exe], cwd=REPO, capture_output=True, text=True, timeout=600)
    print(proc.stdout)
    assert proc.returncode == 0, f"{exe} ({cfg.name}) failed:\n{proc.stdout}\n{proc.stderr}"
