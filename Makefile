# A thin wrapper over CMake.  `make demo` and `make test` each install missing
# packages (tools/install-deps.sh), configure and build in build/, then run.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
ifneq ($(CI),)
CMAKE_FLAGS += -DIRID_WERROR=ON
endif

.PHONY: all deps configure build demo test test-asan gallery bench bench-quick clean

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

# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (host code;
# leak checking is off because the OpenCL driver keeps allocations alive).
test-asan: deps
	@cmake -S . -B build-asan -DIRID_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug $(CMAKE_FLAGS)
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
		ctest --output-on-failure -j $(JOBS)

# Every scene at its documented size: docs/gallery/*.png and times.md.
gallery: build
	sh tools/gallery.sh ./$(BUILD)/irid

# Every benchmark: bench/REPORT.md and bench/plots/*.png (bench/README.md;
# about 30 minutes on 2 cores). bench-quick: the same with small settings.
bench: build
	sh bench/run.sh $(BUILD)

bench-quick: build
	sh bench/run.sh --quick $(BUILD)

clean:
	rm -rf $(BUILD) build-asan
