# stillgrid: the two commands of the quick start are `make demo` and `make check`.
BUILD ?= build
JOBS ?= $(shell nproc)
PACKAGES = g++ cmake make libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev \
           nlohmann-json3-dev libcgns-dev libhdf5-dev libgtest-dev libbenchmark-dev \
           python3-matplotlib cgns-convert python3-numpy python3-pybind11 pybind11-dev \
           python3-pytest libopenmpi-dev openmpi-bin
PYTHON = /usr/bin/python3
# Hardening builds: `make sanitize` (ASan + UBSan, unit tests) and `make fuzz` (libFuzzer, clang).
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = fuzz_case_toml fuzz_plot3d fuzz_cgns fuzz_modal fuzz_nastran
FUZZ_PACKAGES = clang libclang-rt-14-dev
SANITIZER_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
                UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

.PHONY: deps deps-fuzz configure build check demo validate bench sanitize fuzz clean format

# $(call install_missing,<packages>): installs those of the Debian packages that are missing.
define install_missing
@missing=""; for p in $(1); do \
  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
done; \
if [ -n "$$missing" ]; then \
  echo "installing:$$missing"; \
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
fi
endef

deps:
	$(call install_missing,$(PACKAGES))

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	cmake --build $(BUILD) -j $(JOBS)

check: build
	cd $(BUILD) && ctest -LE validation --output-on-failure -j $(JOBS)

# Only the executable (not the tests and the benchmarks), so that a new user sees a result sooner.
demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target stillgrid
	./$(BUILD)/stillgrid run cases/naca0012_steady --output results/naca0012_steady
	$(PYTHON) scripts/plot_steady.py results/naca0012_steady

# The long runs behind docs/validation.md (about two hours on 2 cores).
validate: build
	cd $(BUILD) && ctest -L validation --output-on-failure --no-tests=ignore
	$(PYTHON) scripts/grid_study.py --grids 96x24,192x48,384x96,768x192 --rerun
	./$(BUILD)/stillgrid run cases/naca0012_ct5 -q --output results/ct5p_moving-grid
	./$(BUILD)/stillgrid run cases/naca0012_ct5 -q --set wall.method=transpiration \
	  --output results/ct5p_transpiration
	$(PYTHON) scripts/compare_methods.py results/ct5p_moving-grid results/ct5p_transpiration \
	  --labels moving-grid,transpiration --out results/ct5p_compare
	$(PYTHON) scripts/method_study.py --rerun
	$(PYTHON) scripts/convergence_study.py --plot results/convergence.png
	./$(BUILD)/stillgrid flutter cases/agard445 --vf 0.22,0.25,0.28,0.31,0.34,0.37 --rerun \
	  --output results/agard445_flutter
	./$(BUILD)/stillgrid flutter cases/agard445 --vf 0.25,0.31,0.34,0.37 --rerun \
	  --set wall.method=moving-grid --output results/agard445_flutter_mg
	$(PYTHON) scripts/compare_flutter.py results/agard445_flutter results/agard445_flutter_mg \
	  --labels transpiration,moving-grid --out results/agard445_methods.png

bench: build
	./$(BUILD)/stillgrid bench --json results/bench.json

# Every target with -fsanitize=address,undefined (gcc); the suite of `make check` runs under both
# sanitizers (the tests that start the executable start the instrumented one).
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DSTILLGRID_SANITIZE=ON > /dev/null
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SANITIZER_ENV) ctest -LE validation --output-on-failure -j $(JOBS)

deps-fuzz: deps
	$(call install_missing,$(FUZZ_PACKAGES))

# Each fuzz target for FUZZ_SECONDS on a scratch copy of its seed corpus (fuzz/corpus/<target>/
# stays as it is); logs in $(FUZZ_BUILD)/<target>.log, crashing inputs in $(FUZZ_BUILD)/artifacts/.
fuzz: deps-fuzz
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release \
	  -DSTILLGRID_FUZZ=ON > /dev/null
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)
	@mkdir -p $(FUZZ_BUILD)/artifacts $(FUZZ_BUILD)/tmp
	@for t in $(FUZZ_TARGETS); do \
	  rm -rf $(FUZZ_BUILD)/corpus/$$t && mkdir -p $(FUZZ_BUILD)/corpus/$$t && \
	  cp fuzz/corpus/$$t/* $(FUZZ_BUILD)/corpus/$$t/ && \
	  echo "fuzzing $$t for $(FUZZ_SECONDS) s (log: $(FUZZ_BUILD)/$$t.log)"; \
	  if OMP_NUM_THREADS=1 TMPDIR=$(FUZZ_BUILD)/tmp $(SANITIZER_ENV) \
	     $(FUZZ_BUILD)/fuzz/$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	     -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$t- \
	     $(FUZZ_BUILD)/corpus/$$t > $(FUZZ_BUILD)/$$t.log 2>&1; then \
	    grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^Done" $(FUZZ_BUILD)/$$t.log; \
	  else \
	    tail -n 60 $(FUZZ_BUILD)/$$t.log; echo "$$t: FAILED (see $(FUZZ_BUILD)/$$t.log)"; exit 1; \
	  fi; \
	done

format:
	clang-format -i $$(git ls-files '*.hpp' '*.cpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
