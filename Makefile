# The two entry points of the project (see README.md):
#   make demo   build both FMUs, run the Sec. 5.2 bump report, write report/ (make report-all: Sec. 5 in full)
#   make test   build both FMUs and run the whole test suite (Rust, the CAN bridge on a real vcan
#               bus in a QEMU guest, Python)
# Both install what they need (the Python venv in .venv; for the vcan guest: qemu, busybox,
# can-utils and a Debian kernel, by scripts/vcan-vm/setup.sh) themselves.

PY := .venv/bin/python

.PHONY: demo report report-all test check test-vcan cross-validate bridge fmus mocks scene ssp robot venv bench clean

venv:
	scripts/bootstrap.sh

fmus:
	cargo xtask fmus

# The scene command: every body's pose of a run from its CSV (hexapod-model's kinematics), for
# the report's pictures, `python -m hexapod_cosim animate` and `run --rerun`.
scene:
	cargo build --release -p hexapod-scene

# The robot as JSON (bodies, joints, sole points, contact): the one description the MuJoCo model
# of tests/test_engines_mujoco.py and of the benchmark is generated from.
robot:
	mkdir -p build && cargo xtask robot > build/robot.json.tmp && mv build/robot.json.tmp build/robot.json

# The tests' mock FMUs (crate fmu-mocks, built with fmi2-export) into build/fmu-mock/.
mocks:
	cargo xtask mocks

# The coupled system as SSP 1.0: both FMUs, the master's connection table, the start values
# (python -m hexapod_cosim ssp; the table's one expansion lives in the Python package).
ssp: venv fmus
	$(PY) -m hexapod_cosim ssp --out build/fmu/Hexapod.ssp

# The design JSON of the LQI gains (cargo xtask design), written only when the command succeeds.
DESIGN_JSON = mkdir -p report && cargo xtask design > report/design.json.tmp && mv report/design.json.tmp report/design.json

# demo = report: both FMUs, the design JSON and the Sec. 5.2 report (bump pair, 6-DoF vs posture
# only, run in parallel): report/*.csv, report/fig*.png, the pictures of each run (fig23_*.png,
# fig20_21_*.png, an animation, a Rerun recording *.rrd), report/metrics.md
demo: report

report: venv fmus ssp scene
	$(DESIGN_JSON)
	$(PY) -m hexapod_cosim report --out report/ --design report/design.json

# report-all: also the even-terrain Cases A, B, C of Sec. 5.1 (Figs. 14-19)
report-all: venv fmus ssp scene
	$(DESIGN_JSON)
	$(PY) -m hexapod_cosim report --all --out report/ --design report/design.json

bridge:
	cargo build --release -p can-bridge

# The CAN bridge on a real SocketCAN bus: the tests/vcan suite inside the QEMU guest (this
# machine's kernel has no CAN); its 20 s walk is compared on the host by tests/test_vcan_walk.py.
test-vcan: venv fmus bridge mocks
	scripts/vcan-vm/run.sh --timeout 1500 -- $(PY) -m pytest tests/vcan -q -p no:cacheprovider

# The gates: format and lint of the Rust and Python code (fast; part of make test).
check: venv
	cargo fmt --all --check
	cargo clippy --workspace --all-targets --release -- -D warnings
	.venv/bin/ruff check python tests scripts
	.venv/bin/ruff format --check python tests scripts README.md docs

test: venv check fmus mocks scene ssp robot
	cargo test --workspace --release --no-fail-fast
	cargo xtask check-model-descriptions
	$(MAKE) test-vcan
	$(PY) -m pytest tests -q

# The engines' cross-validation with the issue's ensemble size (18 members; the suite runs the
# three unperturbed ones), reduced against rapier and against MuJoCo's body, about 20 minutes here.
cross-validate: venv fmus robot
	HEXAPOD_ENGINES_REPLICATES=6 $(PY) -m pytest tests/test_engines.py tests/test_engines_mujoco.py -q

bench: venv fmus bridge robot
	cargo xtask bench
	$(PY) scripts/bench_cosim.py
	$(PY) scripts/bench_mujoco.py
	cargo bench -p can-bridge --bench codec
	scripts/vcan-vm/run.sh -- scripts/bench_can.sh

clean:
	rm -rf build report
