"""The KH comparison's convergence table: the apparent order of f(N) = f_inf + C / N^p is p."""

from benchmarks.scenes.kh_jet import tables as kh_jet


def runs_of(values, Ns=(100, 200, 400), method="mfm"):
    """(label, outdir, metrics) rows with uy_noise_gas_final = values at each N."""
    return [(f"{method} {n}", None, {"method": method, "hdx": 1.5, "time_final": 2e-3, "N": n,
                                     "uy_noise_gas_final": v}) for n, v in zip(Ns, values)]


def test_apparent_order_of_a_power_law():
    """Three N halving the spacing: order 2 and 1 recovered from exact power laws."""
    for p in (1.0, 2.0):
        table = kh_jet.convergence_table(runs_of([0.5 + 3.0 / n**p for n in (100, 200, 400)]))
        (_, _, rows) = table
        assert rows[0][3] == f"apparent order {p:.2f}"


def test_two_resolutions_give_the_change_and_one_gives_no_table():
    """Two N: the relative change of the finer; one N per method: no table."""
    (_, _, rows) = kh_jet.convergence_table(runs_of([2.0, 1.5], Ns=(100, 200)))
    assert rows[0][3] == "change -25.0%"
    assert kh_jet.convergence_table(runs_of([2.0], Ns=(100,)) + runs_of([1.0], Ns=(100,), method="sph")) is None


def jet_metrics(method, N, hdx, noise, dissipated, interface, rate):
    """Metrics of one run at 2.0 ms as benchmarks.scenes.kh_jet.metrics.measure returns them (the verdict's keys)."""
    return {"method": method, "N": N, "hdx": hdx, "interface_initial": 1.0, "growth_rate_mode0": rate,
            "at_times": {"2 ms": {"uy_noise_gas": noise, "energy_dissipated_fraction": dissipated,
                                  "interface": interface}}}


def test_verdict_judges_each_claim_by_its_number():
    """MFM quieter and less dissipative, SPH's growth faster: 'holds'; MFM's interface shorter:
    'fails'; convergence: MFM changes 1 % with N, SPH 20 % with h/dx: 'holds'."""
    runs = [(m["method"], None, m) for m in (
        jet_metrics("mfm", 100, 1.5, 0.3, 0.04, 1.20, 1e4), jet_metrics("sph", 100, 1.5, 6.0, 0.05, 1.30, 2e4),
        jet_metrics("mfm", 200, 1.5, 0.2, 0.03, 1.212, 1e4), jet_metrics("sph", 100, 2.0, 6.0, 0.05, 1.56, 2e4))]
    title, _, rows = kh_jet.verdict(runs)
    verdicts = {(row[0].split(" (")[0], row[1]): row[2] for row in rows}
    assert verdicts[("MFM is less noisy", "N = 100, t = 2 ms")] == "holds"
    assert verdicts[("MFM is less dissipative", "N = 100, t = 2 ms")] == "holds"
    assert verdicts[("MFM forms longer, more delicate ligaments", "N = 100, t = 2 ms")] == "fails"
    assert verdicts[("SPH's early growth is faster", "N = 100, linear phase")] == "holds"
    assert verdicts[("MFM converges with N where SPH depends on h/dx", "t = 2 ms")] == "holds"
    # without the second N the convergence claim is undecided and says what is missing
    _, _, rows = kh_jet.verdict(runs[:2])
    assert rows[-1][2] == "undecided" and "two N" in rows[-1][3]


def test_verdict_compares_both_methods_change_with_N():
    """MFM and SPH at N = 100 and 200 (h/dx 1.5 only): the interface of MFM changes 1 %, SPH's 10 %:
    'holds' for the convergence with N; the h/dx half stays undecided, naming what is missing."""
    runs = [(m["method"], None, m) for m in (
        jet_metrics("mfm", 100, 1.5, 0.3, 0.04, 1.20, 1e4), jet_metrics("sph", 100, 1.5, 6.0, 0.05, 1.30, 2e4),
        jet_metrics("mfm", 200, 1.5, 0.2, 0.03, 1.212, 1e4), jet_metrics("sph", 200, 1.5, 5.0, 0.05, 1.43, 2e4))]
    _, _, rows = kh_jet.verdict(runs)
    verdicts = {row[0].split(" (")[0]: row for row in rows}
    row = verdicts["MFM converges faster with N than SPH"]
    assert row[2] == "holds" and "MFM changes 1.0%, SPH 10.0%" in row[3]
    assert verdicts["MFM converges with N where SPH depends on h/dx"][2] == "undecided"
    runs[3][2]["at_times"]["2 ms"]["interface"] = 1.313  # SPH's change 1 % too: a tie
    _, _, rows = kh_jet.verdict(runs)
    assert {row[0].split(" (")[0]: row[2] for row in rows}["MFM converges faster with N than SPH"] == "tie"


def test_figure_times_are_snapshot_times():
    """A run short of the paper's times: the panels' times are snapshots of the run, so the captions
    (which print these times) say what the panels show."""
    from benchmarks.scenes.kh_jet.snapshot_figures import figure_times

    times = [k * 0.0125e-3 for k in range(9)]  # 0.1 ms in 8 intervals, as make compare writes them
    chosen = figure_times([("run", None, {"series": {"time": times}})])
    assert chosen == [times[3], times[5], times[8]]


def test_verdict_calls_a_near_equality_a_tie():
    """5.71 % against 5.72 % dissipated decides nothing: 'tie', not 'holds'."""
    runs = [(m["method"], None, m) for m in (jet_metrics("mfm", 100, 1.5, 0.03, 0.0571, 2.05, 2.71e4),
                                             jet_metrics("sph", 100, 1.5, 0.49, 0.0572, 2.33, 2.75e4))]
    _, _, rows = kh_jet.verdict(runs)
    verdicts = {row[0].split(" (")[0]: row[2] for row in rows}
    assert verdicts["MFM is less dissipative"] == "tie"
    assert verdicts["SPH's early growth is faster"] == "tie"
    assert verdicts["MFM is less noisy"] == "holds"
