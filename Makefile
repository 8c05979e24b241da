# Thin wrapper: everything real lives in CMake. Each target installs what is
# missing first, so `make demo` and `make test` each work on a fresh machine.
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= out

.PHONY: all deps configure build demo test bench fuzz sanitize clean

# `make fuzz FUZZ_SECONDS=600`: every loader's libFuzzer target for that long.
FUZZ_SECONDS ?= 60
FUZZ_BUILD   ?= build-fuzz
SANITIZE_BUILD ?= build-sanitize
FUZZ_TARGETS := robot state target capture_target trajectory scenario gains tuning

all: build

deps:
	@bash .ci/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash apps/demo.sh $(BUILD) $(OUT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@bash bench/run.sh $(BUILD)

# libFuzzer needs clang; ASan and UBSan are on in this tree.
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSRW_FUZZ=ON \
	  -DSRW_BUILD_TESTS=OFF -DSRW_BUILD_BENCHMARKS=OFF > /dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@bash fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSRW_SANITIZE=ON -DSRW_BUILD_BENCHMARKS=OFF > /dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(SANITIZE_BUILD)
