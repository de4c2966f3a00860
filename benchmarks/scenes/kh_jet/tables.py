"""Tables of the Kelvin-Helmholtz jet comparison: the verdict on the paper's claims (section IV),
the jet metrics at each paper output time and at the end, the energy budget and the seeded modes'
growth, and the convergence with N. `runs` is a list of (label, outdir, metrics) with metrics as
metrics.measure returns them; each table is (title, header, rows)."""

import numpy as np

from analysis.fragments import MIN_DISPLAY_SIZE

TABLE_ROWS = (
    ("uy_noise_gas", "gas u_y noise RMS (m/s)"),
    ("uy_rms_gas", "gas u_y RMS (m/s)"),
    ("ke_gas_transverse", "gas transverse kinetic energy (J)"),
    ("energy_dissipated_fraction", "kinetic energy dissipated (fraction of E0)"),
    ("ke_small_scale", "kinetic energy about the kernel-smoothed velocity (J)"),
    ("resolved_energy_lost_fraction", "kinetic energy lost by the kernel-resolved flow (fraction)"),
    ("interface", "interface length (m) / area (m^2)"),
    ("wave_amplitude", "dominant wave amplitude (m)"),
    ("wave_wavelength", "dominant wavelength (m)"),
    ("fragments", "liquid clusters"),
    ("fragments_displayed", f"liquid clusters of >= {MIN_DISPLAY_SIZE} particles"),
    ("solitary_particles", "solitary liquid particles"),
    ("largest_cluster_fraction", "share of liquid in the largest cluster"),
)
"""Rows of the per-time tables: metric key and its description."""


BUDGET_ROWS = (
    ("kinetic_lost_fraction_final", "kinetic energy lost between the first and last snapshot (fraction of K0)"),
    ("viscous_dissipation_fraction_final", "physical viscous dissipation, all particles (fraction of K0)"),
    ("viscous_dissipation_fraction_liquid_final", "  of which the liquid outside the interface band"),
    ("viscous_dissipation_fraction_gas_final", "  of which the gas outside the interface band"),
    ("viscous_dissipation_fraction_interface_final", "  of which the interface band"),
    ("surface_energy_change_fraction_final", "surface energy gained, sigma x interface (fraction of K0)"),
    ("elastic_energy_change_fraction_final", "elastic (compression) energy gained (fraction of K0)"),
    ("numerical_dissipation_fraction_final", "numerical remainder (fraction of K0)"),
    ("numerical_dissipation_fraction_resolved_final", "numerical remainder over the resolved intervals (fraction of K0)"),
    ("growth_rate_mode0", "growth rate of lambda_0 = L/4 (1/s)"),
    ("growth_rate_mode1", "growth rate of lambda_1 = L/2 (1/s)"),
    ("growth_rate_mode2", "growth rate of lambda_2 = L (1/s)"),
)
"""Rows of the energy-budget and growth table (analysis.energy_budget, growth.py)."""

CONVERGENCE_KEYS = ("uy_noise_gas_final", "energy_dissipated_fraction_final", "interface_growth_final",
                    "numerical_dissipation_fraction_final", "viscous_dissipation_fraction_final",
                    "fragments_final", "largest_cluster_fraction_final")
"""Metrics of the convergence table (values at the end of each run)."""


def convergence_table(runs):
    """Return (title, header, rows) of each metric against N per (method, h/dx) that has two or more N
    at the same end time, with the apparent order where three N give one, else None.

    The apparent order of f at N1 < N2 < N3 with ratio r = N2/N1 = N3/N2 is
    ln(|f1 - f2| / |f2 - f3|) / ln r; with two N the table gives the relative change."""
    groups = {}
    for label, _, m in runs:
        key = (m.get("method"), m.get("hdx"), round(float(m.get("time_final", 0.0)), 9))
        groups.setdefault(key, []).append(m)
    rows = []
    for (method, hdx, t_end), ms in sorted(groups.items(), key=lambda kv: str(kv[0])):
        ms = sorted(ms, key=lambda m: m.get("N", 0))
        if len(ms) < 2:
            continue
        Ns = [m["N"] for m in ms]
        for key in CONVERGENCE_KEYS:
            f = [m.get(key) for m in ms]
            if any(v is None for v in f):
                continue
            note = f"change {f[-1] / f[-2] - 1:+.1%}" if f[-2] else ""
            if len(f) >= 3 and f[-2] != f[-1] and f[-3] != f[-2] and abs(Ns[-1] / Ns[-2] - Ns[-2] / Ns[-3]) < 1e-9:
                note = f"apparent order {np.log(abs(f[-3] - f[-2]) / abs(f[-2] - f[-1])) / np.log(Ns[-1] / Ns[-2]):.2f}"
            rows.append([f"{method} h/dx {hdx}, t = {t_end * 1e3:.3g} ms", key,
                         " / ".join(f"{v:.4g}" for v in f) + f"  (N = {' / '.join(map(str, Ns))})", note])
    if not rows:
        return None
    return ("Convergence with N", ["runs", "metric", "values", "trend"], rows)


def _latest_common(ms):
    """Return the paper output time ("0.6 ms") all metrics ms reached, the latest one, or None."""
    common = None
    for m in ms:
        times = set(m.get("at_times", {}))
        common = times if common is None else common & times
    if not common:
        return None
    return max(common, key=lambda t: float(t.split()[0]))


def _at(m, when, key):
    """Metric `key` of m at paper time `when` (None if absent)."""
    return m.get("at_times", {}).get(when, {}).get(key)


def _change(a, b, when, key):
    """|f_b / f_a - 1| of metric `key` at paper time `when`."""
    return abs(_at(b, when, key) / _at(a, when, key) - 1)


def _fastest_mode(m):
    """(k, rate) of the fastest-growing seeded mode with a fitted rate, or (None, None)."""
    rates = [(k, m.get(f"growth_rate_mode{k}")) for k in range(3)]
    rates = [(k, r) for k, r in rates if r is not None]
    return max(rates, key=lambda kr: kr[1]) if rates else (None, None)


TIE_FRACTION = 0.05
"""Two numbers within this fraction of the larger decide no claim: the verdict says 'tie'."""


def _judge(better, a, b):
    """'holds' if a < b (better=True means a smaller a supports the claim), 'fails' if not, 'tie'
    within TIE_FRACTION of the larger magnitude."""
    if abs(a - b) <= TIE_FRACTION * max(abs(a), abs(b)):
        return "tie"
    return "holds" if (a < b) == better else "fails"


def verdict(runs):
    """Return (title, header, rows): each claim of the paper (section IV) judged on the runs, with
    the number that decides it ('tie' where the two numbers are within TIE_FRACTION). Pairs MFM and SPH runs of the same N at h/dx 1.5; a claim without
    the runs it needs says which are missing. runs: list of (label, outdir, metrics)."""
    by = {}
    for _, _, m in runs:
        by[(m.get("method"), m.get("N"), m.get("hdx"))] = m
    rows = []
    for N in sorted({m.get("N") for _, _, m in runs if m.get("N")}):
        mfm, sph = by.get(("mfm", N, 1.5)), by.get(("sph", N, 1.5))
        if not (mfm and sph):
            continue
        when = _latest_common([mfm, sph])
        if when is None:
            continue
        tag = f"N = {N}, t = {when}"
        nm, ns = _at(mfm, when, "uy_noise_gas"), _at(sph, when, "uy_noise_gas")
        if nm and ns:
            rows.append(["MFM is less noisy (gas u_y about its smoothed field)", tag, _judge(True, nm, ns),
                         f"MFM {nm:.3g} m/s, SPH {ns:.3g} m/s: SPH/MFM = {ns / nm:.3g}"])
        dm, ds = _at(mfm, when, "energy_dissipated_fraction"), _at(sph, when, "energy_dissipated_fraction")
        if dm is not None and ds is not None:
            extra = ""
            if mfm.get("numerical_dissipation_fraction_final") is not None and \
                    sph.get("numerical_dissipation_fraction_final") is not None:
                extra = (f"; numerical remainder over the run MFM {mfm['numerical_dissipation_fraction_final']:+.2%}, "
                         f"SPH {sph['numerical_dissipation_fraction_final']:+.2%}, physical viscous MFM "
                         f"{mfm['viscous_dissipation_fraction_final']:.2%}, SPH {sph['viscous_dissipation_fraction_final']:.2%}")
            rows.append(["MFM is less dissipative", tag, _judge(True, dm, ds),
                         f"kinetic energy dissipated MFM {dm:.2%}, SPH {ds:.2%}{extra}"])
        im, is_ = _at(mfm, when, "interface"), _at(sph, when, "interface")
        if im and is_ and mfm.get("interface_initial") and sph.get("interface_initial"):
            gm, gs = im / mfm["interface_initial"], is_ / sph["interface_initial"]
            rows.append(["MFM forms longer, more delicate ligaments (interface growth)", tag,
                         _judge(False, gm, gs), f"interface / initial MFM {gm:.3g}, SPH {gs:.3g}"])
        km, rm = _fastest_mode(mfm)
        ks, rs = _fastest_mode(sph)
        if rm is not None and rs is not None:
            rows.append(["SPH's early growth is faster", f"N = {N}, linear phase", _judge(True, rm, rs),
                         f"fastest seeded mode: MFM lambda_{km} {rm:.3g} /s, SPH lambda_{ks} {rs:.3g} /s"])
        else:
            rows.append(["SPH's early growth is faster", f"N = {N}", "undecided",
                         "no fitted linear-phase growth rate (too few snapshots with k A <= 0.1)"])
    # convergence: MFM's change with N against SPH's, both at h/dx 1.5 (half of the paper's claim)
    Ns = sorted({N for (meth, N, hdx) in by if meth == "mfm" and hdx == 1.5})
    both_N = [N for N in Ns if ("sph", N, 1.5) in by]
    if len(both_N) >= 2:
        ms = [by[(meth, N, 1.5)] for meth in ("mfm", "sph") for N in (both_N[0], both_N[-1])]
        when = _latest_common(ms)
        if when and all(_at(m, when, "interface") for m in ms):
            change_m, change_s = _change(ms[0], ms[1], when, "interface"), _change(ms[2], ms[3], when, "interface")
            rows.append(["MFM converges faster with N than SPH (interface length, both at h/dx 1.5)", f"t = {when}",
                         _judge(True, change_m, change_s),
                         f"N = {both_N[0]} -> {both_N[-1]}: MFM changes {change_m:.1%}, SPH {change_s:.1%}"])
    # convergence: MFM's change with N against SPH's change with h/dx at the coarser N
    sph_hdx = sorted({hdx for (meth, N, hdx) in by if meth == "sph" and Ns and N == Ns[0]})
    if len(Ns) >= 2 and len(sph_hdx) >= 2:
        a, b = by[("mfm", Ns[0], 1.5)], by[("mfm", Ns[-1], 1.5)]
        c, d = by[("sph", Ns[0], sph_hdx[0])], by[("sph", Ns[0], sph_hdx[-1])]
        when = _latest_common([a, b, c, d])
        key = "interface"
        if when and all(_at(m, when, key) for m in (a, b, c, d)):
            change_n, change_h = _change(a, b, when, key), _change(c, d, when, key)
            rows.append(["MFM converges with N where SPH depends on h/dx", f"t = {when}",
                         _judge(True, change_n, change_h),
                         f"interface length: MFM N = {Ns[0]} -> {Ns[-1]} changes {change_n:.1%}; SPH at N = {Ns[0]}, "
                         f"h/dx {sph_hdx[0]} -> {sph_hdx[-1]} changes {change_h:.1%}"])
    else:
        rows.append(["MFM converges with N where SPH depends on h/dx", "", "undecided",
                     f"needs MFM at two N (have {Ns or 'none'}) and SPH at two h/dx at the coarser N "
                     f"(have {sph_hdx or 'none'})"])
    return ("Verdict on the paper's claims (section IV)", ["claim", "where", "verdict", "deciding numbers"], rows)


def compare_tables(runs):
    """Return [(title, header, rows)]: the jet metrics side by side at each paper output time the
    runs reached, and at the end. runs: list of (label, outdir, metrics)."""
    header = ["metric"] + [label for label, _, _ in runs]
    verdict_table = verdict(runs)
    times = []
    for _, _, m in runs:
        times += [t for t in m.get("at_times", {}) if t not in times]
    tables = [verdict_table] if verdict_table[2] else []
    for t in times:
        rows = [[text] + [m.get("at_times", {}).get(t, {}).get(key) for _, _, m in runs] for key, text in TABLE_ROWS]
        tables.append((f"Jet metrics at t = {t}", header, rows))
    final = []
    for key, text in TABLE_ROWS:
        name = f"{key}_final"
        final.append([text] + [m.get(name) for _, _, m in runs])
    ends = {f"{m.get('time_final', float('nan')) * 1e3:.4g} ms" for _, _, m in runs}
    tables.append((f"Jet metrics at the end (t = {', '.join(sorted(ends))})", header, final))
    if any("numerical_dissipation_fraction_final" in m for _, _, m in runs):
        tables.append(("Energy budget over the run and growth of the seeded modes", header,
                       [[text] + [m.get(key) for _, _, m in runs] for key, text in BUDGET_ROWS]))
    convergence = convergence_table(runs)
    if convergence:
        tables.append(convergence)
    return tables
