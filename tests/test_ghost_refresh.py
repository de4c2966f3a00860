"""Ghost refreshes send only the fields a force computation may change (enum particle_fields,
src/particles.h); position, velocities, acceleration, mass, ID and phase are taken as fixed from
the ghosts' build to the force loop. With MFMSPH_CHECK_GHOST_FIELDS=1 the engine checks that claim
after every such refresh, on every periodic image of a rank's own particles (src/domain.c), and
stops naming the field that changed: here each method, module and time-step scheme runs a few
steps under the check, one rank and two (where a rank's images and the other rank's records
meet), the smoothing-length iteration and the walls' state loop included. That the check finds a
changed field is tests/unit/common_ghost_fields.c's."""

import pytest

from tests.engine_run import run_case
from tests.test_engine_ranks import PHASES, disordered_flow
from tests.test_walls import channel_case

CASES = [  # (configuration, extra parameters)
    ("sph2d", {}),
    ("mfm2d", {}),
    ("mfm2d", {"DesNumNgb": 20}),  # the smoothing-length iteration refreshes H between its passes
    ("st_mfm2d", {"SurfaceTensionCoeff": 0.01}),
    ("st_sph2d", {"SurfaceTensionCoeff": 0.01}),
    ("mfm2d_tb", {}),
    ("sph2d_tb", {}),
]


@pytest.fixture
def check_fields(monkeypatch):
    monkeypatch.setenv("MFMSPH_CHECK_GHOST_FIELDS", "1")


@pytest.mark.parametrize("nranks", [1, 2])
@pytest.mark.parametrize("config,extra", CASES, ids=[f"{c}{'-' + next(iter(e)) if e else ''}" for c, e in CASES])
def test_refresh_leaves_out_only_fixed_fields(tmp_path, check_fields, config, extra, nranks):
    pos, vel, mass, phase, H = disordered_flow(n_side=24)
    proc, out = run_case(tmp_path, config, pos, vel, mass, phase, H, nranks=nranks, tmax=0.01, phases=PHASES,
                         BackgroundPressure=10.0, **extra)
    assert proc.returncode == 0 and "ghost refresh" not in proc.stderr, proc.stderr + proc.stdout
    assert (out / "run_summary.json").exists()


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_refresh_after_the_walls_state(tmp_path, check_fields, method):
    """The walls' state loop changes a wall particle's velocity and phase: its refresh sends every
    field, and the gradient loop's refresh after it leaves them out."""
    proc, out, _ = channel_case(tmp_path, method, 12, 0.02, g=(0.0, -1.0))
    assert "ghost refresh" not in proc.stderr, proc.stderr
