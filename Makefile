# Thin wrapper: install missing Debian packages, configure + build with CMake (Release),
# then run. `make demo` runs the main job, `make test` the whole suite, `make bench` the
# benchmarks. BUILD=dir picks another build folder.
BUILD ?= build
JOBS ?= $(shell nproc)
PACKAGES := cmake g++ make pkg-config libeigen3-dev libmujoco-dev libosmesa6-dev \
  libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev \
  nlohmann-json3-dev libtbb-dev libavcodec-dev libavformat-dev libavutil-dev \
  libswscale-dev librapidcheck-dev libnlopt-cxx-dev libnlopt-dev gnuplot-nox libqhull-dev

.PHONY: deps build demo test bench clean
deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  echo "installing:$$missing"; \
	  $$SUDO apt-get update -qq && \
	  $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/app/hosm demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/tests/hosm_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD)
