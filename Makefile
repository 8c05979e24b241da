# Thin wrapper: everything real lives in CMake. Each target installs what is
# missing first, so `make demo` and `make test` each work on a fresh machine.
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= out

.PHONY: all deps configure build demo test bench clean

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

clean:
	rm -rf $(BUILD)
