# The front door: every target installs what it needs first (scripts/install-deps).
#   make demo    run the whiteboard example (on the release build, the one users run)
#   make test    build twice and run the whole suite on both builds: the dev build (Debug,
#                libstdc++ assertions, AddressSanitizer and UndefinedBehaviorSanitizer) and
#                the release build (-O3), which also runs every example run by run against
#                the dev build's (docs/architecture.md §10)
#   make bench   build optimised and run the benchmarks
#   make fuzz    run the libFuzzer targets and the Python API fuzzer for a bounded time
#                (FUZZ_SECONDS each)
#   make format  clang-format every C++ file
#   make models  regenerate examples/demos (synthetic demonstrations) and examples/models
#                (the cooking task's full-pose stir included)
PRESET ?= dev
FUZZ_SECONDS ?= 60
DEMO_PORT ?= 8080
BUILD_DIR := build/$(PRESET)
DEMO_DIR := build/release

.PHONY: all deps configure build test demo bench fuzz format golden models clean

all: build

deps:
	@scripts/install-deps

configure: deps
	cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET)

test: deps
	cmake --preset dev
	cmake --build --preset dev
	cmake --preset release
	cmake --build --preset release --target optimised-suite
	ctest --preset dev
	RTLPLAN_REQUIRE_COMPARE=1 ctest --preset release -L optimised

# Regenerate the golden files after a deliberate change, then review `git diff`.
golden: build
	RTLPLAN_UPDATE_GOLDEN=1 ctest --preset $(PRESET) -L golden

demo: deps
	cmake --preset release
	cmake --build --preset release
	@mkdir -p build/demo/whiteboard
	@echo "== The whiteboard spec (examples/whiteboard/whiteboard.yaml), checked:"
	@$(DEMO_DIR)/apps/cli/rtlplan check examples/whiteboard/whiteboard.yaml | grep -v '^  eraser'
	@echo "== The whiteboard task of the paper's Fig. 4, closed loop (examples/whiteboard.yaml):"
	@echo "   planner 200 Hz, motion 1 kHz, kinematic Panda, stains, an eraser knocked out by a push"
	@$(DEMO_DIR)/apps/cli/rtlplan run examples/whiteboard.yaml --report build/demo/whiteboard \
	  --log build/demo/whiteboard/log.csv
	@echo "== Open build/demo/whiteboard/report.md for the verdicts and the plots."
	@echo "== Now live, with the dashboard (Ctrl-C to stop): click the board to drop a stain."
	@$(DEMO_DIR)/apps/cli/rtlplan serve examples/whiteboard.yaml --port $(DEMO_PORT)

bench: deps
	cmake --preset release
	cmake --build --preset release
	@for b in build/release/benchmarks/*_benchmark; do echo "== $$b"; $$b; done
	@if [ -d build/release/python/rtlplan ]; then echo "== benchmarks/python/bench_python.py"; \
	  PYTHONPATH=build/release/python $$(command -v taskset >/dev/null && echo taskset -c 1) \
	    /usr/bin/python3 benchmarks/python/bench_python.py \
	    --cli build/release/apps/cli/rtlplan; fi
	@if [ -x build/release/modules/bridge/rtlplan-dds-peer ]; then \
	  echo "== benchmarks/bridge/bench_bridge.py"; \
	  /usr/bin/python3 benchmarks/bridge/bench_bridge.py --cli build/release/apps/cli/rtlplan --free; fi

fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz
	@for t in ltl_parse hoa_read spec_load timeline_load scenario_load scene_load npy_read model_sidecar \
	          demo_recipe dashboard_command recording_read; do \
	  mkdir -p fuzz/corpus-work/$$t; \
	  echo "== $${t}_fuzzer for $(FUZZ_SECONDS) s"; \
	  build/fuzz/fuzz/$${t}_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 \
	    fuzz/corpus-work/$$t fuzz/corpus/$$t || exit 1; \
	done
	@# The Python package's entry points (a seeded mutation fuzzer), on the PRESET's module.
	@if [ -d $(BUILD_DIR)/python/rtlplan ]; then echo "== python_api_fuzz for $(FUZZ_SECONDS) s"; \
	  PYTHONPATH=$(BUILD_DIR)/python /usr/bin/python3 fuzz/python_api_fuzz.py \
	    --seconds $(FUZZ_SECONDS) || exit 1; fi

# The example motions: synthetic demonstrations of the recipe files' motions, and the
# models learned from them with the Neural-ODE recipe (about 1.5 min of one core each;
# libtorch needed). The hands use seed 2, whose best checkpoint was the one under 5 mm
# (seed 0: 5.16 mm) on the demos shipped in examples/demos, which an earlier generator
# made: regenerating them now gives other noise draws, so check that choice again.
# Every learn is --strict: a model with a bad-fit warning is not written, and the
# target stops there.
RECIPES := examples/whiteboard/demos.yaml examples/mannequin/demos.yaml
MOTIONS := wipe_left wipe_right wipe_stain legs hands back
models: deps
	cmake --preset release
	cmake --build --preset release --target rtlplan
	@for r in $(RECIPES); do \
	  build/release/apps/cli/rtlplan demos $$r all -o examples/demos -n 3 --seed 1 || exit 1; \
	done
	@for m in $(MOTIONS); do \
	  echo "== $$m"; \
	  seed=0; [ $$m = hands ] && seed=2; \
	  build/release/apps/cli/rtlplan learn examples/demos/$${m}_*.csv -o examples/models/$$m \
	    --method node --seed $$seed --strict --quiet || exit 1; \
	done
	@# The cooking task's full-pose stir: turning demos, a Fourier loop over the pose.
	build/release/apps/cli/rtlplan demos examples/cooking/demos.yaml all -o examples/demos -n 3 --seed 1
	build/release/apps/cli/rtlplan learn examples/demos/pan_stir_*.csv -o examples/models/pan_stir \
	  --method fourier --pose full --strict --quiet

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	rm -rf build
