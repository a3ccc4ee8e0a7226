# Entry points for people and CI. `make test` builds and runs every test; `make reproduce` runs the
# main job. Both install missing Debian packages first and configure and build as needed, so each
# works on a fresh Debian 12 machine and again on a second run. The real build is CMake (presets).
PRESET ?= release
BUILD_DIR := build/$(PRESET)
MCSWARM := $(BUILD_DIR)/apps/mcswarm/mcswarm
RESULTS ?= results

.PHONY: all deps configure build test reproduce bench test-sanitize sanitize-runs test-clang fuzz docs clean

all: build

deps:
	@scripts/ensure-deps.sh
	@scripts/ensure-viewer-deps.sh

configure: deps
	@test -f $(BUILD_DIR)/build.ninja || cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET)

test: build
	ctest --preset $(PRESET)

# The paper's study from the built-in config, figures and tables in $(RESULTS)/. Resumable: after an
# interruption the same command does only the runs that are missing. ARGS passes further options,
# e.g. make reproduce ARGS="--arenas 10".
reproduce: build
	$(MCSWARM) reproduce --out $(RESULTS) $(ARGS)

bench: build
	@for b in $(BUILD_DIR)/bench/*_bench; do $$b; done

# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (the `sanitize` preset: clang
# 14, tests, program and fuzz harnesses in one build).
test-sanitize:
	scripts/ci-stages.sh sanitize-tests

# Whole runs, the radio alone, the analysis and a small sweep with the sanitized program.
sanitize-runs:
	scripts/ci-stages.sh sanitize-runs

# Every libFuzzer harness of fuzz/ for FUZZ_SECONDS each (the `sanitize` build; fails on any finding).
FUZZ_SECONDS ?= 60
fuzz:
	scripts/fuzz.sh $(FUZZ_SECONDS)

# docs/config.md, generated from the key table (a test checks that it is up to date).
docs: configure
	cmake --build --preset $(PRESET) --target mcswarm_cli
	$(MCSWARM) config docs --out docs/config.md

# The library and tests built with clang instead of g++: the same tests, known answers and
# golden fingerprints must pass, i.e. the results do not depend on the compiler (docs/determinism.md).
test-clang:
	$(MAKE) test PRESET=clang

clean:
	rm -rf build
