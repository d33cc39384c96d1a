# mpsdem: the two commands users need are `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
PY    := /usr/bin/python3

.PHONY: build demo test clean

build:
	tools/install-deps --headers $(BUILD)/lammps-headers
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).cmake.log 2>&1 || (cat $(BUILD).cmake.log; exit 1)
	cmake --build $(BUILD) -j $(JOBS)

# the demo fails only when the run fails; a missed acceptance is reported
demo: build
	@$(PY) tools/validate dam_break_ko --plot examples/dam_break_ko/front.png \
	  --json $(BUILD)/demo.json > $(BUILD)/demo.log; rc=$$?; \
	$(PY) -c "import json; m = json.load(open('$(BUILD)/demo.json')); \
	print('dam_break_ko: %s particles, %s steps, %.1f s;' % (m['n_particles'], m['steps'], m['wall_s']), \
	'shifted error %.4f (shift %s s), vs K&O MPS %.4f, acceptance %s' % ( \
	m['metrics'].get('front_rms_rel_err_shifted') or float('nan'), m['metrics'].get('front_shift_s'), \
	m['metrics'].get('front_vs_ko_mps') or float('nan'), 'met' if m['passed'] else 'NOT met'))"; \
	tail -n 2 $(BUILD)/demo.log; \
	[ $$rc -le 1 ] || { echo "demo: the dam break run failed, see $(BUILD)/demo.log"; exit 1; }

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).cmake.log
