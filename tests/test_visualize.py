"""Issue 13: the scene of a run (hexapod-scene, hexapod-model's kinematics), its pictures and its
Rerun recording. Criteria (ours): positions to 1e-9 m where they are the same numbers; the
static sinking of the contact model (weight / Σk); pixels within 3 of the projection."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hexapod_cosim import recording, render
from hexapod_cosim.cli import main
from hexapod_cosim.master import run_cosimulation
from hexapod_cosim.scenario import load_scenario, scenario_parameters
from hexapod_cosim.scene import load_scene
from hexapod_cosim.table import read_csv
from hexapod_cosim.visualize import still_times

G, TOTAL_MASS, STIFFNESS, POINTS = 9.81, 24.9, 1e5, 24
SINK = TOTAL_MASS * G / (POINTS * STIFFNESS)  # m, the static sinking


@pytest.fixture(scope="module")
def stand(fmus, tmp_path_factory):
    """The `stand` scenario for 2 s, as a CSV, and its scene."""
    out = tmp_path_factory.mktemp("stand") / "stand.csv"
    scenario = load_scenario("stand")
    run_cosimulation(fmus, 2.0, 0.01, parameters=scenario_parameters(scenario), output=out, progress=False)
    return out, read_csv(out), load_scene(out)


@pytest.fixture(scope="module")
def bump(fmus, tmp_path_factory):
    """The 6-DoF bump run cut to 45 s (the bump is reached at about 42 s): CSV, table, scene."""
    out = tmp_path_factory.mktemp("bump") / "bump.csv"
    scenario = load_scenario("bump_6dof")
    flat = scenario_parameters(scenario)
    run_cosimulation(fmus, 45.0, 0.01, parameters=flat, output=out, progress=False)
    plant = {k.partition(".")[2]: v for k, v in flat.items() if k.startswith("plant.")}
    return out, read_csv(out), load_scene(out, plant)


def test_the_scene_at_the_start_of_stand_stands_where_the_plant_says(stand):
    _, data, scene = stand
    assert len(scene) == len(data)
    soles = scene.sole_points[0]  # (6, 4, 3)
    # every contact point on the ground, sunk by the static sinking (within 10 %: the soles are
    # level to 1e-9 at the start, and the four points share the load)
    assert np.all(np.abs(soles[..., 2] + SINK) < 0.1 * SINK), soles[..., 2]
    # the body where the plant reports it (the same numbers)
    for axis, name in enumerate(("x", "y", "z")):
        assert scene.body_position[0, axis] == pytest.approx(data[f"plant.body.{name}"][0], abs=1e-12)
    assert scene.body_position[0, 2] == pytest.approx(data["plant.body.height"][0], abs=1e-12)
    # the sole centres are the plant's own sole outputs
    for leg in range(6):
        for axis, name in enumerate(("x", "y", "z")):
            assert scene.link_end[0, leg, 2, axis] == pytest.approx(
                data[f"plant.leg[{leg + 1}].foot.{name}"][0], abs=1e-9
            )
    # leg I front-left (docs/conventions.md: x to the right, y forward), leg II front-right
    shoulder = scene.link_position[0, :, 0]
    assert shoulder[0, 0] < 0 < shoulder[0, 1] and shoulder[1, 0] > 0 < shoulder[1, 1]
    assert shoulder[4, 1] < 0 and shoulder[4, 0] < 0  # leg V rear-left
    # the body box lies level around the body's CoG
    corners = scene.body_corners[0]
    assert np.allclose(corners.mean(axis=0), scene.body_position[0], atol=1e-12)
    assert np.ptp(corners[:, 2]) == pytest.approx(scene.body_size[2], abs=1e-9)


def test_every_instant_of_a_walk_keeps_its_links_joined(bump):
    _, _, scene = bump
    ends, starts = scene.link_end, scene.link_position
    assert np.max(np.abs(ends[:, :, :2] - starts[:, :, 1:])) < 1e-12  # each link starts where the last ends
    length = np.linalg.norm(ends - starts, axis=-1)
    assert np.allclose(length, scene.link_length[None], atol=1e-12)


def test_a_still_draws_the_body_where_the_projection_puts_it(bump):
    """The body box in both views: its pixels (filled in a colour of its own for the test) span
    the bounding box that the axes' transform gives for the scene's body corners, within 3
    pixels (the outline and antialiasing)."""
    _, data, scene = bump
    plt = render._pyplot()
    frames = render.Frames.of(data, scene)
    fig, (side, top) = plt.subplots(2, 1, figsize=(8, 7))
    k = scene.index(42.5)
    views = render.Views(side, top, scene, frames)
    views.show(k)
    magenta = np.array([255, 0, 255])  # a fill colour nothing else has
    for patch in (views.body_side, views.body_top):
        patch.set_facecolor(magenta / 255)
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)
    height = image.shape[0]
    for ax, columns in ((side, [1, 2]), (top, [1, 0])):
        expected = ax.transData.transform(scene.body_corners[k][:, columns])
        x0, x1 = expected[:, 0].min(), expected[:, 0].max()
        y0, y1 = height - expected[:, 1].max(), height - expected[:, 1].min()  # image rows from the top
        box = ax.get_window_extent()
        rows, cols = np.nonzero(np.all(np.abs(image - magenta) <= 2, axis=-1))
        inside = (cols >= box.x0) & (cols <= box.x1) & (rows >= height - box.y1) & (rows <= height - box.y0)
        rows, cols = rows[inside], cols[inside]
        assert len(rows) > 100, "no body pixels found"
        assert abs(cols.min() - x0) <= 3 and abs(cols.max() - x1) <= 3, (cols.min(), cols.max(), x0, x1)
        assert abs(rows.min() - y0) <= 3 and abs(rows.max() - y1) <= 3, (rows.min(), rows.max(), y0, y1)
    plt.close(fig)


def test_the_recording_reads_back_with_every_entity_and_every_time_step(bump, tmp_path):
    csv, data, scene = bump
    path = recording.write_recording(scene, data, tmp_path / "bump.rrd", "bump")
    rows = recording.read_back(path)
    assert set(rows) == set(recording.entity_paths())
    n = len(data)
    static = {"world/terrain", "world/reference_path"} | {p for p in rows if p.endswith("/shape")}
    for entity, count in rows.items():
        assert count == (0 if entity in static else n), (entity, count)


def test_animate_writes_an_animation_of_the_whole_run_and_stills(bump, tmp_path, capsys):
    csv, data, _ = bump
    sets = ["--set", "plant.terrain.bump.enabled=true"]
    out = tmp_path / "bump.mp4"
    assert main(["animate", str(csv), "--out", str(out), "--speed", "15", "--fps", "10", *sets]) == 0
    written = capsys.readouterr().out.strip().splitlines()
    assert len(written) == 1
    movie = tmp_path / written[0].rsplit("/", 1)[-1]
    assert movie.is_file() and movie.suffix in (".mp4", ".webp")
    if movie.suffix == ".webp":
        from PIL import Image

        with Image.open(movie) as im:
            assert im.n_frames == int(45.0 / 1.5) + 1  # one frame per 1.5 s of the 45 s run
    stills = tmp_path / "stills.png"
    assert main(["animate", str(csv), "--at", "12.5,42.5", "--out", str(stills), *sets]) == 0
    from PIL import Image

    with Image.open(stills) as im:
        assert im.size[0] > 2 * im.size[1] * 0.6  # two columns of views


def test_animate_refuses_bad_input_with_one_line(bump, tmp_path):
    csv, _, _ = bump
    cases = [
        (["animate", str(tmp_path / "none.csv")], "result file not found"),
        (["animate", str(csv), "--at", "200", "--out", str(tmp_path / "s.png")], "outside the run"),
        (["animate", str(csv), "--at", "x"], "--at expects times"),
        (["animate", str(csv), "--no-animation"], "nothing to write"),
    ]
    bad = tmp_path / "bad.csv"
    bad.write_text("time,plant.body.x\n0,0\n")
    cases.append((["animate", str(bad), "--out", str(tmp_path / "b.mp4")], "no column plant.body.y"))
    for args, message in cases:
        r = subprocess.run([sys.executable, "-m", "hexapod_cosim", *args], capture_output=True, text=True)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and message in lines[0], (args, r.stderr)


def test_the_stills_are_at_the_papers_instants_or_the_same_phase():
    assert still_times(150.0) == (42.5, 112.5)
    assert still_times(40.0) == (12.5, 32.5)
    assert still_times(20.0) == (12.5,)
    assert still_times(6.0) == (2.5,)
