"""The `python -m ics` command line writes the requested scene."""

import numpy as np
import pytest

from analysis.snapshot import read_snapshot
from ics.__main__ import main


def test_cli_writes_sound_wave(tmp_path):
    """sound_wave --N 8 --dims 3 --hdx 2 gives 512 particles with H = 2.208 * 2 / 8."""
    path = tmp_path / "ic.hdf5"
    assert main(["sound_wave", "--N", "8", "--dims", "3", "--hdx", "2", "-o", str(path)]) == 0
    snap = read_snapshot(path)
    assert len(snap["Masses"]) == 512 and snap["box_size"] == 1.0
    assert np.all(snap["SmoothingLength"] == pytest.approx(2.208 * 2 / 8, rel=1e-14))
    assert np.sum(snap["Masses"]) == pytest.approx(1.0, rel=1e-14)


def test_cli_kernel_option(tmp_path):
    """--kernel 3 (cubic spline) in 2D gives H = 1.778 * 1.5 dx (dx the mean spacing of the
    hexagonal lattice: 10 per row, 12 rows)."""
    path = tmp_path / "ic.hdf5"
    main(["shear_wave", "--N", "10", "--kernel", "3", "-o", str(path)])
    snap = read_snapshot(path)
    assert len(snap["Masses"]) == 120
    assert snap["SmoothingLength"][0] == pytest.approx(1.778 * 1.5 / np.sqrt(120), rel=1e-14)
