# Quick-start wrapper (README): `make run` and `make test` on a fresh
# Debian 12 machine. Both install what is missing, then build in build/.
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= out
CLI := $(BUILD)/rangebrep

SANITIZE_BUILD ?= build-sanitize
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build run test test-sanitize fuzz bench format clean

all: build

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The main job on the bundled demo scene: render it, reconstruct its exact
# B-rep (OFF, PLY, JSON), and score the mesh against the ground truth.
run: build
	@mkdir -p $(OUT)
	$(CLI) synth data/demo.scene.json -o $(OUT)/demo
	$(CLI) reconstruct $(OUT)/demo.depth.png -o $(OUT)/demo.off --json $(OUT)/demo.json --labels $(OUT)/demo.regions.png --debug $(OUT)/demo.debug
	$(CLI) reconstruct $(OUT)/demo.depth.png -o $(OUT)/demo.ply --solid $(OUT)/demo.solid.off --nef $(OUT)/demo.solid.nef3
	$(CLI) eval --solid $(OUT)/demo.solid.off $(OUT)/demo
	$(CLI) eval $(OUT)/demo.off $(OUT)/demo > $(OUT)/demo.eval.json
	@python3 -c "import json; r = json.load(open('$(OUT)/demo.eval.json')); h = r['hoover']; print('B-rep scored (rendered back, Hoover et al., tolerance 0.8): %d of %d true faces correct, %d over, %d under, %d missed, %d noise; mean angle %.2f deg; corners %d of %d within 3 px, mean error %.2f px' % (h['correct'], h['gt_regions'], h['over'], h['under'], h['missed'], h['noise'], h['angle_mean_deg'] or 0, r['corners_found'], r['gt_corners'], r['corner_err_mean_px'] or 0))" 2>/dev/null || echo "scores: $(OUT)/demo.eval.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The whole gtest suite built with ASan and UBSan (-fno-sanitize-recover):
# any report fails its test. OpenCASCADE's own leaks are suppressed
# (tests/sanitizer/lsan.supp).
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRANGEBREP_SANITIZE=ON -DRANGEBREP_BUILD_BENCHMARKS=OFF
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizer/lsan.supp ctest --output-on-failure -j$(JOBS)

# Every libFuzzer target (fuzz/) built with clang 14, ASan and UBSan, run
# FUZZ_SECONDS each on its seeds (tests/fuzz/corpus/).
fuzz:
	scripts/install-deps --fuzz
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DRANGEBREP_FUZZ=ON -DRANGEBREP_BUILD_TESTS=OFF -DRANGEBREP_BUILD_BENCHMARKS=OFF
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(addprefix fuzz_,depth_image abw_range camera_json scene_json poses_json mesh reconstruction)
	scripts/run-fuzzers $(FUZZ_BUILD) $(FUZZ_SECONDS)

bench: build
	@for b in $(BUILD)/benchmarks/*_benchmark; do $$b; done

format:
	clang-format -i --style=Google $$(git ls-files '*.cc' '*.h')

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD) $(OUT)
