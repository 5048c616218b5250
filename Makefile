# stillgrid: the two commands of the quick start are `make demo` and `make check`.
BUILD ?= build
JOBS ?= $(shell nproc)
PACKAGES = g++ cmake make libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev \
           nlohmann-json3-dev libcgns-dev libhdf5-dev libgtest-dev libbenchmark-dev \
           python3-matplotlib
PYTHON = /usr/bin/python3

.PHONY: deps build check demo validate bench clean format

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	cmake --build $(BUILD) -j $(JOBS)

check: build
	cd $(BUILD) && ctest -LE validation --output-on-failure -j $(JOBS)

demo: build
	./$(BUILD)/stillgrid run cases/naca0012_steady --output results/naca0012_steady
	$(PYTHON) scripts/plot_steady.py results/naca0012_steady

validate: build
	cd $(BUILD) && ctest -L validation --output-on-failure

bench: build
	./$(BUILD)/stillgrid bench --json results/bench.json

format:
	clang-format -i $$(git ls-files '*.hpp' '*.cpp')

clean:
	rm -rf $(BUILD)
