# Morpho's top-level makefile, as Blender has one: thin wrappers around CMake, ctest and pytest.
# Every target installs what it needs first (scripts/install_deps.sh is idempotent).

BUILD_DIR ?= build
PYTHON    ?= /usr/bin/python3
BLENDER   ?= blender
JOBS      ?= $(shell nproc)
export MORPHO_BUILD_DIR := $(abspath $(BUILD_DIR))
export MORPHO_BLENDER := $(BLENDER)

SANITIZE_DIR ?= build-sanitize
FUZZ_CASES ?= 10000
FUZZ_SEED  ?= 1
# The sanitizer runtimes for an uninstrumented Python loading the instrumented module.
ASAN_PRELOAD = $(shell gcc -print-file-name=libasan.so) $(shell gcc -print-file-name=libubsan.so)
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

.PHONY: all deps configure build test test-cpp test-python test-sanitize test-mutations fuzz demo scenes bench bench-table1 \
	bench-accuracy bench-gi bench-textures bench-textures-speed bench-stability bench-viewport bench-motion farm-up farm-down bench-farm clean

all: build

deps:
	@scripts/install_deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=/usr/bin/python3.11

# The module lands in $(BUILD_DIR)/python, the add-on in $(BUILD_DIR)/addon and $(BUILD_DIR)/morpho_addon.zip.
build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

test-cpp: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure --no-tests=error -j$(JOBS)

# pytest exits 5 when it collects nothing, which fails make as any non-zero exit does.
# MORPHO_REQUIRE_FARM: the farm tests fail, not skip, where Slurm is missing (install_deps.sh installs it).
test-python: build
	MORPHO_REQUIRE_FARM=1 $(PYTHON) -m pytest -q tests

test: test-cpp test-python

# Fuzz the core (tests/fuzz/fuzz.py): FUZZ_CASES malformed inputs, each in a worker subprocess;
# fails on a crash, a hang (> 20 s) or a broken rule. The first 2500 also run in `make test`.
fuzz: build
	$(PYTHON) tests/fuzz/fuzz.py --cases $(FUZZ_CASES) --seed $(FUZZ_SEED) --jobs $(JOBS)

# The C++ tests built once with AddressSanitizer + UndefinedBehaviorSanitizer (separate build
# directory), then the fuzz subset against the instrumented module (libasan preloaded).
test-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMORPHO_SANITIZE=ON -DMORPHO_BUILD_BENCH=OFF \
	  -DPython_EXECUTABLE=/usr/bin/python3.11
	cmake --build $(SANITIZE_DIR) -j$(JOBS) --target morpho_tests morpho_core
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_DIR) --output-on-failure --no-tests=error
	$(SANITIZE_ENV) LD_PRELOAD="$(ASAN_PRELOAD)" MORPHO_BUILD_DIR=$(abspath $(SANITIZE_DIR)) \
	  $(PYTHON) tests/fuzz/fuzz.py --cases $(or $(SANITIZE_FUZZ_CASES),1000) --seed $(FUZZ_SEED) --jobs $(JOBS) --hang-seconds 60

# Deliberate bugs against the suite (a bench, not CI): which tests catch each (docs/TESTING.md).
# MUTATION_ARGS passes options, e.g. MUTATION_ARGS="--cpp --update-docs" or "--only spectrum_scaled".
test-mutations: build
	$(PYTHON) tests/mutations/run.py $(MUTATION_ARGS)

# Every scene of blend_scenes/ as a .blend (and scenes.json with triangle counts) in build/scenes.
scenes: build
	BLENDER_USER_SCRIPTS=$(MORPHO_BUILD_DIR)/addon $(BLENDER) -b --factory-startup --python blend_scenes/build_all.py -- --output-dir $(MORPHO_BUILD_DIR)/scenes

demo: build
	$(PYTHON) scripts/render_demo.py --blender $(BLENDER) --output out/demo.png

bench: build
	$(PYTHON) bench/run_bench.py

# Dong et al. 2006 Table 1 on the blend_scenes figures: writes docs/table1.csv and the Table 1
# block of docs/PERFORMANCE.md. BENCH_ARGS passes options (e.g. BENCH_ARGS="--runs 5").
bench-table1: build
	$(PYTHON) bench/table1.py --update-docs $(BENCH_ARGS)

# Time vs CIEDE2000 against full spectral at 1 nm: docs/accuracy.csv, docs/accuracy.png and the
# accuracy block of docs/PERFORMANCE.md.
bench-accuracy: build
	$(PYTHON) bench/accuracy.py --update-docs $(BENCH_ARGS)

# Motion blur on a deforming 1M-triangle mesh against the static one (BVH build, frame time):
# the motion-blur block of docs/PERFORMANCE.md.
bench-motion: build
	$(PYTHON) bench/bench_motion.py --update-docs $(BENCH_ARGS)

# Global illumination against Cycles (issue 10): relative RMSE against converged references vs
# render time for both engines on the Cornell box, Fig. 2a and the interior, interleaved;
# docs/gi.csv, docs/gi.png and the gi block of docs/PERFORMANCE.md (with the path-ray rate).
bench-gi: build
	$(PYTHON) bench/gi.py --update-docs $(BENCH_ARGS)

# Image textures (issue 11): 16 textures of 4096^2 (8-bit) under the texture cache's limit, RSS
# growth measured from /proc (PNG, TIFF, packed pixels); the textures-memory block of docs/PERFORMANCE.md.
bench-textures: build
	$(PYTHON) bench/textures_memory.py --update-docs $(BENCH_ARGS)

# Image textures against Cycles (issue 11): a textured room (4K/2K PNG, TIFF, EXR, a normal map;
# Linear and Cubic) rendered by Morpho and Cycles at equal samples, textured and with constant
# colours, interleaved; the texture cost per engine: the textures-speed block of docs/PERFORMANCE.md.
bench-textures-speed: build
	$(PYTHON) bench/textures_speed.py --update-docs $(BENCH_ARGS)

# Error vs configuration where spectral methods fail (docs/STABILITY.md): docs/stability.png + .csv.
bench-stability: build
	$(PYTHON) bench/stability_chart.py --out-dir docs

# The Rendered viewport's floors (issue 12) on Fig. 1 in the real Blender UI under xvfb-run:
# the viewport block of docs/PERFORMANCE.md. BENCH_ARGS passes options (e.g. "--runs 2").
bench-viewport: scenes
	$(PYTHON) bench/bench_viewport.py --update-docs $(BENCH_ARGS)

# A single-node Slurm cluster on this machine (munged, slurmctld, slurmd; everything under
# $(BUILD_DIR)/farm), for farm/morpho-farm (docs/FARM.md). Idempotent; farm-down cancels its jobs.
FARM_DIR ?= $(BUILD_DIR)/farm
farm-up: deps
	$(PYTHON) farm/local_cluster.py up --dir $(FARM_DIR)

farm-down:
	$(PYTHON) farm/local_cluster.py down --dir $(FARM_DIR)

# The farm's costs (docs/FARM.md): per-task overhead, two 1-CPU tasks in parallel vs one after the
# other, a 4K frame in 16 tiles vs whole, on a cluster of its own in $(BUILD_DIR)/farm-bench.
bench-farm: build
	$(PYTHON) bench/farm_bench.py --update-docs $(BENCH_ARGS)

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR) out
