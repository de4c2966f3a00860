# mfmsph build, GIZMO style:
#     make CONFIG=path/Config.sh EXEC=path/mfmsph
# Each Config.sh gets a build folder of its own (build/<id of its path>), so two
# configurations build side by side. `make test` and `make compare` first install
# what is missing (Debian packages, the .venv from requirements.txt).

CONFIG ?= Config.sh
EXEC   ?= mfmsph
CONFIG_ID := $(shell printf '%s %s' "$(abspath $(CONFIG))" "$(SANITIZE)" | md5sum | cut -c1-12)
BUILD  ?= build/$(CONFIG_ID)
SANITIZE ?=

CC      := mpicc
PKGS    := hdf5-openmpi gsl
# The instruction set: x86-64-v3 (AVX2, FMA, BMI2: Intel Haswell, AMD Zen and later) where the
# building machine has it, else x86-64-v2; set MARCH (or OPT) for compute nodes unlike it. ISO C
# mode contracts nothing into FMAs, so both give the same bits.
MARCH   ?= $(shell printf '' | $(CC) -march=native -dM -E - 2>/dev/null | grep -cE '__(AVX2|BMI2|BMI|FMA|F16C|MOVBE|LZCNT)__ ' | sed -e 's/^7$$/x86-64-v3/' -e 's/^[0-6]$$/x86-64-v2/')
OPT     ?= -O3 -march=$(MARCH)
CFLAGS  := -std=c11 -D_DEFAULT_SOURCE $(OPT) -g -Wall -Wextra -Werror=implicit-function-declaration \
           -I$(BUILD) -Isrc -I. $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
LDLIBS  := $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lm
ifneq ($(SANITIZE),)
CFLAGS  += -fsanitize=address,undefined -fno-omit-frame-pointer
LDFLAGS += -fsanitize=address,undefined
endif

# The method folder and optional modules follow from the flags of CONFIG.
FLAGS := $(shell sed -e 's/\#.*//' -e 's/[[:space:]]//g' $(CONFIG) 2>/dev/null | grep -v '^$$')
ifneq ($(filter OPENMP,$(FLAGS)),)
CFLAGS  += -fopenmp
LDFLAGS += -fopenmp
endif
NMETHOD := $(words $(filter HYDRO_SPH HYDRO_MESHLESS_FINITE_MASS,$(FLAGS)))
SRC := $(wildcard src/*.c)
ifneq ($(filter HYDRO_MESHLESS_FINITE_MASS,$(FLAGS)),)
SRC += $(wildcard hydro/mfm/*.c)
endif
ifneq ($(filter HYDRO_SPH,$(FLAGS)),)
SRC += $(wildcard hydro/sph/*.c)
endif
ifneq ($(filter SURFACE_TENSION,$(FLAGS)),)
SRC += $(wildcard surface_tension/*.c)
endif
OBJ := $(patsubst %.c,$(BUILD)/%.o,$(SRC))
LIBOBJ := $(filter-out $(BUILD)/src/main.o,$(OBJ))
# Unit tests: common_*.c for every configuration, sph_*/mfm_*/st_*/walls_*.c for builds with that method or module.
UNIT_SRC := $(wildcard tests/unit/common_*.c)
ifneq ($(filter HYDRO_SPH,$(FLAGS)),)
UNIT_SRC += $(wildcard tests/unit/sph_*.c)
endif
ifneq ($(filter HYDRO_MESHLESS_FINITE_MASS,$(FLAGS)),)
UNIT_SRC += $(wildcard tests/unit/mfm_*.c)
endif
ifneq ($(filter SURFACE_TENSION,$(FLAGS)),)
UNIT_SRC += $(wildcard tests/unit/st_*.c)
endif
ifneq ($(filter BOX_BND_PARTICLES,$(FLAGS)),)
UNIT_SRC += $(wildcard tests/unit/walls_*.c)
endif
UNIT_TESTS := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(UNIT_SRC))

VENV := .venv
PY   := $(VENV)/bin/python

.PHONY: all check-config print-build unit-tests deps venv test compare fuzz fuzz-build fuzz-merge fuzz-replay clean
all: $(EXEC)

check-config:
	@test -f "$(CONFIG)" || { echo "make: CONFIG=$(CONFIG): no such file" >&2; exit 1; }
	@test "$(NMETHOD)" = 1 || { echo "make: $(CONFIG) must set exactly one of HYDRO_SPH and HYDRO_MESHLESS_FINITE_MASS (it sets $(NMETHOD))" >&2; exit 1; }
	@pkg-config --exists $(PKGS) || { echo "make: pkg-config finds no $(PKGS); run 'make deps'" >&2; exit 1; }

# config.h is rewritten only when the flags change, so unchanged configs do not rebuild.
$(BUILD)/config.h: $(CONFIG) src/make_config.sh | check-config
	@mkdir -p $(BUILD)
	@sh src/make_config.sh $(CONFIG) > $@.tmp
	@if cmp -s $@.tmp $@; then rm $@.tmp; else mv $@.tmp $@; fi

# The batched pair passes (src/pair_batch.c, hydro/mfm/mfm_batch.c, hydro/sph/sph_batch.c) and the
# time-step criterion over a block (src/timestep.c) vectorise only with sqrt free of errno and
# selects that may evaluate both sides; no value changes (nothing is reordered or contracted).
# The rest of the program keeps the default floating-point options (the whole program with
# -fno-math-errno measured no faster: the error branch after each square root is never taken).
# Objects depend on this Makefile, so a change of flags rebuilds.
$(BUILD)/src/pair_batch.o $(BUILD)/src/timestep.o $(BUILD)/hydro/mfm/mfm_batch.o $(BUILD)/hydro/sph/sph_batch.o: CFLAGS += -fno-math-errno -fno-trapping-math

$(BUILD)/%.o: %.c $(BUILD)/config.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

$(EXEC): $(OBJ)
	@mkdir -p $(dir $(abspath $@))
	$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(BUILD)/tests/%: tests/unit/%.c $(wildcard tests/unit/*.h) $(LIBOBJ) $(BUILD)/config.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(LDFLAGS) $< $(LIBOBJ) -o $@ $(LDLIBS)

# C unit tests of one configuration, built into its build folder.
print-build:
	@echo $(BUILD)

unit-tests: $(UNIT_TESTS)
	@for t in $(UNIT_TESTS); do echo $$t; done > $(BUILD)/unit_tests.list

-include $(OBJ:.o=.d)

# ---- set-up and the two commands ----
deps:
	@sh .ci/install-deps

# The pinned packages, then the project itself in editable mode (pyproject.toml): ics, analysis
# and benchmarks import from any directory, and read this checkout's files.
$(PY): requirements.txt pyproject.toml
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q -r requirements.txt
	$(VENV)/bin/pip install -q --no-deps -e .
	@touch $(PY)

venv: deps $(PY)

test: venv
	$(PY) -m pytest -q -rs tests

# Small MFM-vs-SPH comparison (2D kh_jet and the oscillating droplet; benchmarks/presets.py
# 'small'; estimated 0.20 CPU hours, README.md says what it took); prints where report.html and
# report.md are.
compare: venv
	$(PY) -m benchmarks compare --preset small --force --out benchmarks/results/compare_small

# Fuzzing (libFuzzer, clang): the parameter parser, the IC reader and the restart reader, FUZZ_SECONDS each,
# corpora in tests/fuzz/corpus_*; findings would be written to build/fuzz/. fuzz-build only
# builds the three harnesses (the test suite builds them and replays the corpora).
FUZZ_SECONDS ?= 600
FUZZ_BUILD := build/fuzz
FUZZ_SRC := src/params.c src/runparams.c src/io.c src/particles.c src/mpiutil.c src/timeline.c src/restart.c src/domain.c src/cells.c
FUZZ_COMMON = -g -O1 -D_DEFAULT_SOURCE -Isrc -I. $(shell pkg-config --cflags $(PKGS))
FUZZ_CC = OMPI_CC=clang mpicc -fsanitize=fuzzer,address,undefined -I$(FUZZ_BUILD) $(FUZZ_COMMON)
fuzz-build: deps
	@command -v clang >/dev/null || { echo "make fuzz needs clang (apt-get install clang libclang-rt-14-dev)"; exit 1; }
	@mkdir -p $(FUZZ_BUILD) tests/fuzz/corpus_params tests/fuzz/corpus_ic tests/fuzz/corpus_restart
	sh src/make_config.sh tests/configs/sph2d.sh > $(FUZZ_BUILD)/config.h
	$(FUZZ_CC) tests/fuzz/fuzz_params.c $(FUZZ_SRC) -o $(FUZZ_BUILD)/fuzz_params $(LDLIBS)
	$(FUZZ_CC) tests/fuzz/fuzz_ic.c $(FUZZ_SRC) -o $(FUZZ_BUILD)/fuzz_ic $(LDLIBS)
	$(FUZZ_CC) tests/fuzz/fuzz_restart.c $(FUZZ_SRC) -o $(FUZZ_BUILD)/fuzz_restart $(LDLIBS)

# The same harnesses with gcc and a replay main() instead of libFuzzer: tests/test_fuzz_corpora.py
# runs the committed corpora through them under AddressSanitizer and UBSan (no clang needed).
FUZZ_REPLAY_BUILD := build/fuzz-replay
FUZZ_REPLAY_CC = mpicc -fsanitize=address,undefined -fno-omit-frame-pointer -I$(FUZZ_REPLAY_BUILD) $(FUZZ_COMMON)
fuzz-replay: deps
	@mkdir -p $(FUZZ_REPLAY_BUILD)
	sh src/make_config.sh tests/configs/sph2d.sh > $(FUZZ_REPLAY_BUILD)/config.h
	$(FUZZ_REPLAY_CC) tests/fuzz/fuzz_params.c tests/fuzz/replay_main.c $(FUZZ_SRC) -o $(FUZZ_REPLAY_BUILD)/replay_params $(LDLIBS)
	$(FUZZ_REPLAY_CC) tests/fuzz/fuzz_ic.c tests/fuzz/replay_main.c $(FUZZ_SRC) -o $(FUZZ_REPLAY_BUILD)/replay_ic $(LDLIBS)
	$(FUZZ_REPLAY_CC) tests/fuzz/fuzz_restart.c tests/fuzz/replay_main.c $(FUZZ_SRC) -o $(FUZZ_REPLAY_BUILD)/replay_restart $(LDLIBS)

fuzz: fuzz-build
	cd $(FUZZ_BUILD) && ./fuzz_params -max_total_time=$(FUZZ_SECONDS) -artifact_prefix=./ $(CURDIR)/tests/fuzz/corpus_params
	cd $(FUZZ_BUILD) && ASAN_OPTIONS=detect_leaks=0 ./fuzz_ic -max_total_time=$(FUZZ_SECONDS) -artifact_prefix=./ \
	  $(CURDIR)/tests/fuzz/corpus_ic
	cd $(FUZZ_BUILD) && ASAN_OPTIONS=detect_leaks=0 ./fuzz_restart -max_total_time=$(FUZZ_SECONDS) -artifact_prefix=./ \
	  $(CURDIR)/tests/fuzz/corpus_restart

# Minimise the committed corpora (libFuzzer -merge=1): keep the smallest set of inputs that
# covers every edge the whole corpus covers; the replay test then runs only those.
fuzz-merge: fuzz-build
	for h in params ic restart; do \
	  rm -rf $(FUZZ_BUILD)/merged_$$h && mkdir -p $(FUZZ_BUILD)/merged_$$h && \
	  (cd $(FUZZ_BUILD) && ASAN_OPTIONS=detect_leaks=0 ./fuzz_$$h -merge=1 merged_$$h $(CURDIR)/tests/fuzz/corpus_$$h) && \
	  rm -rf tests/fuzz/corpus_$$h && cp -r $(FUZZ_BUILD)/merged_$$h tests/fuzz/corpus_$$h || exit 1; \
	done

clean:
	rm -rf build
