"""Every command line spells its options the same way, answers --help, and refuses bad values
with a message naming the option instead of a traceback (issue #19, item 5).

Nothing here runs a simulation but two one-step engine runs (the InitCondFile convention);
the analysis cases read IC files written into a run folder's layout.
"""

import contextlib
import io
import json
import subprocess

import numpy as np
import pytest

import analysis.__main__ as analysis_cli
import benchmarks.__main__ as benchmarks_cli
import ics.__main__ as ics_cli
from ics.gizmo_hdf5 import write_ic, write_particles
from benchmarks.scenes import sound_wave
from tests.cbuild import CONFIG_DIR, REPO, build_exec, mpirun
from tests.engine_run import params_text

ENGINE_COMMANDS = ("run", "compare", "sweep", "tradeoff", "stability")
"""benchmarks commands that run the engine with a choice of methods."""


def parse(argv):
    """Parse a benchmarks command line; return (args, None) or (None, (exit code, stderr))."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            return benchmarks_cli.build_parser().parse_args(argv), None
        except SystemExit as stop:
            return None, (stop.code, err.getvalue())


def first_args(command):
    """The positional arguments a command needs before its options."""
    return {"run": ["sound_wave"], "sweep": ["oscillating_droplet"]}.get(command, [])


def methods_of(command, args):
    """The parsed methods of a command (sweep keeps its historical dest 'method')."""
    return args.method if command in ("run", "sweep") else args.methods


@pytest.mark.parametrize("command", ENGINE_COMMANDS)
@pytest.mark.parametrize("flag", ["--methods", "--method"])
def test_methods_flag_has_one_meaning_in_every_command(command, flag):
    """--methods and --method are the same option everywhere (run takes exactly one method)."""
    value = "sph" if command == "run" else "sph,mfm"
    args, failure = parse([command, *first_args(command), flag, value])
    assert failure is None, failure
    assert methods_of(command, args) == value


@pytest.mark.parametrize("command", ENGINE_COMMANDS)
def test_empty_or_unknown_methods_are_refused_naming_the_option(command):
    """compare --methods "" used to end in an IndexError; now every command says what is wrong."""
    for value, words in (("", "no method given"), (",", "no method given"), ("mfm,xyz", "unknown method 'xyz'")):
        args, failure = parse([command, *first_args(command), "--methods", value])
        assert args is None and failure[0] == 2
        assert "--methods" in failure[1] and words in failure[1], failure[1]


def test_run_takes_one_method():
    """run builds one binary: a list is refused with a pointer to compare."""
    _, failure = parse(["run", "sound_wave", "--method", "mfm,sph"])
    assert failure[0] == 2 and "run takes one method" in failure[1]


@pytest.mark.parametrize("command", ENGINE_COMMANDS)
@pytest.mark.parametrize("value", ["0", "-2", "two"])
def test_np_below_one_is_refused(command, value):
    """--np 0 (or negative, or not a number) stops at parsing with a message naming --np."""
    _, failure = parse([command, *first_args(command), "--methods", "sph", "--np", value])
    assert failure[0] == 2 and "argument --np" in failure[1], failure[1]
    args, failure = parse([command, *first_args(command), "--methods", "sph", "--np", "3"])
    assert failure is None and args.nranks == 3


def test_run_is_quiet_about_the_metrics_unless_verbose():
    """--verbose exists on run and compare; off by default."""
    for command in ("run", "compare"):
        args, _ = parse([command, *first_args(command), "--methods", "sph"])
        assert args.verbose is False
        args, _ = parse([command, *first_args(command), "--methods", "sph", "--verbose"])
        assert args.verbose is True


def help_text(main, argv):
    """Run a Python entry point's main with argv; return (exit code, stdout)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as stop:
            code = stop.code
    return code, out.getvalue()


@pytest.mark.parametrize("main,argv,words", [
    (ics_cli.main, ["--help"], "--hdx"),
    (analysis_cli.main, ["--help"], "run folder"),
    (analysis_cli.main, ["oscillating_droplet", "--help"], "--sigma"),
    (analysis_cli.main, ["kh_jet", "--help"], "--dims"),
    (benchmarks_cli.main, ["--help"], "compare"),
    *[(benchmarks_cli.main, [c, "--help"], "--np") for c in ENGINE_COMMANDS],
    (benchmarks_cli.main, ["perf", "--help"], "--quick"),
])
def test_every_python_entry_point_has_help(main, argv, words):
    """--help prints the options (on stdout) and exits 0."""
    code, text = help_text(main, argv)
    assert code == 0 and words in text and "usage:" in text


def test_ics_names_hdx_when_it_is_zero(capsys):
    """--hdx 0 used to fail later, naming the masses; now argparse names --hdx."""
    with pytest.raises(SystemExit) as stop:
        ics_cli.main(["kh_jet", "--hdx", "0", "-o", "unused.hdf5"])
    assert stop.value.code == 2 and "argument --hdx: must be positive" in capsys.readouterr().err


def sound_wave_run_folder(folder, a=1.0):
    """A run folder laid out as `benchmarks run` leaves it: params.txt, output/snapshot_000.hdf5
    (the sound wave's IC at t = 0, so its L1 error against the linear solution is ~0)."""
    (folder / "output").mkdir(parents=True)
    write_particles(folder / "output" / "snapshot_000.hdf5", sound_wave.make(16, 2, 1.5, 7))
    (folder / "params.txt").write_text(f"PhaseSoundSpeed {a}\nBoxSize 1.0\n")
    return folder


@pytest.mark.parametrize("which", ["run folder", "output folder"])
def test_analysis_accepts_the_run_folder_or_its_output(tmp_path, capsys, which):
    """python -m analysis SCENE RUN_DIR reads the snapshots either way and prints the metrics."""
    run = sound_wave_run_folder(tmp_path / "run")
    code = analysis_cli.main(["sound_wave", str(run if which == "run folder" else run / "output")])
    out = capsys.readouterr().out
    assert code == 0
    metrics = json.loads(out)
    assert metrics["time"] == 0.0 and metrics["l1_error"] < 1e-12  # the IC is the linear solution at t = 0


def test_analysis_takes_constants_from_the_runs_params(tmp_path, capsys):
    """The run's PhaseSoundSpeed is the sound speed the analysis uses (a wrong one gives an error ~ 1);
    an option on the command line wins."""
    run = sound_wave_run_folder(tmp_path / "run", a=2.0)  # the IC's wave has a = 1
    assert analysis_cli.defaults("sound_wave", str(run / "output"), []) == ["--a", "2.0"]
    assert analysis_cli.defaults("sound_wave", str(run / "output"), ["--a", "1"]) == []
    assert analysis_cli.main(["sound_wave", str(run)]) == 0
    assert json.loads(capsys.readouterr().out)["l1_error"] > 0.1  # measured against a = 2
    assert analysis_cli.main(["sound_wave", str(run), "--a", "1"]) == 0
    assert json.loads(capsys.readouterr().out)["l1_error"] < 1e-12


@pytest.mark.parametrize("scene", sorted(analysis_cli.SCENES))
def test_analysis_errors_are_messages_not_tracebacks(tmp_path, capsys, scene):
    """Every scene, the droplets included: a folder without snapshots, and one whose snapshots do
    not suit the scene, end with exit 1 and one line naming the folder."""
    code = analysis_cli.main([scene, str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and str(tmp_path) in err and "no snapshot_NNN.hdf5" in err
    assert "Traceback" not in err


def test_droplet_scenes_dispatch_with_run_defaults(tmp_path):
    """The droplet scenes reach their analyses with sigma, densities and dims of the run."""
    run = tmp_path / "run"
    (run / "output").mkdir(parents=True)
    pos = np.zeros((4, 3))
    pos[:, 0] = [0.1, 0.3, 0.5, 0.7]
    write_ic(run / "output" / "snapshot_000.hdf5", pos, np.zeros((4, 3)), np.ones(4), np.zeros(4, int),
             np.full(4, 0.1), 1.0)
    (run / "params.txt").write_text("SurfaceTensionCoeff 10\nPhaseReferenceDensity 1.0,0.001\n")
    extra = analysis_cli.defaults("oscillating_droplet", str(run / "output"), [])
    assert extra[:6:2] == ["--sigma", "--rho-drop", "--rho-outer"]
    assert [float(v) for v in extra[1:6:2]] == [10.0, 1.0, 0.001]
    assert analysis_cli.defaults("square_droplet", str(run / "output"), ["--sigma=3"]) == []


@pytest.fixture(scope="module")
def engine():
    """The sph2d test build of this worktree's sources."""
    return build_exec(CONFIG_DIR / "sph2d.sh", REPO / "build" / "test_cli" / "sph2d" / "mfmsph")


@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_engine_help_prints_usage_and_exits_0(engine, flag):
    """mfmsph --help is not taken for a parameter file's name."""
    proc = subprocess.run([str(engine), flag], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "usage:" in proc.stdout and "RestartFlag" in proc.stdout
    bad = subprocess.run([str(engine)], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "usage:" in bad.stderr


@pytest.mark.parametrize("name", ["ic", "ic.hdf5"])
def test_init_cond_file_with_or_without_hdf5(tmp_path, engine, name):
    """GIZMO's convention: InitCondFile 'ic' reads ic.hdf5 when 'ic' does not exist."""
    n = 8
    g = (np.arange(n) + 0.5) / n
    x, y = np.meshgrid(g, g, indexing="ij")
    pos = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    write_ic(tmp_path / "ic.hdf5", pos, np.zeros_like(pos), np.full(n * n, 1.0 / n**2), np.zeros(n * n, int),
             np.full(n * n, 3.3 / n), 1.0)
    par = tmp_path / "params.txt"
    par.write_text(params_text(tmp_path / "out", tmp_path / name, 1e-6, 1e-6, [(1.0, 10.0, 1.0, 0.01)]))
    proc = mpirun(1, engine, par, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"from {tmp_path / 'ic.hdf5'}" in proc.stdout
    missing = tmp_path / "params_missing.txt"
    missing.write_text(params_text(tmp_path / "out2", tmp_path / "nothing", 1e-6, 1e-6, [(1.0, 10.0, 1.0, 0.01)]))
    proc = mpirun(1, engine, missing, timeout=120)
    assert proc.returncode == 1 and str(tmp_path / "nothing") in proc.stderr
