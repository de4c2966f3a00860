"""Committed reports carry no machine paths (#19, #18): every JSON, Markdown and HTML file under
benchmarks/results (the git-ignored runs/ aside) writes its paths relative to the repository root
or to its own folder, and the writers make them so."""

import json
import os
import sys

from benchmarks.paths import REPO_ROOT, RESULTS_DIR, absolute_paths, checkout_roots, portable_json, strip_roots


def report_files():
    """The JSON, Markdown and HTML files under benchmarks/results, outside its runs/ folder."""
    for root, dirs, files in os.walk(RESULTS_DIR):
        if root == RESULTS_DIR:
            dirs[:] = [d for d in dirs if d != "runs"]
        for name in files:
            if name.endswith((".json", ".md", ".html")):
                yield os.path.join(root, name)


def test_the_path_finder_finds_paths_and_nothing_else():
    """Absolute paths after a space, quote, '=' or '(' are found; units, URLs and embedded figures are not."""
    text = ('make -C /work/main CONFIG=/srv/x/build/Config.sh "/tmp/a.json" (/home/u/run) '
            '2.7e4 /s, kg/m^3, m/s, https://example.org/a/b, data:image/png;base64,AB/work/xyz==')
    assert absolute_paths(text) == ["/work/main", "/srv/x/build/Config.sh", "/tmp/a.json", "/home/u/run"]


def test_committed_reports_hold_no_absolute_paths():
    """No file of a committed result names a folder of the machine it was made on."""
    found = {}
    for path in report_files():
        with open(path, errors="replace") as f:
            paths = absolute_paths(f.read())
        if paths:
            found[os.path.relpath(path, REPO_ROOT)] = sorted(set(paths))[:3]
    assert not found, found


def test_roots_of_this_and_other_checkouts_are_stripped():
    """A record made in another checkout (its runs under that checkout's benchmarks/results) and
    in this one reads relative to the repository root; a report outside the repository relative
    to its folder."""
    other = "/elsewhere/clone"
    record = {"work_dir": f"{other}/benchmarks/results/runs/compare/x",
              "runs": [{"command": f"mpirun -np 1 {other}/benchmarks/results/runs/compare/x/bin/mfmsph params.txt",
                        "build": f"make -C {REPO_ROOT} CONFIG={REPO_ROOT}/build/bench/ab/Config.sh"}]}
    clean = portable_json(record)
    assert clean["work_dir"] == "benchmarks/results/runs/compare/x"
    assert clean["runs"][0]["build"] == "make -C . CONFIG=build/bench/ab/Config.sh"
    assert not absolute_paths(json.dumps(clean))
    outside = "/scratch/report"
    roots = checkout_roots(report_dir=outside)
    assert strip_roots(f"InitCondFile {outside}/runs/ics/ic.hdf5", roots) == "InitCondFile runs/ics/ic.hdf5"


def test_sweep_writes_relative_paths(tmp_path, monkeypatch):
    """A sweep's sweep.json and sweep.md (here of runs not made yet) name their run folders
    relative to the report's folder."""
    from benchmarks.__main__ import main

    out = tmp_path / "sweep"
    monkeypatch.setattr(sys, "argv", ["benchmarks", "sweep", "square_droplet", "--collect-only", "--out", str(out)])
    assert main(sys.argv[1:]) == 0
    record = json.loads((out / "sweep.json").read_text())
    assert [e["run_dir"] for e in record["runs"]] == ["runs/mfm", "runs/sph"]
    for name in ("sweep.json", "sweep.md"):
        assert not absolute_paths((out / name).read_text()), name
