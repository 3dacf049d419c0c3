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

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (preset "asan": -O1, line
# tables; a separate build in $(ASAN_DIR)), as CI runs it after `make test`. Any sanitizer report
# fails its test (UBSan does not recover; LeakSanitizer is on). Not run under the sanitizers:
#   report.browser.*     headless Chromium renders finished HTML pages: no quadlab code runs, and
#                        it is the slowest part of the suite (the same tests run in `make test`);
#   install.downstream_* builds a downstream project without -fsanitize against the installed,
#                        instrumented archive, which cannot link (packaging is checked by `make test`).
# Leaks inside Debian's libsimavr (never freed by simavr itself) are suppressed: tests/sanitizers/lsan.supp.
# The Python extension is not built with the preset (the interpreter would need libasan
# preloaded), so python.* tests do not exist there.
ASAN_DIR ?= build/asan
ASAN_EXCLUDE ?= ^(report[.]browser[.]|install[.]downstream)
.PHONY: test-asan
test-asan: deps
	@cmake --preset asan -B $(ASAN_DIR) >/dev/null
	@cmake --build $(ASAN_DIR) -j2
	@cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest -j2 --timeout 900 --output-on-failure -E '$(ASAN_EXCLUDE)'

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
