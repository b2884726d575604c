# The two commands of the README. Both are idempotent: dependencies are installed only when
# missing, and the build is incremental.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEMO_SCENARIO ?= scenarios/examples/explore.json
DEMO_OUT ?= out/demo

.PHONY: all deps build demo test test-asan bench clean

all: build

deps:
	bash scripts/install-deps.sh

build: deps
	cmake --preset $(PRESET)
	cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	$(BUILD_DIR)/mite run $(DEMO_SCENARIO) --out $(DEMO_OUT)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

# The sanitizer subset (docs/RELIABILITY.md, "Sanitizers"): mite, the hardening tests and the
# fuzz targets built with ASan + UBSan; the tests labelled asan-ci (hostile input, long runs,
# interruption through the whole binary) and fuzz (every parser on its seed corpus and past
# crashes) run under them. The whole suite: `ctest --preset asan` after a full build.
test-asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS) --target mite test_hardening mite_fuzz_targets
	ctest --preset asan -j $(JOBS) -L 'asan-ci|fuzz'

bench: build
	@for b in $(BUILD_DIR)/bench/bench_*; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

clean:
	rm -rf build out
