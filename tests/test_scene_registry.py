"""One scene registry (issue #18 item 2): `python -m ics`, `python -m analysis` and `python -m
benchmarks` know the same scenes, those of benchmarks.scenes.SCENES; each scene is one module (or
package) of benchmarks/scenes/ with the whole scene interface; and no scene-specific module is
left in the IC and analysis libraries."""

import ast
import inspect
import os
import pkgutil

import pytest

import analysis
import ics
from analysis import __main__ as analysis_cli
from benchmarks import __main__ as benchmarks_cli
from benchmarks import scenes
from ics import __main__ as ics_cli

INTERFACE = ("make", "flags", "params", "make_ic", "analyse", "main")
"""Functions every scene module has (with DEFAULT_N and DEFAULT_TMAX)."""


def choices(parser, dest):
    """The choices of the argument `dest` of an argparse parser."""
    for action in parser._actions:
        if action.dest == dest and action.choices:
            return tuple(action.choices)
    raise AssertionError(f"no argument {dest} with choices")


def test_every_command_line_lists_the_registry():
    """The scene arguments of the three command lines are SCENES, in its order."""
    for name in scenes.SCENES:
        assert ics_cli.parse_args([name, "-o", "ic.hdf5"]).scene == name
    assert tuple(ics_cli.SCENES) == tuple(scenes.SCENES)
    assert tuple(analysis_cli.SCENES) == tuple(scenes.SCENES)
    assert choices(analysis_cli.parser(), "scene") == tuple(scenes.SCENES)
    run = benchmarks_cli.build_parser()._subparsers._group_actions[0].choices["run"]
    assert choices(run, "scene") == tuple(scenes.SCENES)


def test_every_scene_has_the_whole_interface(capsys):
    """DEFAULT_N, DEFAULT_TMAX and the interface functions, with make(N, dims, hdx, kernel) as
    python -m ics calls it, and main(argv) the analysis command line of that scene (its --help
    names it), for every registered scene."""
    for name in scenes.SCENES:
        module = scenes.scene_module(name)
        assert module.DEFAULT_N > 0 and module.DEFAULT_TMAX > 0, name
        for attr in INTERFACE:
            assert callable(getattr(module, attr)), (name, attr)
        assert list(inspect.signature(module.make).parameters)[:4] == ["N", "dims", "hdx", "kernel"], name
        for flag, spec in getattr(module, "ANALYSIS_PARAMS", ()):
            assert flag.startswith("--") and spec.split(":")[0][0].isupper(), (name, flag, spec)
        with pytest.raises(SystemExit) as stop:
            analysis_cli.main([name, "--help"])
        assert stop.value.code == 0 and f"usage: python -m analysis {name}" in capsys.readouterr().out


def test_unknown_scene_is_refused_naming_the_known_ones():
    """scene_module refuses a name that is not registered and lists the registered ones."""
    try:
        scenes.scene_module("no_such_scene")
    except ValueError as err:
        assert all(name in str(err) for name in scenes.SCENES)
    else:
        raise AssertionError("no_such_scene was accepted")


def library_modules(package):
    """(dotted name, source path) of every module of a library package."""
    out = []
    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        path = os.path.join(os.path.dirname(package.__file__), *info.name.split(".")[1:])
        out.append((info.name, os.path.join(path, "__init__.py") if info.ispkg else path + ".py"))
    return out


def scene_words():
    """The scenes' names and every word of them ("droplet", "kh", "wall", ...)."""
    words = set(scenes.SCENES)
    for name in scenes.SCENES:
        words.update(name.split("_"))
    return words


def test_no_scene_specific_module_is_left_in_the_libraries():
    """ics/ and analysis/ hold the shared libraries only: no module named after a scene (or a word
    of one, such as droplet), none that defines a scene's make(N, dims, hdx, kernel) or
    DEFAULT_N, and none that imports a scene module (the command lines' __main__ excepted,
    which take the registry)."""
    words = scene_words()
    for package in (ics, analysis):
        for name, path in library_modules(package):
            leaf = name.rsplit(".", 1)[1]
            assert leaf not in words and not set(leaf.split("_")) & words, f"{name}: named after a scene"
            tree = ast.parse(open(path).read())
            defined = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
            assigned = {t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets
                        if isinstance(t, ast.Name)}
            assert "DEFAULT_N" not in assigned and not ("make" in defined and "flags" in defined), name
            if leaf == "__main__":
                continue
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.module:
                    assert not node.module.startswith("benchmarks"), f"{name} imports {node.module}"
                elif isinstance(node, ast.Import):
                    assert not any(a.name.startswith("benchmarks") for a in node.names), name


def test_the_library_check_knows_the_scene_words():
    """The check above can fail: the old scene modules' names (ics/kh_jet.py, analysis/droplet.py,
    analysis/kh_growth.py, ...) are scene words, the libraries' names are not."""
    words = scene_words()
    for old in ("kh_jet", "droplet", "droplet_figures", "kh_growth", "kh_figures", "square_droplet"):
        assert set(old.split("_")) & words, old
    for library in ("lattice", "walls", "snapshot", "normal_modes", "energy_budget", "fragments"):
        assert not set(library.split("_")) & words, library
