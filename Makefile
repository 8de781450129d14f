# Quick-start wrapper (README): `make run` and `make test` on a fresh
# Debian 12 machine. Both install what is missing, then build in build/.
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= out
CLI := $(BUILD)/rangebrep

.PHONY: all deps configure build run test bench format clean

all: build

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The main job on the bundled demo scene. Until the reconstruction lands it
# renders the demo scene, describes it, and scores its ground truth.
run: build
	@mkdir -p $(OUT)
	$(CLI) synth data/demo.scene.json -o $(OUT)/demo
	$(CLI) info $(OUT)/demo.depth.png
	$(CLI) eval $(OUT)/demo.gt.off $(OUT)/demo > $(OUT)/demo.eval.json
	@echo "ground truth scored against itself: $(OUT)/demo.eval.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	@for b in $(BUILD)/benchmarks/*_benchmark; do $$b; done

format:
	clang-format -i --style=Google $$(git ls-files '*.cc' '*.h')

clean:
	rm -rf $(BUILD) $(OUT)
