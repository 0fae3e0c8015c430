# A thin wrapper over CMake.  `make demo` and `make test` each install missing
# packages (tools/install-deps.sh), configure and build in build/, then run.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
ifneq ($(CI),)
CMAKE_FLAGS += -DIRID_WERROR=ON
endif

.PHONY: all deps configure build demo test test-slurm test-asan fuzz-build fuzz fuzz-replay gallery bench bench-quick clean

all: build

deps:
	@bash tools/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: render the default scene (Fig. 6(a) plates) to EXR and PNG.
demo: build
	./$(BUILD)/irid devices
	./$(BUILD)/irid render scenes/plates-uniform.json -o $(BUILD)/plates-uniform.exr --png $(BUILD)/plates-uniform.png
	./$(BUILD)/irid film --preset buprestid --chart $(BUILD)/buprestid-chart.png > $(BUILD)/buprestid.csv

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# tools/slurm/render-array.sh on a real one-node Slurm that tests/slurm_real.sh
# installs (slurm-wlm, munge; as root), starts on localhost and stops again:
# the plates as an 8-task array merge to the one-shot render's bytes, and a
# cancelled task fails the merge, naming the tile (under a minute when warm).
test-slurm: build
	bash tests/slurm_real.sh $(BUILD)

# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (host code;
# leak checking is off because the OpenCL driver keeps allocations alive).
test-asan: deps
	@cmake -S . -B build-asan -DIRID_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug $(CMAKE_FLAGS)
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
		ctest --output-on-failure -j $(JOBS)

# The libFuzzer targets (tests/fuzz/README.md), built with clang, ASan and
# UBSan in build-fuzz/.  `make fuzz` runs each for FUZZ_SECONDS (one at a
# time), new crashes going to tests/fuzz/regress/TARGET/; `make fuzz-replay`
# replays every target's corpus and regression inputs once.
FUZZ_SECONDS ?= 60
fuzz-build: deps
	@cmake -S . -B build-fuzz -DIRID_FUZZ=ON -DCMAKE_C_COMPILER=clang -DIRID_BUILD_TESTS=OFF \
		-DIRID_BUILD_BENCH=OFF -DCMAKE_C_FLAGS=-Wno-unknown-warning-option $(CMAKE_FLAGS)
	@cmake --build build-fuzz -j $(JOBS)

fuzz: fuzz-build
	FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_BUILD=$(CURDIR)/build-fuzz bash tests/fuzz/run.sh fuzz

fuzz-replay: fuzz-build
	FUZZ_BUILD=$(CURDIR)/build-fuzz bash tests/fuzz/run.sh replay

# Every scene at 1280x720, checked against 4x the samples (mean CIEDE2000 at
# most 1 over the objects' pixels, else it fails), Fig. 6 side by side and two
# animations: docs/gallery/ and times.md (about 40 minutes on 2 cores).
gallery: build
	sh tools/gallery.sh ./$(BUILD)/irid ./$(BUILD)/irid-bench

# Every benchmark: bench/REPORT.md and bench/plots/*.png (bench/README.md;
# about 30 minutes on 2 cores, plus about 40 for converge and 20 for the Mitsuba peer). bench-quick: the same with small settings.
bench: build
	sh bench/run.sh $(BUILD)

bench-quick: build
	sh bench/run.sh --quick $(BUILD)

clean:
	rm -rf $(BUILD) build-asan build-fuzz
