"""The scenes: one module (or package) per scene, and the one scene registry, SCENES.

`python -m ics SCENE`, `python -m analysis SCENE RUN_DIR` and `python -m benchmarks ... SCENE`
all take their scene list from SCENES and their scene from scene_module. A scene module holds the
scene's constants, its IC builder, its Config.sh flags, its parameters, its analysis and its
figures; the shared helpers stay in the libraries (ics/: lattices, walls, masses, kernels, the
HDF5 writer; analysis/: snapshots, drop geometry, fits, normal modes, fragments, energy budget).
Its interface:
  DEFAULT_N, DEFAULT_TMAX   particles per side (or rows) and end time of a plain run,
  make(N, dims, hdx, kernel) -> ics.particles.Particles   what `python -m ics SCENE` writes,
  flags(setup)   -> Config.sh flags beyond the method, dimension, box and kernel,
  params(setup)  -> dict of parameter-file tags (all but InitCondFile, OutputDir),
  make_ic(setup) -> ics.particles.Particles of a run (setup: a benchmarks.spec.RunSpec),
  analyse(outdir, setup) -> dict of the scene's metrics (outdir: the run's OutputDir),
  main(argv)     `python -m analysis SCENE RUN_DIR [options]`: prints the metrics as JSON;
and, where a scene has them: ANALYSIS_PARAMS ((option, 'Tag' or 'Tag:k'), ...: options of
main that default to the run's params.txt), ANALYSIS_DIMS_FROM_SNAPSHOT (True: --dims from the
snapshots), ANALYSIS_COMMANDS (first words of main's own subcommands, such as `windows`),
default_tmax(options, dims), compare_figures(runs, fig_dir), compare_tables(runs).

Adding a scene is adding its module here and its name to SCENES (docs/architecture.md).
"""

import importlib

SCENES = ("shear_wave", "sound_wave", "square_droplet", "oscillating_droplet", "kh_jet", "poiseuille",
          "hydrostatic", "wall_drop", "dam_break")
"""The registered scenes, in the order the command lines list them."""


def scene_module(name):
    """Return the module of scene `name`, or raise ValueError listing the known ones."""
    if name not in SCENES:
        raise ValueError(f"unknown scene {name!r}; known: {', '.join(SCENES)}")
    return importlib.import_module(f"{__name__}.{name}")
