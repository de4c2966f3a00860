"""The sweep's table (sweep.md) and its figure (the paper's Fig. 2 or Fig. 1)."""

import os

from .runner import make_setup
from .scenes import scene_module

TABLE_COLUMNS = {
    "oscillating_droplet": ("method", "sph_transport_velocity", "density_ratio", "sigma", "period", "period_theory", "period_rel_error",
                            "period_lamb_rel_error", "damping", "damping_theory", "damping_rel_error",
                            "fit_residual", "periods_fitted", "steps", "cpu_seconds"),
    "square_droplet": ("method", "pressure_jump", "pressure_jump_laplace", "pressure_jump_rel_error",
                       "pressure_jump_block_std", "max_spurious_speed", "radius_spread", "steps",
                       "cpu_seconds"),
}
"""Columns of sweep.md per scene."""


def table(scene, entries):
    """Return sweep.md: a Markdown table of the runs."""
    cols = TABLE_COLUMNS[scene]

    def cell(v):
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)

    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for e in entries:
        row = [cell(e.get(c)) for c in cols]
        if e.get("error"):
            text = e["error"] if e["error"] == "not run" else "failed: " + e["error"].splitlines()[0][:80]
            row[cols.index("period") if "period" in cols else min(2, len(row) - 1)] = text
        elif e.get("unstable"):  # a run that blew up has no period, damping or error
            growth = e.get("ke_growth")
            text = "**unstable**" + (f" (KE x{growth:.3g})" if growth else f" ({e.get('instability')})")
            for c in cols:
                if c.startswith(("period", "damping", "fit_")):
                    row[cols.index(c)] = ""
            row[cols.index("period")] = text
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def figure(scene, entries, out_dir, dims):
    """Draw the sweep's figure (Fig. 2 or Fig. 1) into out_dir; return its path (None if no run)."""
    from .scenes.square_droplet.figures import fig1_square_droplet

    done = [e for e in entries if not e.get("error")]
    if not done:
        return None
    if scene == "oscillating_droplet":
        return _drop_figures(done, out_dir, dims)
    panels = [(e["label"], e["output_dir"]) for e in done]
    return fig1_square_droplet(panels, os.path.join(out_dir, "fig1_square_droplet.png"), dims=dims)


def _drop_figures(done, out_dir, dims):
    """Fig. 2 per density ratio of the oscillating-drop entries; return the (last) figure's path."""
    from .scenes.oscillating_droplet import figures as droplet_figures

    module = scene_module("oscillating_droplet")
    if any("density_ratio" in e.get("options", {}) for e in done) or len({e.get("sigma") for e in done}) == 1:
        # a density-ratio sweep (or one sigma): the errors over the ratio, not a period-sigma curve
        return droplet_figures.fig_density_ratio(done, os.path.join(out_dir, "fig_density_ratio.png"))
    path = None
    ratios = sorted({e.get("density_ratio") for e in done}, key=lambda r: (r is not None, r or 0))
    for ratio in ratios:
        group = [e for e in done if e.get("density_ratio") == ratio]
        results, unstable = droplet_figures.sweep_fig2_inputs(group)
        first = next(e for e in group)
        setup = make_setup("oscillating_droplet", first["method"], N=first["N"], dims=dims,
                           hdx=first.get("hdx", 1.5), run_dir=first["run_dir"],
                           options={k: first[k] for k in ("density_ratio", "outer_sound_speed", "viscosity_ratio")
                                    if first.get(k) is not None})
        c = module.constants_of(setup)

        def exact(sigma, setup=setup):
            return module.theory(setup, sigma)["period_theory"]

        name = "fig2_period_vs_sigma.png" if len(ratios) == 1 else f"fig2_period_vs_sigma_ratio{ratio:g}.png"
        path = droplet_figures.fig2_period_vs_sigma(results, os.path.join(out_dir, name), radius=module.ic.RADIUS,
                                                    rho_drop=c.density[0], rho_outer=c.density[1], dims=dims,
                                                    theory=exact, unstable=unstable)
    return path


