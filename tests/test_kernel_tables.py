"""One source for the kernel table: ics/kernels.py must hold the engine's numbers (src/kernel.h).

A small C program (tests/tools/kernel_table.c) prints the engine's normalisation C_d,
gamma_K = H/h and the shape w(q), dw/dq of every kernel in 2D and 3D; the Python module's
values must agree to round-off."""

import json
import shutil
import subprocess

import numpy as np
import pytest

from ics import kernels

from .cbuild import CONFIG_DIR, REPO, build_dir

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")


def engine_table(tmp_path):
    """The engine's kernel table as the C program prints it."""
    config = CONFIG_DIR / "sph2d.sh"
    build = build_dir(config)
    subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", f"{build.relative_to(REPO)}/config.h"],
                   check=True, capture_output=True, text=True)
    exe = tmp_path / "kernel_table"
    subprocess.run(["mpicc", "-std=c11", "-D_DEFAULT_SOURCE", f"-I{build}", f"-I{REPO / 'src'}", f"-I{REPO}",
                    str(REPO / "tests" / "tools" / "kernel_table.c"), "-o", str(exe), "-lm"],
                   check=True, capture_output=True, text=True)
    return json.loads(subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout)


def test_python_kernels_match_the_engine(tmp_path):
    """C_d, gamma_K, w and dw/dq of every kernel and dimension agree to 1e-14."""
    rows = engine_table(tmp_path)
    assert len(rows) == 8
    for row in rows:
        k, d = row["kernel"], row["dims"]
        assert kernels.NORMALISATION[k][d] == pytest.approx(row["norm"], rel=1e-14)
        assert kernels.support_over_h(k, d) == pytest.approx(row["gamma"], rel=1e-14)
        q = np.asarray(row["q"])
        assert np.allclose(kernels.shape(k, q), row["w"], rtol=1e-13, atol=1e-15)
        assert np.allclose(kernels.shape_derivative(k, q), row["dw"], rtol=1e-13, atol=1e-15)
