# The README's commands. Thin: installs through scripts/, configures and builds through CMake presets.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DAEROSENS_WERROR=ON
endif
AEROSENS := $(BUILD_DIR)/apps/aerosens
DEMO_DIR ?= out/demo
PREFIX ?= /usr/local

.PHONY: deps configure build program test demo install bench clean format

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Only the aerosens program and the libraries it links (no tests, no benchmarks).
program: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target aerosens

test: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The demo runs only the program (scripts/demo.sh: sweep and report), so it builds only that.
demo: program
	@bash scripts/demo.sh $(AEROSENS) $(DEMO_DIR)

# Libraries, headers, CMake package, program, Python module (when built), configs and docs under
# PREFIX (docs/library.md); builds only what it installs.
install: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target aerosens_installed
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

bench:
	@$(MAKE) --no-print-directory PRESET=release build
	@bash scripts/bench.sh $(BUILD_DIR)

clean:
	rm -rf build out

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i
