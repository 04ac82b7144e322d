# The two entry points of the project (see README.md):
#   make demo   build both FMUs, run the walking demo, write plots to report/
#   make test   build both FMUs and run the whole test suite (Rust + Python)
# Both install what they need (the Python venv in .venv) themselves.

PY := .venv/bin/python
SCENARIO ?= walk_pd

.PHONY: demo test fmus venv bench clean

venv:
	scripts/bootstrap.sh

fmus:
	cargo xtask fmus

demo: venv fmus
	mkdir -p report
	$(PY) -m hexapod_cosim run --scenario $(SCENARIO) --out report/$(SCENARIO).csv
	$(PY) -m hexapod_cosim plot report/$(SCENARIO).csv --out report/
	@echo "report/: $$(ls report | tr '\n' ' ')"

test: venv fmus
	cargo test --workspace --no-fail-fast
	cargo xtask check-model-descriptions
	$(PY) -m pytest tests -q

bench: venv fmus
	cargo run -q --release -p xtask -- bench
	$(PY) scripts/bench_cosim.py

clean:
	rm -rf build report
