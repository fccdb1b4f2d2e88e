# The README's two commands: `make demo` and `make test`. Both install missing packages,
# configure and build first, so they work from a fresh clone.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
RENDER := $(BUILD_DIR)/samples/render/penumbra-render

.PHONY: all deps configure build demo test test-asan fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	@mkdir -p out
	$(RENDER) --width 960 --height 540 --spp 24 --quality hybrid --aperture 0.2 --focus-at 300,340 --out out/demo.png
	@echo "wrote out/demo.png"

test: build
	ctest --preset $(PRESET) -j $(JOBS)

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan:
	@$(MAKE) --no-print-directory test PRESET=asan

# libFuzzer targets (tests/fuzz/README.md): clang and its fuzzer runtime only for this, the
# fuzz preset's build, then each target for FUZZ_SECONDS under ASan and UBSan.
FUZZ_SECONDS ?= 60
fuzz: deps
	@bash scripts/install-deps.sh --fuzz
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)
	@bash tests/fuzz/run-fuzzers.sh build/fuzz $(FUZZ_SECONDS)

clean:
	rm -rf build out
