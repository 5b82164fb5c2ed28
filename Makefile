# ismc: the two quick-start commands are `make demo` and `make test`.
SHELL := /bin/bash
JOBS ?= $(shell nproc)
BUILD := build
BUILD_ASAN := build-asan
BUILD_FUZZ := build-fuzz
CMAKE_FLAGS ?=

.PHONY: all deps configure build program demo test test-release test-asan test-fuzz bench clean firmware

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

# Everything: the library, the program, the tests and the benchmarks.
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The program alone (what the demo runs): no test or benchmark is compiled for it.
program: configure
	@cmake --build $(BUILD) -j $(JOBS) --target ismc

demo: program
	@scripts/demo $(BUILD)/bin/ismc out

# The Cortex-M3 images (firmware/, a separate CMake project with the cross toolchain) and their sizes.
# scripts/install-deps installs the cross tools, so the tests always build them first (tests/firmware boots one
# in QEMU).
FIRMWARE_BUILD := $(BUILD)/firmware

firmware: deps
	@cmake -S firmware -B $(FIRMWARE_BUILD) -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/firmware/cmake/arm-none-eabi.cmake >/dev/null
	@cmake --build $(FIRMWARE_BUILD) -j $(JOBS) >/dev/null
	@arm-none-eabi-size $(FIRMWARE_BUILD)/ismc-lpc1768.elf $(FIRMWARE_BUILD)/ismc-mps2.elf

# Release tests, then the same tests under AddressSanitizer and UndefinedBehaviorSanitizer. The sanitizer tree
# is compiled at -O1 with line tables only (-g1): the checks are the same, the compile time about half of -O2 -g
# (docs/PERFORMANCE.md, "Build time").
ASAN_CXX_FLAGS := -O1 -g1 -DNDEBUG
test: test-release test-asan test-fuzz

test-release: build firmware
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-asan: deps firmware
	@cmake -S . -B $(BUILD_ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_CXX_FLAGS)" \
	  -DISMC_SANITIZE=ON -DISMC_BUILD_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD_ASAN) -j $(JOBS)
	@ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1 \
	 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	 ctest --test-dir $(BUILD_ASAN) --output-on-failure -j $(JOBS)

# The fuzz targets (tests/fuzz, docs/reliability.md): a tree of their own, clang with libFuzzer, ASan and UBSan,
# holding only the targets and the library sources they reach; CTest runs each for a fixed number of executions
# and over its regression inputs. scripts/fuzz runs them for longer.
FUZZ_CXX ?= clang++-14
test-fuzz: deps
	@CXX=$(FUZZ_CXX) cmake -S . -B $(BUILD_FUZZ) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DISMC_FUZZ=ON -DISMC_BUILD_TESTS=OFF -DISMC_BUILD_BENCH=OFF -DISMC_BUILD_PYTHON=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD_FUZZ) -j $(JOBS)
	@ctest --test-dir $(BUILD_FUZZ) --output-on-failure -j $(JOBS)

bench: build
	@for b in $(BUILD)/bin/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_FUZZ) out
