# visforce: the two commands of the README, and a few more.
#   make reproduce   install missing dependencies, build (Release), run the paper's scenarios into out/paper/
#   make test        install missing dependencies, build, run the whole test suite through ctest
JOBS  ?= 2
BUILD ?= build
CMAKE_FLAGS ?=

PAPER_SCENARIOS := paper_stability paper_l2_gain_a paper_l2_gain_b

.PHONY: all deps build test test-sanitize reproduce bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The same suite under AddressSanitizer and UndefinedBehaviorSanitizer, in a second build folder.
test-sanitize: deps
	cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVISFORCE_SANITIZE=ON
	cmake --build build-sanitize -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir build-sanitize --output-on-failure -j$(JOBS)

reproduce: build
	@mkdir -p out/paper
	@for s in $(PAPER_SCENARIOS); do \
	  ./$(BUILD)/visforce run scenarios/$$s.yaml --out out/paper/$$s || exit $$?; \
	done

bench: deps
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DVISFORCE_BUILD_BENCH=ON -DVISFORCE_BUILD_TESTS=OFF
	cmake --build build-bench -j$(JOBS)
	./build-bench/bench/visforce_bench --benchmark_out=bench/results.json --benchmark_out_format=json \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD) build-sanitize build-bench out
