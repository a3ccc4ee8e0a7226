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

configure: deps
	@test -f $(BUILD_DIR)/build.ninja || cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET)

test: build
	ctest --preset $(PRESET)

reproduce: build
	$(MCSWARM) arena --seed 1 --svg $(RESULTS)/arena-seed1.svg

bench: build
	@for b in $(BUILD_DIR)/bench/*_bench; do $$b; done

test-asan:
	$(MAKE) test PRESET=asan

clean:
	rm -rf build
