# A thin wrapper over CMake.  `make demo` and `make test` each install missing
# packages (tools/install-deps.sh), configure and build in build/, then run.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
ifneq ($(CI),)
CMAKE_FLAGS += -DIRID_WERROR=ON
endif

.PHONY: all deps configure build demo test test-asan clean

all: build

deps:
	@bash tools/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/irid devices
	./$(BUILD)/irid selftest
	./$(BUILD)/irid film --preset buprestid --lambda 400:700:20 --chart $(BUILD)/buprestid-chart.png

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (host code;
# leak checking is off because the OpenCL driver keeps allocations alive).
test-asan: deps
	@cmake -S . -B build-asan -DIRID_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug $(CMAKE_FLAGS)
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
		ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) build-asan
