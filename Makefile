# The two entry points of the project (see README.md):
#   make demo   build both FMUs, run the Sec. 5.2 bump report, write report/ (make report-all: Sec. 5 in full)
#   make test   build both FMUs and run the whole test suite (Rust + Python)
# Both install what they need (the Python venv in .venv) themselves.

PY := .venv/bin/python

.PHONY: demo report report-all test fmus venv bench clean

venv:
	scripts/bootstrap.sh

fmus:
	cargo xtask fmus

# The design JSON of the LQI gains (cargo xtask design), written only when the command succeeds.
DESIGN_JSON = mkdir -p report && cargo xtask design > report/design.json.tmp && mv report/design.json.tmp report/design.json

# demo = report: both FMUs, the design JSON and the Sec. 5.2 report (bump pair, 6-DoF vs posture
# only, run in parallel): report/*.csv, report/fig*.png, report/metrics.md
demo: report

report: venv fmus
	$(DESIGN_JSON)
	$(PY) -m hexapod_cosim report --out report/ --design report/design.json

# report-all: also the even-terrain Cases A, B, C of Sec. 5.1 (Figs. 14-19)
report-all: venv fmus
	$(DESIGN_JSON)
	$(PY) -m hexapod_cosim report --all --out report/ --design report/design.json

test: venv fmus
	cargo test --workspace --release --no-fail-fast
	cargo xtask check-model-descriptions
	$(PY) -m pytest tests -q

bench: venv fmus
	cargo xtask bench
	$(PY) scripts/bench_cosim.py

clean:
	rm -rf build report
