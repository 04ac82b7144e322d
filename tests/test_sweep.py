"""Sweeps (python -m hexapod_cosim sweep) and the one runner under them.

The spec's errors, the plan (grid x draws x schemes x replicates, the keys), the results table,
then real sweeps on the real FMUs: on a real Dask cluster -- a ``dask scheduler`` and two ``dask
worker`` processes started here, each in an empty working directory and with its own copy of the
package (so that neither the FMUs nor the scenario files are reachable from a worker: they travel
with the tasks) -- compared bit for bit with a serial run in this process, resumed, with a run
made to fail, and with a worker killed in the middle.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO
from hexapod_cosim import ConfigError, load_scenario, run_scenario
from hexapod_cosim import claims as cl
from hexapod_cosim import ensemble as ens
from hexapod_cosim import results as rs
from hexapod_cosim import sweep as sw
from hexapod_cosim.runner import FmuStore, Job, execute, fmu_cache_stats, prepare, receive_fmus, run_jobs

SMOKE = REPO / "scenarios" / "sweep_smoke.toml"
#: columns that say where and how fast a run ran, not what it gave
VOLATILE = ("wall_time [s]", "worker")


def spec_of(text: str, tmp_path: Path, name: str = "spec") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def same_results(a: list[dict], b: list[dict]) -> None:
    """Every cell of every row equal (as written: Python's round-trip repr), but the volatile ones."""
    assert [r["key"] for r in a] == [r["key"] for r in b]
    for x, y in zip(a, b):
        diff = {c: (x[c], y.get(c)) for c in x if c not in VOLATILE and x[c] != y.get(c)}
        assert not diff, f"run {x['key']} differs: {diff}"


# ------------------------------------------------------------------------------------------------
# The spec
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "data, message",
    [
        ({}, "'scenario'"),
        ({"scenario": "even_b", "grdi": {}}, "unknown key"),
        ({"scenario": "even_b", "stop": 4.0}, "leaves nothing to measure"),
        ({"scenario": "even_b", "replicates": 0}, "'replicates' must be a whole number >= 1"),
        ({"scenario": "even_b", "schemes": ["jacobi", "gauss"]}, "unknown coupling scheme 'gauss'"),
        ({"scenario": "even_b", "grid": {"contact.friction": [0.3]}}, "plant.NAME or controller.NAME"),
        ({"scenario": "even_b", "grid": {"plant.contact.friction": []}}, "non-empty list"),
        ({"scenario": "even_b", "grid": {"plant.contact.friction": [0.3, 0.3]}}, "lists a value twice"),
        ({"scenario": "even_b", "random": {"plant.contact.friction": {"uniform": [0.3, 0.4]}}}, "needs 'seed'"),
        (
            {
                "scenario": "even_b",
                "random": {"seed": 1, "draws": 2, "plant.contact.friction": {"uniform": [0.4, 0.3]}},
            },
            "low < high",
        ),
        (
            {"scenario": "even_b", "random": {"seed": 1, "draws": 2, "plant.contact.friction": {"normal": [0.3, -1]}}},
            "standard deviation > 0",
        ),
        (
            {"scenario": "even_b", "random": {"seed": 1, "draws": 2, "plant.contact.friction": {"beta": [1, 2]}}},
            "uniform = [low, high]",
        ),
        (
            {
                "scenario": "even_b",
                "grid": {"plant.contact.friction": [0.3]},
                "set": {"plant.contact.friction": 0.3},
            },
            "in both [set] and [grid]",
        ),
        ({"scenario": "even_b", "link": {"controller.x": "plant.y"}}, "must name a parameter of"),
    ],
)
def test_spec_errors_say_what_is_wrong(data, message):
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        sw.parse_spec(data, "bad")


@pytest.mark.parametrize("path", sorted((REPO / "scenarios").glob("sweep_*.toml")), ids=lambda p: p.stem)
def test_every_sweep_spec_parses_and_is_no_scenario(path, fmus):
    spec = sw.load_spec(path)
    assert spec.description and sw.plan(spec, fmus)
    with pytest.raises(ConfigError, match="is a sweep spec"):
        load_scenario(str(path))


def test_the_two_sweeps_of_the_docs_parse():
    smoke = sw.load_spec(SMOKE)
    assert len(sw.points(smoke)) * smoke.replicates * len(smoke.schemes) <= 4
    big = sw.load_spec(REPO / "scenarios" / "sweep_friction_bump.toml")
    assert big.scenario == "bump_6dof" and big.replicates == 4
    assert min(big.grid["plant.contact.friction"]) == 0.25 and max(big.grid["plant.contact.friction"]) == 0.5
    assert min(big.grid["plant.terrain.bump.height"]) == 0.03 and max(big.grid["plant.terrain.bump.height"]) == 0.07


def _cli(*args, cwd=REPO, timeout=120):
    env = {**os.environ, "PYTHONPATH": str(REPO / "python")}
    return subprocess.run(
        [sys.executable, "-m", "hexapod_cosim", "sweep", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=timeout,
    )


def test_cli_refuses_a_bad_spec_with_one_line(tmp_path):
    bad = spec_of('scenario = "even_b"\nreplicates = "four"\n', tmp_path)
    done = _cli(bad, "--out", tmp_path / "out")
    assert done.returncode == 2
    assert done.stderr.startswith("error: sweep ") and "'replicates' must be a whole number" in done.stderr
    assert not (tmp_path / "out" / "results.csv").exists()


def test_cli_refuses_an_unknown_parameter_before_running_anything(tmp_path):
    bad = spec_of('scenario = "even_b"\nstop = 6.0\n[grid]\n"plant.contact.frictoin" = [0.3, 0.4]\n', tmp_path)
    done = _cli(bad, "--out", tmp_path / "out", "--workers", "1")
    assert done.returncode == 2, done.stderr
    assert "has no variable 'contact.frictoin'" in done.stderr and "'plant.contact.friction'" in done.stderr
    assert not (tmp_path / "out" / "results.csv").exists()


def test_cli_refuses_workers_with_a_scheduler(tmp_path):
    done = _cli(SMOKE, "--out", tmp_path / "out", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert done.returncode == 2 and "--workers sizes the local cluster" in done.stderr


# ------------------------------------------------------------------------------------------------
# The plan
# ------------------------------------------------------------------------------------------------


MIXED = """
scenario = "bump_6dof"
stop = 6.0
replicates = 3
schemes = ["jacobi", "gs-plant-first"]
[grid]
"plant.contact.friction" = [0.3, 0.4]
[random]
seed = 11
draws = 2
"controller.gait.swing_height" = { uniform = [0.045, 0.065] }
"plant.contact.stiffness" = { normal = [1e5, 1e4] }
[link]
"controller.terrain.bump.start_y" = "plant.terrain.bump.start_y"
[set]
"plant.terrain.bump.start_y" = 0.5
"""


def _toml(text):
    return tomllib.loads(text)


def test_plan_is_points_x_schemes_x_replicates_with_the_ensembles_perturbation(tmp_path, fmus):
    spec = sw.load_spec(spec_of(MIXED, tmp_path))
    runs = sw.plan(spec, fmus)
    assert len(runs) == 2 * 2 * 2 * 3
    keys = [p.spec.key for p in runs]
    assert len(set(keys)) == len(keys)
    assert [p.spec.key for p in sw.plan(spec, fmus)] == keys  # stable
    draws = sw.draw(spec)
    assert draws == sw.draw(spec) and len(draws) == 2
    assert all(0.045 <= d["controller.gait.swing_height"] <= 0.065 for d in draws)
    other = sw.parse_spec({**_toml(MIXED), "random": {**_toml(MIXED)["random"], "seed": 12}}, "other")
    assert sw.draw(other) != draws
    for p in runs:
        params = dict(p.spec.parameters)
        labels = dict(p.spec.labels)
        assert params["controller.terrain.bump.start_y"] == params["plant.terrain.bump.start_y"] == 0.5
        member = ens.Member(labels["scheme"], labels["replicate"])
        assert (p.spec.scheme, p.spec.order) == (member.coupling[0], member.coupling[1])
        assert labels["perturbation [rad]"] == ens.perturbation(member.replicate)
        if member.replicate == 0:
            assert "plant.initial.yaw" not in params
        else:
            assert params["plant.initial.yaw"] == ens.perturbation(member.replicate)
        point = sw.points(spec)[labels["point"]]
        assert all(params[k] == v and labels[k] == v for k, v in point.items())


def test_the_key_is_the_runs_whole_identity(fmus, tmp_path):
    store = FmuStore()
    pair = [("plant.contact.friction", 0.3), ("plant.contact.stiffness", 1e5)]

    def key(overrides, **kw):
        return prepare(Job("j", "even_b", overrides, **{"fmus": fmus, **kw}), store).key

    base = key(pair)
    assert key(pair[::-1]) == base  # the order of the overrides is not the run's
    assert key([("plant.contact.friction", "0.3")]) == key([("plant.contact.friction", 0.3)])  # typed values
    assert key([("plant.contact.friction", 0.30000000000000004), pair[1]]) != base
    assert key(pair, stop=30.0) != base
    assert key(pair, scheme="gauss-seidel") != base
    assert key([*pair, ("plant.initial.yaw", 0.0)]) != base  # a parameter set is part of the run
    copy, other = tmp_path / "copy" / "HexapodPlant.fmu", tmp_path / "other" / "HexapodPlant.fmu"
    for path, extra in ((copy, b""), (other, b"\0")):
        path.parent.mkdir()
        path.write_bytes(Path(fmus["plant"]).read_bytes() + extra)
    assert key(pair, fmus={**fmus, "plant": copy}) == base  # the same bytes elsewhere: the same run
    assert key(pair, fmus={**fmus, "plant": other}) != base  # other bytes: another FMU


# ------------------------------------------------------------------------------------------------
# The results table
# ------------------------------------------------------------------------------------------------


def test_results_table_appends_each_key_once_and_drops_an_interrupted_line(tmp_path):
    path = tmp_path / "results.csv"
    header = rs.columns(["point"], [])
    with rs.ResultsTable(path, header) as t:
        t.add({"key": "a", "point": 0, "status": "ok", "x.rms_error [m]": 0.1 + 0.2})
        t.add({"key": "b", "point": 1, "status": "bad-input", "message": "p = 2, out of range"})
        with pytest.raises(ConfigError, match="in the table already"):
            t.add({"key": "a", "point": 0, "status": "ok"})
        with pytest.raises(ConfigError, match="another version"):
            t.add({"key": "c", "unknown column": 1})
    with open(path, "a", encoding="utf-8") as f:
        f.write("c,2,ok,")  # a write cut short
    logged = []
    with rs.ResultsTable(path, header, log=logged.append) as t:
        assert set(t.rows) == {"a", "b"} and "incomplete" in logged[0]
        assert float(t.rows["a"]["x.rms_error [m]"]) == 0.1 + 0.2  # round trip, bit for bit
        assert t.rows["b"]["message"] == "p = 2, out of range"
    assert rs.read_table(path)[1:] == (list(t.rows.values()), 0)


def test_a_table_with_a_key_twice_is_refused(tmp_path):
    path = tmp_path / "results.csv"
    path.write_text("key,status\na,ok\na,ok\n")
    with pytest.raises(ConfigError, match="twice"):
        rs.read_table(path)


def nan_after(monkeypatch, label: str, name: str, t_nan: float):
    """Make one FMU behave like a foreign FMU that breaks the standard: from the step that ends
    after ``t_nan`` on, ``name`` reads NaN although the get returned fmi2OK. (Our own FMUs,
    the mocks included, refuse that in the layer, so it is injected where the master reads.)"""
    from hexapod_cosim import fmu as fmu_module

    original = fmu_module.Fmu.reader

    def reader(self, buf):
        read = original(self, buf)
        vrs = list(buf.vr)
        vr = self.variable(name).valueReference if self.label.startswith(label) else None
        if vr is None or vr not in vrs:
            return read
        k = vrs.index(vr)

        def poisoned():
            read()
            if self.time > t_nan:
                buf.values[k] = float("nan")

        return poisoned

    monkeypatch.setattr(fmu_module.Fmu, "reader", reader)


def test_every_way_a_run_fails_is_a_row_with_its_status(mock_pair, tmp_path, monkeypatch):
    """On the mock pair: a step the FMU refuses, an output the FMU's layer refuses to let out
    as NaN, a NaN that a foreign FMU returns with fmi2OK, a fall, next to a run that is fine;
    each a row with its status and message."""
    scenario = spec_of('description = "mock"\nstop = 6.0\nstep = 0.01\n', tmp_path, "mock_scenario")
    cases = {
        "fine": [],
        "fmu-error": [("plant.physics.step", 0.003)],  # 0.01 s is no multiple of it: fmi2DoStep refuses
        "refused-nan": [("plant.mock.nan_time", 5.5)],  # the layer answers fmi2Error, naming body.x
        "fell": [("plant.mock.tilt_rate", 0.1)],  # roll 0.5 rad at 5 s, 0.6 at the end
    }
    jobs = [
        Job(name, str(scenario), overrides, fmus=mock_pair, labels={"point": k})
        for k, (name, overrides) in enumerate(cases.items())
    ]
    with rs.ResultsTable(tmp_path / "results.csv", rs.columns(["point"], [])) as table:
        outcomes = run_jobs(jobs, workers=1, table=table)
    # workers=1 runs in this process, so the injected foreign behaviour reaches the master
    nan_after(monkeypatch, "plant", "body.x", 5.5)
    # the same run as "fine" (same key), so a second table
    with rs.ResultsTable(tmp_path / "foreign.csv", rs.columns(["point"], [])) as table:
        outcomes |= run_jobs(
            [Job("non-finite", str(scenario), [], fmus=mock_pair, labels={"point": 4})], workers=1, table=table
        )
    rows = [*rs.read_table(tmp_path / "results.csv")[1], *rs.read_table(tmp_path / "foreign.csv")[1]]
    by_point = {int(r["point"]): r for r in rows}
    status = {name: by_point[k]["status"] for k, name in enumerate([*cases, "non-finite"])}
    assert status == {
        "fine": "ok",
        "fmu-error": "fmu-error",
        "refused-nan": "fmu-error",
        "fell": "fell",
        "non-finite": "non-finite",
    }
    assert "not a multiple of physics.step" in by_point[1]["message"]
    assert "output 'body.x' would be NaN" in by_point[2]["message"] and "t = 5.5" in by_point[2]["message"]
    assert by_point[3]["message"].startswith("fell at t = 5.0") and "tilted" in by_point[3]["message"]
    assert by_point[3]["roll.max_abs_error [rad]"] and float(by_point[3]["roll.max_abs_error [rad]"]) > 0.5
    assert "non-finite output(s): body.x" in by_point[4]["message"] and "t = 5.5" in by_point[4]["message"]
    assert outcomes["fell"].ok and not outcomes["non-finite"].ok and outcomes["fine"].error is None


def test_a_fall_is_a_tilt_or_a_drop():
    t = np.arange(0.0, 8.0, 0.01)
    names = ["time"] + [f"plant.body.{d}" for d in ("roll", "pitch", "height")] + ["controller.ref.height"]
    data = np.zeros(len(t), dtype=[(n, float) for n in names])
    data["time"], data["plant.body.height"], data["controller.ref.height"] = t, 0.3, 0.3
    assert rs.fall(data) is None
    data["plant.body.pitch"] = np.where(t >= 6.0, -0.51, 0.0)
    assert rs.fall(data).startswith("fell at t = 6.000 s: body tilted 0.510 rad")
    data["plant.body.pitch"] = 0.0
    data["plant.body.height"] = np.where(t >= 7.0, 0.19, 0.3)
    assert rs.fall(data).startswith("fell at t = 7.000 s: body 0.110 m below its height reference")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_the_runners_claims_are_the_claims_module_s(fmus):
    """A row's claims, as the report takes them (known_verdicts), equal measuring the data again."""
    store = FmuStore()
    spec = prepare(Job("b", "bump_6dof", fmus=fmus, stop=8.0), store)
    receive_fmus(store.blobs)
    result = execute(spec, keep_data=True)
    assert result.completed and result.row["status"] == "ok"
    known = rs.known_verdicts(result.row)
    assert set(known) == set(rs.claim_keys("bump_6dof")) and known
    for v in cl.evaluate({"bump_6dof": result.data}):
        if v.claim.key in known:
            k = known[v.claim.key]
            assert (k.status, k.measured) == (v.status, v.measured)
            assert k.value == v.value or (np.isnan(k.value) and np.isnan(v.value))
    for name in rs.metric_columns():
        assert name in result.row
    # the runner adds nothing to the run: the same table as run_scenario's, column for column
    direct = run_scenario("bump_6dof", fmus=fmus, stop=8.0)
    assert result.data.dtype.names == direct.data.dtype.names
    assert all(np.array_equal(result.data[c], direct.data[c]) for c in direct.data.dtype.names)


# ------------------------------------------------------------------------------------------------
# A real Dask cluster: `dask scheduler` and `dask worker` processes
# ------------------------------------------------------------------------------------------------


class Cluster:
    """A scheduler and workers started as separate processes on localhost; each worker in its own
    empty directory with its own copy of the package (no file of this repository reachable)."""

    def __init__(self, root: Path, n_workers: int):
        self.root = root
        self.procs: dict[str, subprocess.Popen] = {}
        site = root / "site"
        shutil.copytree(
            REPO / "python" / "hexapod_cosim", site / "hexapod_cosim", ignore=shutil.ignore_patterns("__pycache__")
        )
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONPATH"] = str(site)
        sched_file = root / "scheduler.json"
        self.procs["scheduler"] = self._start(
            [sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
            + ["--scheduler-file", str(sched_file)],
            root / "scheduler",
            env,
        )
        deadline = time.monotonic() + 60
        while not sched_file.is_file():
            if time.monotonic() > deadline or self.procs["scheduler"].poll() is not None:
                self.close()
                pytest.fail("the dask scheduler did not start")
            time.sleep(0.1)
        time.sleep(0.2)
        self.address = json.loads(sched_file.read_text())["address"]
        for k in range(n_workers):
            name = f"w{k}"
            self.procs[name] = self._start(
                [sys.executable, "-m", "dask", "worker", self.address, "--name", name, "--nthreads", "1"]
                + [
                    "--no-nanny",
                    "--no-dashboard",
                    "--memory-limit",
                    "0",
                    "--local-directory",
                    str(root / name / "scratch"),
                ],
                root / name,
                env,
            )
        from distributed import Client

        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(n_workers, timeout=60)

    def _start(self, cmd, home: Path, env) -> subprocess.Popen:
        """A process in ``home/cwd`` (empty), with its temporary files in ``home/tmp``."""
        (home / "cwd").mkdir(parents=True)
        (home / "tmp").mkdir()
        with open(home / "log.txt", "w") as log:
            return subprocess.Popen(
                cmd,
                cwd=home / "cwd",
                env={**env, "TMPDIR": str(home / "tmp")},
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )

    def kill(self, name: str) -> None:
        os.killpg(self.procs[name].pid, signal.SIGKILL)
        self.procs[name].wait(10)

    def close(self) -> None:
        for p in reversed(list(self.procs.values())):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait(10)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory, plant_fmu, controller_fmu):
    c = Cluster(tmp_path_factory.mktemp("dask"), 2)
    yield c
    c.close()


@pytest.fixture(scope="module")
def serial(tmp_path_factory, fmus):
    """The smoke sweep run serially in this process."""
    return sw.run_sweep(SMOKE, tmp_path_factory.mktemp("serial"), workers=1, fmus=fmus, progress=False, plots=False)


def test_smoke_sweep_on_a_dask_cluster_equals_a_serial_run_bit_for_bit(cluster, serial, fmus, tmp_path):
    assert serial.planned == serial.ran == 4 and serial.statuses == {"ok": 4}
    out = tmp_path / "cluster"
    got = sw.run_sweep(SMOKE, out, scheduler=cluster.address, fmus=fmus, progress=False)
    assert got.ran == 4 and not got.lost and got.statuses == {"ok": 4}
    same_results(serial.rows, got.rows)
    workers = {r["worker"] for r in got.rows}
    assert all(w.startswith("tcp://127.0.0.1:") for w in workers), workers  # run by the cluster's workers
    for row in got.rows:  # the replicates differ: a 1 nrad perturbation is a real one
        assert row["replicate"] in ("0", "1") and float(row["perturbation [rad]"]) == ens.perturbation(
            int(row["replicate"])
        )
    assert got.rows[0]["x.rms_error [m]"] != got.rows[1]["x.rms_error [m]"]
    names = {p.name for p in got.files}
    assert names == {"metrics_vs_plant.contact.friction.png", "claims_met.png"}
    assert all(p.stat().st_size > 10_000 for p in got.files)
    # every worker wrote each FMU once into its own cache; nothing of the repository in its folder
    from distributed import Client

    with Client(cluster.address, timeout="30s") as c:
        stats = c.run(fmu_cache_stats)
    assert all(set(s["writes"].values()) <= {1} for s in stats.values()), stats
    assert all(not s["held"] for s in stats.values())  # forgotten again after the sweep
    for name in ("w0", "w1"):  # the workers' folders hold no FMU and no scenario
        left = {p.name for p in (cluster.root / name / "cwd").rglob("*")}
        assert not any(n.endswith((".fmu", ".toml")) for n in left), left


def test_a_resumed_sweep_runs_nothing_twice(cluster, serial, fmus, tmp_path):
    out = tmp_path / "resume"
    first = sw.run_sweep(SMOKE, out, scheduler=cluster.address, fmus=fmus, progress=False, plots=False)
    table = out / sw.RESULTS
    before = table.read_bytes()
    done = _cli(SMOKE, "--scheduler", cluster.address, "--out", out, "--no-plots")  # the command, again
    assert done.returncode == 0, done.stderr
    assert "4 already in" in done.stderr and "0 to run" in done.stderr
    assert table.read_bytes() == before
    # two rows lost (e.g. the file of an interrupted sweep): exactly those two run again
    lines = before.decode().splitlines(keepends=True)
    table.write_text("".join([lines[0], lines[1], lines[3]]))
    again = sw.run_sweep(SMOKE, out, scheduler=cluster.address, fmus=fmus, progress=False, plots=False)
    assert (again.skipped, again.ran) == (2, 2)
    _, rows, _ = rs.read_table(table)
    assert sorted(r["key"] for r in rows) == sorted(r["key"] for r in first.rows)
    same_results(first.rows, again.rows)
    same_results(serial.rows, again.rows)


def test_a_failing_run_is_a_row_and_the_sweep_goes_on(cluster, fmus, tmp_path):
    spec = spec_of(
        'scenario = "even_b"\nstop = 6.0\n[grid]\n"plant.physics.step" = [0.0005, 0.02, 0.001]\n', tmp_path, "fails"
    )
    got = sw.run_sweep(spec, tmp_path / "out", scheduler=cluster.address, fmus=fmus, progress=False, plots=False)
    assert got.planned == got.ran == 3 and not got.lost
    by_step = {r["plant.physics.step"]: r for r in got.rows}
    bad = by_step["0.02"]
    assert bad["status"] == "bad-input" and "outside its range" in bad["message"]
    assert bad["x.rms_error [m]"] == "" and bad["key"]
    assert by_step["0.0005"]["status"] == by_step["0.001"]["status"] == "ok"
    assert float(by_step["0.001"]["x.rms_error [m]"]) > 0


@pytest.fixture
def doomed_cluster(tmp_path_factory, plant_fmu, controller_fmu):
    c = Cluster(tmp_path_factory.mktemp("dask_kill"), 2)
    yield c
    c.close()


def test_a_worker_killed_mid_sweep_loses_no_run_and_duplicates_none(doomed_cluster, fmus, tmp_path):
    from distributed import Client

    spec = spec_of('scenario = "even_b"\nstop = 10.0\nreplicates = 4\n', tmp_path, "kill")
    killed: dict = {}
    with Client(doomed_cluster.address, timeout="30s") as watcher:

        def kill_a_busy_worker(row):
            if killed:
                return
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline:
                busy = {w: ks for w, ks in watcher.processing().items() if ks}
                if busy:
                    address, keys = next(iter(busy.items()))
                    name = watcher.scheduler_info()["workers"][address]["name"]
                    doomed_cluster.kill(name)
                    killed.update(address=address, keys={k.removeprefix("hexapod-run-") for k in keys})
                    return
                time.sleep(0.05)
            pytest.fail("no worker was busy")

        got = sw.run_sweep(
            spec,
            tmp_path / "out",
            scheduler=doomed_cluster.address,
            fmus=fmus,
            progress=False,
            plots=False,
            on_row=kill_a_busy_worker,
        )
    assert killed and killed["keys"]
    assert got.planned == got.ran == 4 and not got.lost and got.statuses == {"ok": 4}
    _, rows, _ = rs.read_table(got.table)  # read_table refuses a key written twice
    assert len(rows) == 4 and {r["key"] for r in rows} == {r["key"] for r in got.rows}
    for row in rows:  # the runs the killed worker had were run again, by the other worker
        if row["key"] in killed["keys"]:
            assert row["worker"] != killed["address"]
