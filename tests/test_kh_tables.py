"""The KH comparison's convergence table: the apparent order of f(N) = f_inf + C / N^p is p."""

from benchmarks.scenes import kh_jet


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
