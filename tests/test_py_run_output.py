"""Readers of a run's logs and the conservation drifts, on hand-written files."""

import json

import numpy as np
import pytest

from analysis.conservation import mass_drift, momentum_drift
from analysis.snapshot import list_snapshots, read_conservation, read_summary

HEADER = "# step time dt mass momentum_x momentum_y momentum_z kinetic_energy sum_m_abs_u\n"


def write_conservation(outdir, rows):
    """Write conservation.txt with the README header and the given rows."""
    text = HEADER + "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in rows)
    (outdir / "conservation.txt").write_text(text)


def test_conservation_columns_and_drifts(tmp_path):
    """Columns are named by the header; drifts are max relative mass and momentum changes."""
    rows = [[0, 0.0, 0.1, 2.0, 1.0, 0.0, 0.0, 0.5, 4.0],
            [1, 0.1, 0.1, 2.0 + 2e-12, 1.0 + 3e-9, 4e-9, 0.0, 0.5, 4.0],
            [2, 0.2, 0.1, 2.0 - 1e-12, 1.0, 0.0, 0.0, 0.5, 4.0]]
    write_conservation(tmp_path, rows)
    table = read_conservation(tmp_path)
    assert list(table) == HEADER[1:].split()
    assert np.array_equal(table["step"], [0, 1, 2])
    assert mass_drift(table) == pytest.approx(1e-12, rel=1e-3)
    assert momentum_drift(table) == pytest.approx(5e-9 / 4.0, rel=1e-6)


def test_summary_and_snapshot_order(tmp_path):
    """run_summary.json is read as written; snapshots are listed by number, not by name."""
    (tmp_path / "run_summary.json").write_text(json.dumps({"status": "ok", "steps": 7}))
    for i in (10, 2, 0):
        (tmp_path / f"snapshot_{i:03d}.hdf5").write_bytes(b"")
    (tmp_path / "snapshot_x.hdf5").write_bytes(b"")
    assert read_summary(tmp_path) == {"status": "ok", "steps": 7}
    names = [p.rsplit("/", 1)[1] for p in list_snapshots(tmp_path)]
    assert names == ["snapshot_000.hdf5", "snapshot_002.hdf5", "snapshot_010.hdf5"]
