# quadlab — the two commands of the README, and a few helpers.
#   make run    install what is missing, build, run the bundled studies into out/
#   make test   install what is missing, build, run the whole suite (ctest)
PRESET ?= release
BIN := build/$(PRESET)/bin/quadlab

.PHONY: all deps build test run bench fuzz firmware docs clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET)

test: build
	@ctest --preset $(PRESET)

run: build
	@bash scripts/run-studies.sh $(BIN) out

bench: build
	@for b in build/$(PRESET)/bench/*_bench; do echo "== $$b"; $$b; done

# libFuzzer targets (fuzz/), built with clang in build/fuzz; each runs FUZZ_SECONDS.
FUZZ_SECONDS ?= 60
fuzz:
	@bash scripts/install-deps.sh --fuzz
	@bash fuzz/run.sh $(FUZZ_SECONDS)

# The rig firmware (issue 7): generate the sketch from the study's design and build it for the ATmega328P
# (ELF, HEX, flash/RAM use) into out/firmware/; then
#   build/release/bin/quadlab pil $(FIRMWARE_DESIGN) --elf out/firmware/build/quadlab_rig.elf
FIRMWARE_DESIGN ?= examples/rig-1dof/study.yaml
firmware: build
	@bash firmware/make-firmware.sh $(BIN) $(FIRMWARE_DESIGN) out/firmware

# API reference (Doxygen over include/, docs/Doxyfile) into build/docs/html; fails on any warning.
docs: deps
	@bash docs/doxygen_check.sh build/docs

clean:
	rm -rf build out
