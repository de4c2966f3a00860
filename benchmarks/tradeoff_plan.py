"""The trade-off's plan: the accuracy scenes and their resolutions, the module-cost cases, and
their RunSpecs (see benchmarks.tradeoff)."""

import os
from dataclasses import dataclass, field

from ics.kernels import DEFAULT_KERNEL, KERNEL_NAMES

from . import timestep
from .runner import make_setup
from .tradeoff_fronts import CONFIGS, config_label
MODULE_STEPS = 150
"""Steps of a module-cost run (its end time is this many acoustic steps)."""


@dataclass
class TradeScene:
    """A scene of the accuracy-cost study: its error metric (absolute value taken), label,
    resolutions (default and --quick), end time (None: scene default) and scene options."""

    error_key: str
    label: str
    resolutions: tuple
    quick_resolutions: tuple
    tmax: float = None
    quick_tmax: float = None
    options: dict = field(default_factory=dict)


def _drop_tmax(periods, sigma=10.0):
    """End time of `periods` Lamb periods of the oscillating drop at sigma."""
    from .scenes import oscillating_droplet

    return oscillating_droplet.end_time(sigma, 2, periods)


SCENES = {
    "sound_wave": TradeScene("l1_error", "L1 error of u_x after one period", (32, 48, 64, 96, 128), (16, 24, 32)),
    "shear_wave": TradeScene("decay_rate_rel_error", "|decay-rate error|", (24, 32, 48), (16, 24, 32),
                             quick_tmax=0.2),
    "square_droplet": TradeScene("pressure_jump_rel_error", "|Laplace-jump error|", (30, 45, 60), (24, 30, 36),
                                 tmax=1.0, quick_tmax=0.6),
    "oscillating_droplet": TradeScene("period_rel_error", "|period error| (sigma = 10)", (24, 32, 48),
                                      (16, 20, 24), tmax=_drop_tmax(2.5), quick_tmax=_drop_tmax(2.5),
                                      options={"sigma": 10.0}),
    "poiseuille": TradeScene("profile_l2_error", "|velocity-profile error| at steady state (walls)", (16, 24, 32),
                             (12, 16)),
    "hydrostatic": TradeScene("pressure_profile_error", "|pressure-profile error| (walls, gravity)", (16, 24, 32),
                              (12, 16), quick_tmax=1.0),
}
"""The scenes with analytic answers, in report order."""
QUICK_SCENES = ("sound_wave", "shear_wave")
"""Scenes of --quick unless --scenes names others."""


def accuracy_setups(scene, quick, work, nranks=1, methods=("mfm", "sph")):
    """Return the RunSpecs of one scene: every config of `methods` at every resolution."""
    spec = SCENES[scene]
    resolutions = spec.quick_resolutions if quick else spec.resolutions
    tmax = spec.quick_tmax if quick and spec.quick_tmax else spec.tmax
    setups = []
    for method, hdx in (c for c in CONFIGS if c[0] in methods):
        for N in resolutions:
            setups.append(make_setup(scene, method, N=N, dims=2, hdx=hdx, nranks=nranks, tmax=tmax,
                                     run_dir=os.path.join(work, scene, f"{method}_hdx{hdx:g}_N{N}"),
                                     options=dict(spec.options), label=config_label(method, hdx)))
    return setups


@dataclass
class ModuleCase:
    """One module-cost variant: module, variant name, scene, dims, N (default, --quick), kernel,
    scene options, Config.sh flags taken out, parameter changes, Config.sh flags added."""

    module: str
    variant: str
    scene: str
    dims: int
    N: int
    quick_N: int
    kernel: int = DEFAULT_KERNEL
    options: dict = field(default_factory=dict)
    drop_flags: tuple = ()
    set_params: dict = field(default_factory=dict)
    add_flags: tuple = ()


MODULE_CASES = (
    ModuleCase("surface tension", "compiled out", "square_droplet", 2, 48, 24, options={"surface_tension": False}),
    ModuleCase("surface tension", "compiled in, sigma = 0", "square_droplet", 2, 48, 24,
               set_params={"SurfaceTensionCoeff": 0.0}),
    ModuleCase("surface tension", "active, sigma = 1", "square_droplet", 2, 48, 24),
    ModuleCase("viscosity", "compiled out", "shear_wave", 2, 48, 24, drop_flags=("VISCOSITY",),
               set_params={"PhaseDynamicViscosity": None}),
    ModuleCase("viscosity", "compiled in, mu = 0", "shear_wave", 2, 48, 24, set_params={"PhaseDynamicViscosity": [0.0]}),
    ModuleCase("viscosity", "active, mu = 0.01", "shear_wave", 2, 48, 24),
    ModuleCase("walls", "compiled out", "shear_wave", 2, 48, 24),
    ModuleCase("walls", "compiled in, no wall particles", "shear_wave", 2, 48, 24, add_flags=("BOX_BND_PARTICLES",)),
    ModuleCase("walls", "channel between walls", "poiseuille", 2, 48, 24),
    ModuleCase("dimension", "2D", "shear_wave", 2, 64, 32),
    ModuleCase("dimension", "3D", "shear_wave", 3, 16, 10),
) + tuple(ModuleCase("kernel", f"{k} {KERNEL_NAMES[k]}", "shear_wave", 2, 48, 24, kernel=k) for k in (3, 6, 7, 9))
"""The module-cost variants, in report order (the first of each module is its reference)."""
SCENE_STEP = {"square_droplet": (2.0, 1.2, 20.0, 0.25), "shear_wave": (1.0, 1.0, 10.0, 0.25),
              "poiseuille": (1.0, 1.0, 10.0, 0.25)}
"""Per scene: the length N spacings span in 2D, in 3D (the box side; the channel's width), sound
speed and CourantFac, for the acoustic limit at rest."""


def module_setups(case, method, quick, work, repeat, nranks=1):
    """Return the `repeat` RunSpecs of one module case and method."""
    N = case.quick_N if quick else case.N
    box2, box3, a, courant = SCENE_STEP[case.scene]
    tmax = MODULE_STEPS * timestep.acoustic(courant, (box2 if case.dims == 2 else box3) / N, a)
    slug = f"{case.module}_{case.variant}".replace(" ", "_").replace(",", "").replace("=", "")
    setups = []
    for r in range(repeat):
        setups.append(make_setup(case.scene, method, N=N, dims=case.dims, hdx=1.5, kernel=case.kernel,
                                 nranks=nranks, tmax=tmax, run_dir=os.path.join(work, "modules", f"{method}_{slug}_r{r}"),
                                 surface_tension=case.options.get("surface_tension", True),
                                 options=dict(case.options), drop_flags=case.drop_flags,
                                 extra_flags=tuple(case.add_flags), set_params=dict(case.set_params),
                                 label=case.variant))
    return setups
