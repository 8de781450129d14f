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
# renders the demo scene, describes it, segments it and scores the regions.
run: build
	@mkdir -p $(OUT)
	$(CLI) synth data/demo.scene.json -o $(OUT)/demo
	$(CLI) info $(OUT)/demo.depth.png
	$(CLI) segment $(OUT)/demo.depth.png --labels $(OUT)/demo.regions.png --debug $(OUT)/demo.debug
	$(CLI) eval $(OUT)/demo.regions.png $(OUT)/demo > $(OUT)/demo.eval.json
	@python3 -c "import json; h = json.load(open('$(OUT)/demo.eval.json'))['hoover']; print('regions scored (Hoover et al., tolerance 0.8): %d of %d true faces correct, %d over, %d under, %d missed, %d noise; mean angle %.2f deg' % (h['correct'], h['gt_regions'], h['over'], h['under'], h['missed'], h['noise'], h['angle_mean_deg'] or 0))" 2>/dev/null || echo "scores: $(OUT)/demo.eval.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	@for b in $(BUILD)/benchmarks/*_benchmark; do $$b; done

format:
	clang-format -i --style=Google $$(git ls-files '*.cc' '*.h')

clean:
	rm -rf $(BUILD) $(OUT)
