# lvstab — entry points. Each target installs what is missing, configures and builds
# as needed, so that it works on a fresh Debian machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DLVSTAB_WERROR=ON
DEMO_MODEL ?= examples/stage1_60s.yaml

.PHONY: all deps configure build test demo bench lint format clean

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

lint: build
	bash scripts/lint.sh $(BUILD_DIR)

format:
	bash scripts/check-format.sh --fix

clean:
	rm -rf $(BUILD_DIR)
