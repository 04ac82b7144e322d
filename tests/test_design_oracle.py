"""The controller's LQI designs (Sec. 4.3, Eq. 11-16) against an independent oracle.

``cargo xtask design`` prints every design the controller computes at initialisation: the
posture LQI (support sets 1 and 2, K_t = posture.Kt and K_t = 1 N m/A) and the walking-directional
LQI (support sets 1 and 2, middle legs at +5 and -5 deg). Each entry holds the augmented system of
Eq. (13), x_g = [e; x], with its weights Q, R (Eq. 14), the Riccati solution P (Eq. 16), the gain
F = R^-1 B^T P = [F_e F_x] (Eq. 15) and the closed-loop eigenvalues of A - B F.

The oracle is scipy's ``solve_continuous_are``. The JSON comes from ``cargo xtask
design`` in the repository root (CI builds xtask first), or from the file HEXAPOD_DESIGN_JSON names
(e.g. ``report/design.json`` of ``make demo``).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO
from scipy.linalg import solve_continuous_are
from scipy.optimize import linear_sum_assignment

TOL = 1e-6  # relative Frobenius error of P and F, relative error of each eigenvalue
DESIGN_CMD = ["cargo", "xtask", "design"]  # the alias of .cargo/config.toml (release build)
MATRIX_KEYS = ("A", "B", "C", "Q", "R", "P", "F", "F_e", "F_x")


def run_design(params: Path | None = None) -> dict:
    """The design JSON of ``cargo xtask design [--params FILE]``."""
    cmd = DESIGN_CMD + (["--params", str(params)] if params is not None else [])
    try:
        done = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=1200)
    except FileNotFoundError:
        pytest.fail("cargo is not on PATH: cannot run `cargo xtask design`", pytrace=False)
    if done.returncode != 0:
        pytest.fail(f"`{' '.join(cmd)}` failed ({done.returncode}):\n{done.stderr[-3000:]}", pytrace=False)
    try:
        return json.loads(done.stdout)
    except ValueError as exc:
        pytest.fail(f"`{' '.join(cmd)}` printed no JSON ({exc}):\n{done.stdout[:2000]}", pytrace=False)


@pytest.fixture(scope="module")
def design() -> dict:
    path = os.environ.get("HEXAPOD_DESIGN_JSON")
    if path:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    return run_design()


def entries(design: dict):
    """(kind, entry, its matrices as arrays) for every posture and walking design."""
    out = []
    for kind in ("posture", "walking"):
        for entry in design[kind]:
            mats = {k: np.atleast_2d(np.array(entry[k], dtype=float)) for k in MATRIX_KEYS}
            out.append((kind, entry, mats))
    return out


def rel(a: np.ndarray, b: np.ndarray) -> float:
    """||a - b||_F / ||b||_F."""
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def check_all(design, check) -> None:
    """Run ``check(kind, entry, mats)`` (returns an error text or None) on every entry; fail with
    all the errors at once."""
    errors = []
    for kind, entry, mats in entries(design):
        problem = check(kind, entry, mats)
        if problem:
            errors.append(f"{kind} '{entry.get('name')}': {problem}")
    assert not errors, "\n".join(errors)


def test_every_design_is_there(design):
    # Sec. 5: "the influence of the interference was increased to K_t = 1 Nm/A"; Table 2: 6.92.
    kt = design["parameters"]["posture.Kt"]
    posture = {(e["support_set"], round(e["Kt"], 9)) for e in design["posture"]}
    assert posture == {(s, round(k, 9)) for s in (1, 2) for k in {kt, 1.0}}
    # Sec. 4.2: the middle legs' rotating angle is fixed at ±5° in B_d.
    walking = {(e["support_set"], round(np.degrees(e["middle_angle"]), 6)) for e in design["walking"]}
    assert walking == {(s, a) for s in (1, 2) for a in (5.0, -5.0)}
    # support sets (docs/conventions.md): 1 = legs I, IV, V; 2 = legs II, III, VI
    for e in design["posture"] + design["walking"]:
        assert sorted(e["legs"]) == {1: [1, 4, 5], 2: [2, 3, 6]}[e["support_set"]], e["name"]


def test_dimensions_follow_the_state_order(design):
    def check(kind, entry, mats):
        n = len(design["state_order"][kind])
        n_e = sum(name.startswith("e_") for name in design["state_order"][kind])
        A, B, C, Q, R = (mats[k] for k in "ABCQR")
        m = B.shape[1]
        # C: of the augmented system, [0 C_pd] (n_e x n), or C_pd itself (n_e x (n - n_e))
        c_shape = C.shape if C.shape in ((n_e, n), (n_e, n - n_e)) else (n_e, n)
        shapes = {
            "A": (n, n),
            "B": (n, m),
            "C": c_shape,
            "Q": (n, n),
            "R": (m, m),
            "P": (n, n),
            "F": (m, n),
            "F_e": (m, n_e),
            "F_x": (m, n - n_e),
        }
        wrong = [f"{k} is {mats[k].shape}, expected {s}" for k, s in shapes.items() if mats[k].shape != s]
        return "; ".join(wrong) or None

    check_all(design, check)


def test_augmented_system_has_the_form_of_eq_12(design):
    # Eq. (12): A_g = [[0, -C_pd], [0, A_pd]], B_g = [[0], [B_pd]]; C picks -(de/dt) from x.
    def check(kind, entry, mats):
        A, B, C = mats["A"], mats["B"], mats["C"]
        n_e = C.shape[0]
        c_pd = C[:, n_e:] if C.shape[1] == A.shape[0] else C
        problems = []
        if C.shape[1] == A.shape[0] and np.any(C[:, :n_e] != 0):
            problems.append("C has non-zero columns for e")
        if np.any(A[:, :n_e] != 0):
            problems.append("A has non-zero columns for the integrated errors e")
        if not np.allclose(A[:n_e, n_e:], -c_pd, rtol=0, atol=1e-12):
            problems.append("the e rows of A are not -C_pd")
        if np.any(B[:n_e] != 0):
            problems.append("B has non-zero rows for e")
        return "; ".join(problems) or None

    check_all(design, check)


def test_weights_are_those_of_table_2(design):
    # Table 2: posture "Q = diag(10^3, 10^3, 10^3, 0, ..., 0), R = diag(1, 1, 1)";
    # walking "Q = diag(10^2, 10^2, 10^2, 0, ..., 0), R = diag(1, ..., 1)".
    params = design["parameters"]
    assert params["posture.q"] == 1e3 and params["posture.r"] == 1.0
    assert params["walking.q"] == 1e2 and params["walking.r"] == 1.0

    def check(kind, entry, mats):
        Q, R = mats["Q"], mats["R"]
        n_e = mats["C"].shape[0]
        q, r = params[f"{kind}.q"], params[f"{kind}.r"]
        expected_q = np.diag([q] * n_e + [0.0] * (Q.shape[0] - n_e))
        if not np.array_equal(Q, expected_q):
            return f"Q is not diag({q} x {n_e}, 0, ...)"
        if not np.array_equal(R, r * np.eye(R.shape[0])):
            return f"R is not {r} I"
        return None

    check_all(design, check)


def test_riccati_solution_matches_scipy(design):
    # Eq. (16): P A_g + A_g^T P - P B_g R^-1 B_g^T P + Q = 0, P the unique stabilising solution.
    def check(kind, entry, mats):
        A, B, Q, R, P = (mats[k] for k in "ABQRP")
        oracle = solve_continuous_are(A, B, Q, R)
        err = rel(P, oracle)
        asym = float(np.linalg.norm(P - P.T) / np.linalg.norm(P))
        problems = []
        if not err <= TOL:
            problems.append(f"P differs from scipy's by {err:.2e} (relative Frobenius, limit {TOL:g})")
        if not asym <= TOL:
            problems.append(f"P is not symmetric ({asym:.2e})")
        return "; ".join(problems) or None

    check_all(design, check)


def test_gain_is_r_inverse_bt_p(design):
    # Eq. (15): u = -R^-1 B_g^T P x_g = -[F_e F_x] [e; x].
    def check(kind, entry, mats):
        A, B, Q, R, F = (mats[k] for k in "ABQRF")
        oracle = np.linalg.solve(R, B.T @ solve_continuous_are(A, B, Q, R))
        err = rel(F, oracle)
        return None if err <= TOL else f"F differs from R^-1 B^T P (scipy) by {err:.2e} (limit {TOL:g})"

    check_all(design, check)


def test_gain_splits_into_f_e_and_f_x_at_the_number_of_outputs(design):
    def check(kind, entry, mats):
        F, C = mats["F"], mats["C"]
        n_out = C.shape[0]  # outputs y = C x: one integrated error per output
        problems = []
        if not np.array_equal(mats["F_e"], F[:, :n_out]):
            problems.append(f"F_e is not the first {n_out} columns of F")
        if not np.array_equal(mats["F_x"], F[:, n_out:]):
            problems.append(f"F_x is not the columns of F after the first {n_out}")
        return "; ".join(problems) or None

    check_all(design, check)


def test_closed_loop_is_stable_and_its_eigenvalues_match(design):
    def check(kind, entry, mats):
        A, B, F = mats["A"], mats["B"], mats["F"]
        ours = np.linalg.eigvals(A - B @ F)
        listed = np.array([complex(re, im) for re, im in entry["eigenvalues"]])
        problems = []
        if ours.real.max() >= 0:
            problems.append(f"A - B F has an eigenvalue with real part {ours.real.max():.3g} >= 0")
        if listed.size != ours.size:
            return f"the JSON lists {listed.size} eigenvalues, A - B F has {ours.size}"
        if listed.real.max() >= 0:
            problems.append(f"the JSON lists an eigenvalue with real part {listed.real.max():.3g} >= 0")
        # pair them up (closest overall), then compare each pair relative to its magnitude
        cost = np.abs(listed[:, None] - ours[None, :])
        rows, cols = linear_sum_assignment(cost)
        scale = np.maximum(np.abs(ours[cols]), 1e-9 * np.abs(ours).max())
        worst = float(np.max(cost[rows, cols] / scale))
        if not worst <= TOL:
            problems.append(f"the JSON's eigenvalues differ from eig(A - B F) by up to {worst:.2e} relative")
        return "; ".join(problems) or None

    check_all(design, check)


def test_heavier_body_changes_the_walking_gains(design, tmp_path):
    # The walking model (Eq. 9) depends on the body mass and, through B_d (Eq. 10), on l_1: the
    # controller exposes a body mass if any parameter name has "mass" in it; else l_1 stands in.
    params = design["parameters"]
    mass = sorted(k for k in params if "mass" in k.lower())
    if mass:
        name, value = mass[0], 1.5 * params[mass[0]]
    else:
        name, value = "geometry.l1", 0.15  # m, instead of 0.082
    assert value != params[name]
    changed_file = tmp_path / "changed.toml"
    changed_file.write_text(f'"{name}" = {value!r}\n', encoding="utf-8")
    changed = run_design(changed_file)
    assert changed["parameters"][name] == pytest.approx(value)

    def by_key(d):
        return {(e["support_set"], round(e["middle_angle"], 9)): np.array(e["F"], dtype=float) for e in d["walking"]}

    base, other = by_key(design), by_key(changed)
    assert base.keys() == other.keys()
    for key in base:
        diff = rel(other[key], base[key])
        assert diff > 1e-3, f"walking F of {key} changed by only {diff:.2e} with {name} = {value}"
