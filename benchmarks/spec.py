"""What one benchmark run is: the typed run specification every command plans with.

A RunSpec names the scene, the method, the resolution (N per side, h/dx, kernel, dimension),
the parallel layout (MPI ranks, OpenMP threads), the end time, where the run lives, and the
changes a command lays over the scene's own choices:
  surface_tension  False builds without SURFACE_TENSION (scenes that support it),
  options          scene options (sigma, density_ratio, snapshot_interval, ...), read by the
                   scenes as attributes: getattr(spec, "sigma", default),
  set_params       parameter tag -> value laid over the scene's; None removes the tag,
  drop_flags       Config.sh flag names (before any '=') taken out of the build,
  mass_scale       phase -> factor on that phase's IC masses,
  ic_file          an IC shared with other runs (compare: one file per N and h/dx); None:
                   the runner writes run_dir/ic.hdf5 from the scene.
The spec is frozen: a command derives a changed one with spec.replace(...).
"""

import dataclasses
import os
from dataclasses import dataclass, field

METHOD_FLAGS = {"sph": "HYDRO_SPH", "mfm": "HYDRO_MESHLESS_FINITE_MASS"}
"""Config.sh flag that selects each hydro method."""


@dataclass(frozen=True)
class RunSpec:
    """One run: `scene`, `method` ("sph"/"mfm"), `N` particles per side, `dims`, `hdx` = h/dx,
    `kernel` (KERNEL_FUNCTION), `nranks` MPI ranks, `run_dir` (folder for Config.sh, ic.hdf5,
    params.txt, run.log, metrics.json; absolute), `tmax` (TimeMax, the scene's time unit),
    `extra_flags` (Config.sh flags beyond the scene's, e.g. OPENMP), `threads` (OMP_NUM_THREADS
    per rank), `restart_every` (wall seconds between restart files; 0 writes none), `label` and
    `slug` (the run's name in a report and its folder name), and the changes of the module doc."""

    scene: str
    method: str
    N: int
    dims: int
    hdx: float
    kernel: int
    nranks: int
    run_dir: str
    tmax: float
    extra_flags: tuple = ()
    threads: int = 1
    restart_every: float = 0.0
    surface_tension: bool = True
    options: dict = field(default_factory=dict, hash=False)
    label: str = ""
    slug: str = ""
    set_params: dict = field(default_factory=dict, hash=False)
    drop_flags: tuple = ()
    mass_scale: dict = field(default_factory=dict, hash=False)
    ic_file: str = None

    def __post_init__(self):
        """Refuse an unknown method; keep private copies of the dict fields."""
        if self.method not in METHOD_FLAGS:
            raise ValueError(f"unknown method {self.method!r}; known: {', '.join(sorted(METHOD_FLAGS))}")
        for name in ("options", "set_params", "mass_scale"):
            object.__setattr__(self, name, dict(getattr(self, name) or {}))
        object.__setattr__(self, "extra_flags", tuple(self.extra_flags))
        object.__setattr__(self, "drop_flags", tuple(self.drop_flags))

    def __getattr__(self, name):
        """Scene options are attributes too (scenes read them with getattr(spec, name, default))."""
        options = self.__dict__.get("options") or {}
        if name in options:
            return options[name]
        raise AttributeError(name)

    @property
    def output_dir(self):
        """The run's OutputDir (snapshots and logs)."""
        return os.path.join(self.run_dir, "output")

    @property
    def ic_path(self):
        """The IC the run reads: the shared ic_file, or run_dir/ic.hdf5."""
        return self.ic_file or os.path.join(self.run_dir, "ic.hdf5")

    def replace(self, **changes):
        """Return a copy with `changes` (field -> value); options are merged with `options_update`."""
        extra = changes.pop("options_update", None)
        if extra:
            changes["options"] = dict(changes.get("options", self.options), **extra)
        return dataclasses.replace(self, **changes)

    def as_dict(self):
        """Return the spec as a JSON-ready dict."""
        return dataclasses.asdict(self)
