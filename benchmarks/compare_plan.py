"""The plan of a comparison: Blocks (one scene's runs), their RunSpecs and their shared ICs.

A Block is one scene at one dimension and end time with its runs (method, N, h/dx); every run
of one (N, h/dx) reads the same IC file, written once into the block's work folder
(benchmarks.paths.compare_work_dir/<scene>_<dims>d/ics/), and each run lives in
<work>/<scene>_<dims>d/<method>_N<N>_hdx<h/dx>/.
"""

import os
from dataclasses import dataclass, field

from ics.kernels import DEFAULT_KERNEL

from .runner import make_setup as make_spec
from .scenes import scene_module

RESTART_EVERY = 300.0
"""Seconds between each run's restart files: with --reuse a run cut short resumes from them."""


@dataclass
class Block:
    """One scene of a comparison: its runs (method, N, h/dx) at one dimension and end time.

    tmax None: the scene's default; options: scene options given to every run."""

    scene: str
    dims: int = 2
    tmax: float = None
    runs: list = field(default_factory=list)
    kernel: int = DEFAULT_KERNEL
    nranks: int = 1
    surface_tension: bool = True
    options: dict = field(default_factory=dict)

    @property
    def name(self):
        """The block's folder name, e.g. 'kh_jet_2d'."""
        return f"{self.scene}_{self.dims}d"


def run_label(method, N, hdx, dims):
    """Return the report name of a run, e.g. 'MFM N=48^2 h/dx=1.5'."""
    return f"{method.upper()} N={N}^{dims} h/dx={hdx:g}"


def run_slug(method, N, hdx):
    """Return the folder name of a run, e.g. 'mfm_N48_hdx1.5'."""
    return f"{method}_N{N}_hdx{hdx:g}"


def ic_path(ic_dir, N, hdx):
    """Return the path of the shared IC of (N, h/dx) in ic_dir."""
    return os.path.join(ic_dir, f"ic_N{N}_hdx{hdx:g}.hdf5")


def make_setup(block, method, N, hdx, run_dir, ic_file=None):
    """Return the RunSpec of one run of `block` in run_dir (ic_file: the shared IC it reads)."""
    return make_spec(block.scene, method, N=int(N), dims=block.dims, hdx=float(hdx), kernel=block.kernel,
                     nranks=block.nranks, run_dir=str(run_dir), tmax=block.tmax,
                     surface_tension=block.surface_tension, options=dict(block.options),
                     label=run_label(method, N, hdx, block.dims), slug=run_slug(method, N, hdx),
                     restart_every=RESTART_EVERY, ic_file=None if ic_file is None else str(ic_file))


def block_specs(block, work_dir):
    """Return the RunSpecs of a block's runs under work_dir, each reading its shared IC."""
    block_work = os.path.join(work_dir, block.name)
    ic_dir = os.path.join(block_work, "ics")
    return [make_setup(block, m, n, h, os.path.join(block_work, run_slug(m, n, h)), ic_path(ic_dir, n, h))
            for m, n, h in block.runs]


def parse_number_list(text, kind=float):
    """Return the comma-separated numbers of `text` as a list of `kind`."""
    try:
        return [kind(v) for v in str(text).split(",") if v.strip()]
    except ValueError as err:
        raise ValueError(f"not a comma-separated list of numbers: {text!r}") from err


def parse_hdx(values, methods):
    """Return {method: [h/dx, ...]} from --hdx values ('1.5,2' for all, 'sph:2,3' for one)."""
    chosen = {m: None for m in methods}
    common = None
    for value in values or []:
        if ":" in value:
            method, numbers = value.split(":", 1)
            if method not in chosen:
                raise ValueError(f"--hdx {value}: method {method!r} is not in --methods {','.join(methods)}")
            chosen[method] = parse_number_list(numbers)
        else:
            common = parse_number_list(value)
    return {m: chosen[m] or common or [1.5] for m in methods}


def parse_options(values):
    """Return the dict of --set key=value options (numbers become floats, true/false bools)."""
    options = {}
    for item in values or []:
        if "=" not in item:
            raise ValueError(f"--set {item!r}: expected key=value")
        key, text = item.split("=", 1)
        low = text.strip().lower()
        if low in ("true", "false"):
            options[key] = low == "true"
        else:
            try:
                options[key] = float(text)
            except ValueError:
                options[key] = text
    return options


def scene_blocks(scenes, methods, sizes, hdx, **common):
    """Return one Block per scene with every (method, N, h/dx) run; sizes None: the scene's DEFAULT_N."""
    blocks = []
    for scene in scenes:
        default_n = scene_module(scene).DEFAULT_N  # refuses an unknown scene
        ns = sizes or [default_n]
        runs = [(m, n, h) for n in ns for m in methods for h in hdx[m]]
        blocks.append(Block(scene=scene, runs=runs, **{k: (dict(v) if isinstance(v, dict) else v)
                                                       for k, v in common.items()}))
    return blocks
