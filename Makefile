# quadlab — the two commands of the README, and a few helpers.
#   make run    install what is missing, build, run the bundled studies into out/
#   make test   install what is missing, build, run the whole suite (ctest)
PRESET ?= release
BIN := build/$(PRESET)/bin/quadlab

.PHONY: all deps build test run bench clean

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

clean:
	rm -rf build out
