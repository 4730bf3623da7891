# lvstab — entry points. Each target installs what is missing, configures and builds
# as needed, so that it works on a fresh Debian machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLVSTAB_WERROR=ON
DEMO_MODEL ?= examples/stage1_60s.yaml

FUZZ_MUTANTS ?= 2000
FUZZ_SEED ?= 18
FUZZ_TIME_LIMIT ?= 20
SANITIZE_DIR ?= build-sanitize
SANITIZE_FLAGS = -O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

.PHONY: all deps configure build test demo bench lint format clean fuzz sanitize

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: | deps
	cmake -S . -B $(BUILD_DIR) -G Ninja $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

demo: configure
	cmake --build $(BUILD_DIR) --target lvstab -j $(JOBS)
	./$(BUILD_DIR)/lvstab pogo $(DEMO_MODEL)

bench: configure
	cmake --build $(BUILD_DIR) --target lvstab_bench -j $(JOBS)
	./$(BUILD_DIR)/lvstab_bench --benchmark_min_time=0.2

# Mutation fuzzing at length: FUZZ_MUTANTS mutants of the examples (make test runs 300).
fuzz: configure
	cmake --build $(BUILD_DIR) --target lvstab -j $(JOBS)
	python3 tests/fuzz/fuzz.py --lvstab $(BUILD_DIR)/lvstab --mutants $(FUZZ_MUTANTS) \
	  --seed $(FUZZ_SEED) --time-limit $(FUZZ_TIME_LIMIT) --jobs $(JOBS)

# AddressSanitizer + UndefinedBehaviorSanitizer build in $(SANITIZE_DIR): the unit tests and
# the short fuzz budget. consumer_package and python_tests are left out: an outside project
# linking the instrumented static libraries without the sanitizer runtime, and a plain python3
# loading an instrumented module, cannot run in this build (they are not sanitizer findings).
sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
	  -DLVSTAB_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)"
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=1 \
	  ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS) \
	  -E "format_check|consumer_package|python_tests"

lint: build
	bash scripts/lint.sh $(BUILD_DIR)

format:
	bash scripts/check-format.sh --fix

clean:
	rm -rf $(BUILD_DIR)
