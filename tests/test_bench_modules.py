"""The benchmarks package's shape (issue #18 items 2 and 4): every module imports, none imports
another that imports it back (directly or through others), none is much over 300 lines, the scene
packages' parts included, and the run specification of the long KH comparison still maps to the
work folder it was started in."""

import ast
import importlib
import os
import pkgutil

import benchmarks

PACKAGE = os.path.dirname(benchmarks.__file__)
MAX_LINES = 310
"""About 300 lines: a module past this holds more than one concern."""


def module_names():
    """Every module of the benchmarks package (scenes included), as dotted names."""
    names = []
    for info in pkgutil.walk_packages(benchmarks.__path__, "benchmarks."):
        names.append(info.name)
    return names


def module_path(name):
    """The source file of a dotted module name."""
    parts = name.split(".")[1:]
    folder = os.path.join(PACKAGE, *parts)
    return os.path.join(folder, "__init__.py") if os.path.isdir(folder) else folder + ".py"


def local_imports(name):
    """The benchmarks modules `name` imports (at any depth of its code: late imports count too)."""
    tree = ast.parse(open(module_path(name)).read())
    package = name if module_path(name).endswith("__init__.py") else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("benchmarks"):
                continue
            for alias in node.names:  # `from . import x` imports the module x
                sub = f"{target}.{alias.name}"
                found.add(sub if os.path.exists(module_path(sub)) or os.path.isdir(module_path(sub)[:-3])
                          else target)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("benchmarks"))
    found.discard(name)
    return {f for f in found if f != "benchmarks"}


def test_every_module_imports():
    """Each module of the package imports on its own."""
    for name in module_names():
        importlib.import_module(name)


def test_import_graph_is_acyclic():
    """A depth-first walk of the import graph finds no module on its own path (no cycle)."""
    graph = {name: local_imports(name) for name in module_names()}
    assert graph["benchmarks.compare"] and "benchmarks.presets" in graph["benchmarks.compare"]
    state = {}

    def visit(name, path):
        if state.get(name) == "done":
            return
        assert state.get(name) != "open", "import cycle: " + " -> ".join(path + [name])
        state[name] = "open"
        for dep in sorted(graph.get(name, ())):
            visit(dep, path + [name])
        state[name] = "done"

    for name in graph:
        visit(name, [])


def test_cycle_detector_finds_a_cycle():
    """The walk of test_import_graph_is_acyclic refuses a graph with a cycle (the check can fail)."""
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}}
    state, seen = {}, []

    def visit(name, path):
        if state.get(name) == "done":
            return
        if state.get(name) == "open":
            seen.append(path + [name])
            return
        state[name] = "open"
        for dep in sorted(graph[name]):
            visit(dep, path + [name])
        state[name] = "done"

    visit("a", [])
    assert seen == [["a", "b", "c", "a"]]


def test_scene_packages_are_checked_part_by_part():
    """The scenes too big for one module are packages (benchmarks/scenes/<scene>/): the walk above
    reaches every part, and the parts import their siblings, never their package's interface (the
    interface imports them: the other way round would be a cycle)."""
    names = set(module_names())
    for scene in ("square_droplet", "oscillating_droplet", "kh_jet"):
        package = f"benchmarks.scenes.{scene}"
        parts = {n for n in names if n.startswith(package + ".")}
        assert {f"{package}.ic", f"{package}.metrics", f"{package}.figures"} <= parts, (scene, parts)
        for part in parts:
            assert package not in local_imports(part), f"{part} imports its package {package}"
        assert f"{package}.ic" in local_imports(package)


def test_no_module_over_about_300_lines():
    """Planning, running, tables and figures live in modules of their own."""
    long = {name: n for name in module_names()
            if (n := sum(1 for _ in open(module_path(name)))) > MAX_LINES}
    assert not long, long


def test_long_kh_run_keeps_its_work_folder():
    """`compare kh_jet --methods mfm,sph --N 200 --hdx 1.5 --tmax 2e-3 --np 1 --out
    benchmarks/results/kh_jet_2d_N200 --reuse` plans the run folders the N = 200 runs were
    started in, so --reuse resumes them."""
    import argparse

    from benchmarks import compare
    from benchmarks.compare_plan import block_specs
    from benchmarks.paths import REPO_ROOT, compare_work_dir

    parser = argparse.ArgumentParser()
    compare.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["compare", "kh_jet", "--methods", "mfm,sph", "--N", "200", "--hdx", "1.5",
                              "--tmax", "2e-3", "--np", "1", "--out", "benchmarks/results/kh_jet_2d_N200", "--reuse"])
    (block,) = compare.blocks_from_args(args)
    out = os.path.join(REPO_ROOT, "benchmarks", "results", "kh_jet_2d_N200")
    specs = block_specs(block, compare_work_dir(out))
    work = os.path.join(REPO_ROOT, "benchmarks", "results", "runs", "compare", "kh_jet_2d_N200", "kh_jet_2d")
    assert [s.run_dir for s in specs] == [os.path.join(work, "mfm_N200_hdx1.5"), os.path.join(work, "sph_N200_hdx1.5")]
    assert {s.ic_path for s in specs} == {os.path.join(work, "ics", "ic_N200_hdx1.5.hdf5")}
    assert all(s.nranks == 1 and s.tmax == 2e-3 and s.restart_every == 300.0 for s in specs)
    # the parameter text --reuse compares with the run's params.started: the same tags in the same order
    from benchmarks.params import params_text
    from benchmarks.runner import run_params

    lines = params_text(run_params(specs[0])).splitlines()
    assert [line.split()[0] for line in lines[:4]] == ["InitCondFile", "OutputDir", "TimeLimitCPU",
                                                       "CpuTimeBetRestartFile"]
    assert lines[0].split()[1] == specs[0].ic_path and lines[1].split()[1] == specs[0].output_dir
    assert lines[3].split()[1] == "300.0"


def test_git_info_names_changed_paths_whole(tmp_path):
    """provenance.git_info lists a modified tracked file by its whole path (porcelain's first
    column is a space for an unstaged change; stripping the output once cut the first path's
    first letter) and an untracked one too, and says the tree is dirty; a clean tree is not."""
    import subprocess

    from benchmarks.provenance import git_info

    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)

    git("init", "-q")
    (tmp_path / "bench.txt").write_text("a\n")
    git("add", "bench.txt")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "c")
    assert git_info(tmp_path)["dirty"] is False
    (tmp_path / "bench.txt").write_text("b\n")
    (tmp_path / "new.txt").write_text("c\n")
    info = git_info(tmp_path)
    assert info["dirty"] is True and sorted(info["changed"]) == ["bench.txt", "new.txt"]


def test_cpu_model_names_family_and_model(tmp_path):
    """provenance._cpu_model takes the first processor's model name with its family and model
    numbers (two CPUs that a VM both calls "AMD EPYC" ran the perf cases 1.4x apart), the name
    alone where the numbers are missing, and platform.processor()'s answer without a name."""
    import platform

    from benchmarks.provenance import _cpu_model

    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\n"
                    "model name\t: AMD EPYC\n\nprocessor\t: 1\ncpu family\t: 25\nmodel\t\t: 1\n"
                    "model name\t: AMD EPYC 9999\n")
    assert _cpu_model(str(info)) == "AMD EPYC (family 26, model 2)"
    info.write_text("processor\t: 0\nmodel name\t: Intel(R) Xeon(R) CPU\n")
    assert _cpu_model(str(info)) == "Intel(R) Xeon(R) CPU"
    info.write_text("processor\t: 0\n")
    assert _cpu_model(str(info)) == (platform.processor() or "unknown CPU")
