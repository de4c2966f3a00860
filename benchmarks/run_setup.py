"""What one benchmark run is: scene, method, resolution, ranks and where it lives."""

import os
from dataclasses import asdict, dataclass

METHOD_FLAGS = {"sph": "HYDRO_SPH", "mfm": "HYDRO_MESHLESS_FINITE_MASS"}
"""Config.sh flag that selects each hydro method."""

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
"""Folder of the benchmarks package."""

REPO_ROOT = os.path.dirname(PACKAGE_DIR)
"""Repository root (holds the Makefile)."""


@dataclass
class RunSetup:
    """One run: `scene` name, `method` ("sph"/"mfm"), `N` particles per side, `dims`,
    `hdx` = h/dx, `kernel` (KERNEL_FUNCTION), `nranks` MPI ranks, `run_dir` (folder
    for Config.sh, ic.hdf5, params.txt, run.log, metrics.json), `tmax` (TimeMax),
    `extra_flags` (Config.sh flags beyond the scene's, e.g. OPENMP), `threads`
    (OMP_NUM_THREADS per rank, for OPENMP builds) and `restart_every` (seconds between
    restart files, CpuTimeBetRestartFile; 0 writes none)."""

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

    @property
    def output_dir(self):
        """The run's OutputDir (snapshots and logs)."""
        return os.path.join(self.run_dir, "output")

    def as_dict(self):
        """Return the setup as a JSON-ready dict."""
        return asdict(self)


def default_run_dir(scene, method, dims, n):
    """Return benchmarks/results/runs/<scene>_<method>_<dims>d_N<n> (absolute)."""
    return os.path.join(PACKAGE_DIR, "results", "runs", f"{scene}_{method}_{dims}d_N{n}")
