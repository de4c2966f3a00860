"""The comparison report reads in order: verdict, figures, tables, provenance; it flags runs
below a scene's validity limit or timed without their cores, warns of a loaded machine,
describes resumed runs whole, and carries no absolute path of the repository."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from benchmarks import report  # noqa: E402
from benchmarks.paths import REPO_ROOT  # noqa: E402

WORK = "/somewhere/else/checkout/benchmarks/results/runs/compare/x"
"""Where the runs ran: another checkout of the repository than this one."""


def run(label, method, error, cpu, wall, n=3600, ranks=2, command_tail=""):
    """One run record as benchmarks.compare writes it."""
    metrics = {"scene": "oscillating_droplet", "n_particles": n, "nranks": ranks, "steps": 100,
               "particle_updates": 100 * n, "wall_seconds": wall, "cpu_seconds": cpu,
               "updates_per_cpu_second": 100 * n / cpu, "period_rel_error": error, "max_rss_bytes": 2**20}
    return {"label": label, "slug": label.lower(), "method": method, "status": "ok", "error": "",
            "analysis_error": "", "reused": False, "metrics": metrics,
            "command": f"mpirun -np {ranks} {WORK}/bin/{method}/mfmsph {WORK}/{method}/params.txt{command_tail}",
            "params_text": f"InitCondFile {WORK}/ics/ic.hdf5\nOutputDir {REPO_ROOT}/benchmarks/results/runs/o\n"}


def record(tmp_path, load):
    """A comparison record of one oscillating-drop block with a figure."""
    fig_dir = tmp_path / "drop" / "figures"
    fig_dir.mkdir(parents=True)
    plt.plot([0, 1], [0, 1])
    plt.savefig(fig_dir / "f.png")
    plt.close()
    runs = [run("MFM", "mfm", 0.02, cpu=100.0, wall=51.0),
            run("SPH", "sph", -0.10, cpu=50.0, wall=50.0, command_tail=" 1"),  # got half its cores, resumed
            run("SPH small", "sph", 0.3, cpu=10.0, wall=5.0, n=2304)]
    block = {"scene": "oscillating_droplet", "name": "drop", "dims": 2, "tmax": 1.0, "kernel": 7, "nranks": 2,
             "surface_tension": True, "options": {}, "runs": runs, "scene_doc": "",
             "ics": [{"N": 60, "hdx": 1.5, "path": f"{WORK}/ics/ic.hdf5", "n_particles": 3600,
                      "smoothing_length": 0.1, "sha256": "0" * 64}],
             "builds": {"mfm": {"command": f"make -C {REPO_ROOT} CONFIG=build/bench/a/Config.sh",
                                "sha256": "1" * 64, "config_text": "HYDRO_MESHLESS_FINITE_MASS\n"}},
             "figures": [("A figure.", "drop/figures/f.png")], "run_figures": [],
             "tables": [("Scene table", ["a"], [[1.0]])]}
    return {"command": "python -m benchmarks compare x", "started": "today", "seconds": 12.0,
            "work_dir": WORK, "git": {"revision": "abc", "describe": "abc", "dirty": False, "changed": []},
            "machine": {"cores": 2, "load_average": load, "host": "h"}, "blocks": [block]}


def test_order_verdict_figures_tables_provenance(tmp_path):
    rec = record(tmp_path, [0.1, 0.2, 0.3])
    for text in (report.render_markdown(rec, str(tmp_path)), report.render_html(rec, str(tmp_path))):
        at = [text.index(word) for word in ("Verdict", "A figure.", "Cost (whole runs)", "Scene table",
                                            "Metrics (metrics.json", "Reproduce", "Revision and machine")]
        assert at == sorted(at)
        assert "Warning" not in text  # load 0.3 on 2 cores


def test_verdict_compares_runs_and_flags_them(tmp_path):
    header, rows = report.verdict_rows(record(tmp_path, [0.1, 0.2, 0.3]))
    by_run = {row[1]: dict(zip(header, row)) for row in rows}
    assert by_run["MFM"]["value"] == "+2.00 %" and by_run["MFM"]["verdict"].startswith("smallest error")
    assert by_run["SPH"]["verdict"] == "5x the error of MFM, at 0.5x its CPU seconds"
    assert by_run["MFM"]["flags"] is None  # 100 CPU s in 51 s on 2 ranks: 98 % of its cores
    assert "50 % of its cores" in by_run["SPH"]["flags"]
    assert "2304 particles" in by_run["SPH small"]["flags"] and "no period measurement" in by_run["SPH small"]["flags"]
    assert rows[0][0].startswith("oscillating_droplet: period error") and rows[1][0] == ""


def test_loaded_machine_warning_and_whole_runs(tmp_path):
    rec = record(tmp_path, [2.5, 2.1, 1.9])
    md = report.render_markdown(rec, str(tmp_path))
    assert "**Warning:** The machine was loaded" in md and "2.50, 2.10, 1.90" in md
    assert "params.txt` (run in parts: cut short and resumed" in md  # the fresh command, not `... 1`
    assert "the runs' whole wall time (every part) is 106 s" in md


def test_no_absolute_paths_of_the_repository(tmp_path):
    rec = record(tmp_path, [0.1, 0.2, 0.3])
    for text in (report.render_markdown(rec, str(tmp_path)), report.render_html(rec, str(tmp_path))):
        assert REPO_ROOT not in text and "/somewhere/else/checkout" not in text
        assert "benchmarks/results/runs/compare/x/ics/ic.hdf5" in text and "make -C . CONFIG=" in text
    assert "data:image/png;base64," in report.render_html(rec, str(tmp_path))


def test_kinetic_energy_caption_names_the_peak_and_its_cause(tmp_path):
    """A drop whose kinetic energy rises above its start gets the peak and the explanation in the
    caption; the KH jet's figure is in ms."""
    out = tmp_path / "out"
    out.mkdir()
    rows = "".join(f"{k} {t} 0.001 1 0 0 0 {e} 0\n" for k, (t, e) in enumerate([(0.0, 1.0), (0.004, 2.5), (0.05, 0.1)]))
    (out / "conservation.txt").write_text("# step time dt mass momentum_x momentum_y momentum_z kinetic_energy "
                                          "sum_m_abs_u\n" + rows)
    caption, _ = report.fig_kinetic_energy([("MFM", str(out), {"scene": "oscillating_droplet"})],
                                           str(tmp_path / "ke.png"))
    assert "MFM: 2.5 E_kin(0) at t = 0.004" in caption and "staircase interface" in caption
    caption, _ = report.fig_kinetic_energy([("MFM", str(out), {"scene": "kh_jet"})], str(tmp_path / "ke2.png"))
    assert "in ms" in caption and "staircase" not in caption and "at t = 4" in caption


def test_load_warning_reads_the_last_minute():
    """The warning follows the 1-minute load per core: a busy quarter hour that ended before the
    runs (high 5- and 15-minute averages) does not raise it; a loaded last minute does."""
    from benchmarks.report_tables import load_warning
    quiet_now = {"machine": {"load_average": [1.1, 1.7, 2.4], "cores": 2}}
    busy_now = {"machine": {"load_average": [2.6, 1.7, 1.2], "cores": 2}}
    assert load_warning(quiet_now) == ""
    assert "2.60" in load_warning(busy_now) and "over the last minute" in load_warning(busy_now)
