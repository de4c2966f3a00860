"""The committed fuzz corpora (tests/fuzz/corpus_*, found by libFuzzer with `make fuzz`) replay
through the parameter parser, the IC reader (its header attributes too) and the restart reader under AddressSanitizer and UBSan with no report:
every input the fuzzer once kept is still handled without a memory error, undefined behaviour or
crash. Built with gcc and a replay main() (`make fuzz-replay`), so clang is not needed."""

import os
import subprocess

import pytest

from tests.cbuild import REPO

ENV = dict(os.environ, ASAN_OPTIONS="detect_leaks=0", UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1")


@pytest.fixture(scope="module")
def replay_build():
    subprocess.run(["make", "-s", "-C", str(REPO), "fuzz-replay"], capture_output=True, text=True, check=True)
    return REPO / "build" / "fuzz-replay"


@pytest.mark.parametrize("harness", ["params", "ic", "restart"])
def test_corpus_replays_clean(replay_build, harness):
    corpus = REPO / "tests" / "fuzz" / f"corpus_{harness}"
    n_inputs = len([p for p in corpus.iterdir() if not p.name.startswith(".")])
    assert n_inputs > 10  # the corpora are committed (merged to a minimal set: `make fuzz-merge`)
    proc = subprocess.run([str(replay_build / f"replay_{harness}"), str(corpus)], env=ENV, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert f"replayed {n_inputs} inputs" in proc.stdout
    assert "runtime error" not in proc.stderr and "AddressSanitizer" not in proc.stderr, proc.stderr[-3000:]
