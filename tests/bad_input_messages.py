"""Print, as a Markdown table, what the binary says to each bad input and run-time fault that
the tests check (tests/test_engine_bad_ic.py, tests/test_engine_errors.py): the exit status
and the first line of stderr. For issue and release notes; the assertions are in the tests.

    python -m tests.bad_input_messages
"""

import pathlib
import re
import tempfile


from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, run_case
from tests.test_engine_bad_ic import CASES, PHASE, bad_ic, good_ic
from tests.test_engine_neighbours import random_particles


def first_error_line(proc):
    """The first line of a run's stderr that is the binary's, not mpirun's."""
    lines = [ln for ln in proc.stderr.splitlines()
             if ln.strip() and "mpirun" not in ln.lower() and not ln.startswith("---") and "MPI_ABORT" not in ln]
    return lines[0] if lines else "(no stderr)"


def run_ic(folder, ic, nranks=2):
    """Run the 2D SPH binary on IC file `ic` from `folder`; return the process."""
    par = folder / "params.txt"
    par.write_text(params_text(folder / "out", ic, 0.01, 0.01, PHASE))
    return mpirun(nranks, binary("sph2d"), par, timeout=300)


def bad_ic_rows(root):
    """One row per bad IC of tests/test_engine_bad_ic.py, then a truncated and a non-HDF5 file."""
    rows = []
    for case in sorted(CASES):
        folder = root / case.replace(" ", "_")
        folder.mkdir()
        ic = folder / "ic.hdf5"
        bad_ic(ic, case)
        rows.append((f"IC: {case}", run_ic(folder, ic)))
    for name, spoil in (("truncated file", lambda data: data[: len(data) // 2]),
                        ("not an HDF5 file", lambda data: b"not hdf5 at all\n")):
        folder = root / name.replace(" ", "_")
        folder.mkdir()
        ic = folder / "ic.hdf5"
        good_ic(ic)
        ic.write_bytes(spoil(ic.read_bytes()))
        rows.append((f"IC: {name}", run_ic(folder, ic, nranks=1)))
    return rows


def parameter_and_fault_rows(root):
    """Parameter-file errors, build/IC mismatches, time-line refusals and the run-time failures."""
    rows = [("params: file missing", mpirun(1, binary("sph2d"), root / "nope.txt", timeout=60))]
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    cases = [("params: bad value (CourantFac fast)", "sph2d", pos, dict(CourantFac="fast")),
             ("params: out of range (CourantFac 1.5)", "sph2d", pos, dict(CourantFac=1.5)),
             ("params: unknown tag", "sph2d", pos, dict(TimeLimitCPUU=1)),
             ("params: SurfaceTensionCoeff in a build without it", "sph2d", pos, dict(SurfaceTensionCoeff=1)),
             ("run: time step below MinSizeTimestep", "sph2d", pos,
              dict(tmax=0.1, dt_snap=0.01, MinSizeTimestep=0.5)),
             ("run: EOS overflow (reference density 1e-7, gamma 100)", "sph2d", pos,
              dict(tmax=0.1, dt_snap=0.01, phases=[(1e-7, 10.0, 100.0, 0.01)])),
             ("IC: 2D IC in a 3D build", "sph3d", pos, {}),
             ("params: number below the double range (BoxSize 1e-310)", "sph2d", pos, dict(BoxSize="1e-310")),
             ("params: empty list entry (PhaseSoundSpeed 10,)", "sph2d", pos, dict(PhaseSoundSpeed="10,")),
             ("params: 1e6 snapshots (TimeBetSnapshot 1e-6 over 1)", "sph2d", pos, dict(tmax=1.0, dt_snap=1e-6)),
             ("run: step below the spacing of doubles (TimeBegin 1e12)", "sph2d", pos,
              dict(TimeBegin=1e12, tmax=1e12 + 10, dt_snap=1.0, phases=[(1.0, 1000.0, 1.0, 0.01)])),
             ("run: step collapses (viscosity 1e299, MinSizeTimestep 0)", "sph2d", pos,
              dict(tmax=0.05, dt_snap=0.01, phases=[(1.0, 10.0, 1.0, 1e299)]))]
    flat = pos.copy()
    flat[:, 2] = 0.5
    cases.append(("IC: 3D IC in a 2D build", "sph2d", flat, {}))
    for k, (what, config, where, extra) in enumerate(cases):
        proc, _ = run_case(root / f"case{k}", config, where, vel, mass, phase, H, **extra)
        rows.append((what, proc))
    return rows


def main():
    """Run every case in a temporary folder and print the table."""
    root = pathlib.Path(tempfile.mkdtemp())
    rows = bad_ic_rows(root) + parameter_and_fault_rows(root)
    print("| input or fault | exit | first line of stderr |\n|---|---|---|")
    for what, proc in rows:
        print(f"| {what} | {proc.returncode} | `{re.sub(re.escape(str(root)), '…', first_error_line(proc))}` |")


if __name__ == "__main__":
    main()
