# Entry points; CMake does the real work in build/.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure demo test bench clean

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

bench: all
	$(BUILD)/bench/deflect_bench --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD) out
