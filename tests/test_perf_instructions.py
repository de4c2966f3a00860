"""`benchmarks.perf_instructions` on made-up counts (no binary, no valgrind): the count read from
a cachegrind log, the ratio's table, and that every perf case has a short counted run."""

from benchmarks import perf_instructions as pi
from benchmarks.perf_baseline import CASES

LOG = """==4242== Cachegrind, a high-precision tracing profiler
==4242== Command: ./mfmsph params.txt
==4242==
==4242== I   refs:      3,347,297,730
"""


def test_instruction_count_from_log():
    """The 'I refs' line's number, thousands separators dropped; a log without one gives None."""
    assert pi.instructions(LOG) == 3347297730
    assert pi.instructions("==1== valgrind: no such file\n") is None


def test_every_case_has_a_short_time():
    """Each perf case is counted, to a time shorter than its timed run's (valgrind is ~50x slower)."""
    assert set(pi.SHORT_TMAX) == set(CASES)
    for name, (full, _quick) in CASES.items():
        assert 0.0 < pi.SHORT_TMAX[name] < full[4]


def test_markdown_ratio_and_difference():
    """The table gives baseline / new to three places and says bitwise or how far apart."""
    same = {"bitwise_equal": True, "max_position_difference_over_dx": 0.0, "max_velocity_difference_over_umax": 0.0}
    apart = {"bitwise_equal": False, "max_position_difference_over_dx": 5.2e-14,
             "max_velocity_difference_over_umax": 1.7e-13}
    row = {"n_particles": 100, "tmax": 3e-3, "steps_baseline": 11, "steps_new": 11}
    result = {"machine": {"cpu": "AMD EPYC", "platform": "Linux"}, "command": "python -m benchmarks.perf_instructions",
              "revisions": {"baseline": "89718e3" + "0" * 33, "new": "f" * 40, "new_has_uncommitted_changes": False},
              "cases": {"a": {**row, "instructions_baseline": 3768106143, "instructions_new": 3347297730,
                              "ratio": 3768106143 / 3347297730, "difference": same},
                        "b": {**row, "instructions_baseline": 200, "instructions_new": 100, "ratio": 2.0,
                              "difference": apart},
                        "c": {"error": "new run of c under valgrind: exit 1"}}}
    md = pi.markdown(result)
    assert "| a | 100 | 0.003 | 11/11 | 3.768e+09 | 3.347e+09 | **1.126** | bitwise equal |" in md
    assert "**2.000** | max dx/dx 5.2e-14, du/u 1.7e-13 |" in md
    assert "| c | failed: new run of c under valgrind: exit 1 |" in md
