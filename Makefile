# Entry points; CMake does the real work in build/.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

SANITIZE_BUILD ?= build-sanitize
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 30
FUZZ_TARGETS ?= scene nifti nrrd raw_volume mesh deflector_arg image

.PHONY: all deps configure demo test test-sanitize fuzz bench clean

all: configure
	cmake --build $(BUILD) -j $(JOBS)

deps:
	@scripts/install-deps

configure: deps
	@test -f $(BUILD)/CMakeCache.txt || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

demo: all
	@mkdir -p out
	$(BUILD)/deflect render examples/box_bump.json -o out/box_bump.png
	@echo "wrote out/box_bump.png"

test: all
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The whole test suite under ASan + UBSan, in its own lean build (no benchmarks).
# Leaks inside OpenImageIO and assimp that we cannot fix are suppressed (fuzz/lsan.supp).
test-sanitize: deps
	@test -f $(SANITIZE_BUILD)/CMakeCache.txt || cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		-DDEFLECT_SANITIZE=ON -DDEFLECT_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		LSAN_OPTIONS=suppressions=$(CURDIR)/fuzz/lsan.supp ctest --output-on-failure -j $(JOBS)

# libFuzzer targets (docs/reliability.md), clang only, in their own build:
# FUZZ_SECONDS each (7 targets x 30 s by default), FUZZ_TARGETS to pick some.
fuzz: deps
	@test -f $(FUZZ_BUILD)/CMakeCache.txt || CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) \
		-DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEFLECT_FUZZ=ON -DBUILD_TESTING=OFF -DDEFLECT_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	scripts/run-fuzzers $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: all
	$(BUILD)/bench/deflect_bench --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD) out
