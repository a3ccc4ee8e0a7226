# Entry points for people and CI. `make test` builds and runs every test; `make reproduce` runs the
# main job. Both install missing Debian packages first and configure and build as needed, so each
# works on a fresh Debian 12 machine and again on a second run. The real build is CMake (presets).
PRESET ?= release
BUILD_DIR := build/$(PRESET)
MCSWARM := $(BUILD_DIR)/apps/mcswarm/mcswarm
RESULTS ?= results

.PHONY: all deps configure build test reproduce bench test-asan clean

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

test-asan:
	$(MAKE) test PRESET=asan

clean:
	rm -rf build
