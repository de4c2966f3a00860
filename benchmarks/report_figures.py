"""The figure every comparison report gets: the kinetic energy of each run against time."""

KE_NOTES = {
    "oscillating_droplet": "The drop's early peak above E_kin(0) is the IC relaxing, not the n = 2 mode: the lattice "
                           "drop's staircase interface turns surface energy into particle motion within a few hundredths "
                           "of a period (below about 3600 particles more than the mode holds, README 'What the "
                           "methods do'); the period fit starts after it.",
}
"""Scene -> what its kinetic-energy curve shows besides dissipation (added to the figure's caption)."""
TIME_UNITS = {"kh_jet": ("ms", 1e3)}
"""Scene -> (time unit, factor from code time) of its figures; other scenes use code time."""

def fig_kinetic_energy(runs, path):
    """Draw E_kin(t)/E_kin(0) from each run's conservation.txt into path; return (caption, path).

    runs: list of (label, outdir, metrics)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.snapshot import read_conservation

    scenes = {(m or {}).get("scene") for _, _, m in runs}
    unit, factor = next((TIME_UNITS[s] for s in scenes if s in TIME_UNITS), ("code units", 1.0))
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    peaks = []
    for label, outdir, _ in runs:
        try:
            table = read_conservation(outdir)
        except (OSError, ValueError):
            continue
        e = table["kinetic_energy"]
        if len(e) and e[0] > 0:
            ax.plot(table["time"] * factor, e / e[0], label=label, lw=1.2)
            k = int(e.argmax())
            if e[k] > 1.05 * e[0]:
                peaks.append(f"{label}: {e[k] / e[0]:.2g} E_kin(0) at t = {table['time'][k] * factor:.3g}")
    ax.set_xlabel(f"t ({unit})")
    ax.set_ylabel(r"$E_{kin}(t) / E_{kin}(0)$")
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    caption = (f"Total kinetic energy against time in {unit} (conservation.txt, every step): what falls is "
               "dissipated by viscosity and the scheme.")
    if peaks:
        caption += " Peak above the start: " + "; ".join(peaks) + "."
    notes = [KE_NOTES[s] for s in sorted(s for s in scenes if s in KE_NOTES)]
    return (" ".join([caption] + notes), path)
