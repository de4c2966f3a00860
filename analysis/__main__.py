"""Command line: python -m analysis SCENE RUN_DIR [options]   (prints the scene's metrics as JSON)

RUN_DIR is a run folder of `python -m benchmarks run` (holding params.txt and output/) or
the OutputDir itself (holding snapshot_NNN.hdf5). Where the run's params.txt is found,
the physical constants the analysis needs default to the run's own (viscosity, density,
sound speed, surface tension), and the spatial dimension comes from the snapshots; an
option given on the command line wins. `python -m analysis SCENE --help` lists a scene's
options.
"""

import argparse
import importlib
import os
import sys

from .params import as_list, find_params, read_params
from .snapshot import list_snapshots, read_snapshot

SCENES = {
    "shear_wave": ("shear_wave", []),
    "sound_wave": ("sound_wave", []),
    "kh_jet": ("kh_jet", []),
    "square_droplet": ("droplet", ["square"]),
    "oscillating_droplet": ("droplet", ["oscillating"]),
    "poiseuille": ("poiseuille", []),
    "hydrostatic": ("hydrostatic", []),
    "wall_drop": ("wall_drop", []),
    "dam_break": ("dam_break", []),
}
"""Scene -> (module of analysis with main(argv), the arguments before RUN_DIR)."""

FROM_PARAMS = {
    "shear_wave": (("--mu", "PhaseDynamicViscosity"), ("--rho0", "PhaseReferenceDensity")),
    "sound_wave": (("--a", "PhaseSoundSpeed"),),
    "poiseuille": (("--g", "GravityAcceleration_X"),),
    "wall_drop": (("--sigma", "SurfaceTensionCoeff"), ("--mu", "PhaseDynamicViscosity")),
    "square_droplet": (("--sigma", "SurfaceTensionCoeff"),),
    "oscillating_droplet": (("--sigma", "SurfaceTensionCoeff"), ("--rho-drop", "PhaseReferenceDensity"),
                            ("--rho-outer", "PhaseReferenceDensity:1")),
}
"""Scene -> (option, parameter tag[:entry]) defaults read from the run's params.txt."""
DIMS_FROM_SNAPSHOT = ("square_droplet", "oscillating_droplet")
"""Scenes whose --dims default comes from the snapshots' Spatial_Dimension."""


def output_dir(run_dir):
    """Return the folder holding run_dir's snapshots: run_dir itself or run_dir/output; raise ValueError."""
    if not os.path.isdir(run_dir):
        raise ValueError(f"{run_dir}: no such folder")
    for folder in (run_dir, os.path.join(run_dir, "output")):
        if os.path.isdir(folder) and list_snapshots(folder):
            return folder
    raise ValueError(f"{run_dir}: no snapshot_NNN.hdf5 in it or in its output/ folder (give a run folder of "
                     "`python -m benchmarks run` or the OutputDir of a run)")


def run_params(outdir):
    """Return the tags of the run's params.txt (beside output/ or in the OutputDir), {} if there is none."""
    path = find_params(outdir)
    return read_params(path) if path else {}


def param_entry(tags, spec):
    """Return the value of 'Tag' or 'Tag:k' (entry k of a comma list) from tags, or None."""
    tag, _, index = spec.partition(":")
    if tag not in tags:
        return None
    entries = [repr(v) if isinstance(v, float) else str(v) for v in as_list(tags[tag])]
    k = int(index or 0)
    return entries[k] if k < len(entries) else None


def given(options, flag):
    """True when the command-line options already set `flag` (as '--flag v' or '--flag=v')."""
    return any(o == flag or o.startswith(flag + "=") for o in options)


def defaults(scene, outdir, options):
    """Return the options to add from the run's params.txt and snapshots (those not given)."""
    extra = []
    tags = run_params(outdir)
    for flag, spec in FROM_PARAMS.get(scene, ()):
        value = param_entry(tags, spec)
        if value is not None and not given(options, flag):
            extra += [flag, value]
    if scene in DIMS_FROM_SNAPSHOT and not given(options, "--dims"):
        header = read_snapshot(list_snapshots(outdir)[0])["header"]
        if "Spatial_Dimension" in header:
            extra += ["--dims", str(int(header["Spatial_Dimension"]))]
    return extra


def parser():
    """The top-level parser (for --help and the usage line)."""
    p = argparse.ArgumentParser(prog="python -m analysis", description=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene", choices=sorted(SCENES))
    p.add_argument("run_dir", help="run folder (with output/) or OutputDir (with snapshot_NNN.hdf5)")
    p.add_argument("options", nargs=argparse.REMAINDER, help="the scene's options (SCENE --help lists them)")
    return p


def main(argv=None):
    """Dispatch to the scene's analysis with RUN_DIR resolved; exit 2 on bad arguments, 1 on a failed analysis."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in SCENES and any(a in ("-h", "--help") for a in argv[1:2]):
        module, before = SCENES[argv[0]]
        return importlib.import_module(f"{__package__}.{module}").main(before + ["--help"])
    args = parser().parse_args(argv)
    try:
        outdir = output_dir(args.run_dir)
        module, before = SCENES[args.scene]
        main_of = importlib.import_module(f"{__package__}.{module}").main
        return main_of(before + [outdir] + args.options + defaults(args.scene, outdir, args.options))
    except (ValueError, OSError, KeyError, IndexError) as err:
        print(f"python -m analysis {args.scene}: error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
