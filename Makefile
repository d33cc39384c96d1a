# mpsdem: the two commands users need are `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
PY    := /usr/bin/python3

.PHONY: build demo test clean

build:
	tools/install-deps --headers $(BUILD)/lammps-headers
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).cmake.log 2>&1 || (cat $(BUILD).cmake.log; exit 1)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(PY) tools/validate dam_break_ko --plot examples/dam_break_ko/front.png

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).cmake.log
