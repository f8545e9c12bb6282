"""The Python module (issue 17): read, fit, blend to numpy, write BVH and glTF, check, sweep and the crowd
filling numpy arrays in place, on two shared takes; each result is compared with what the
`gaitspace` tool gives for the same inputs.

Run by ctest python.pytest: PYTHONPATH=build/python GAITSPACE_BIN=build/bin/gaitspace
GAITSPACE_SHARED_DATA=../shared/data python3 -m pytest tests/python
"""
import json
import os
import subprocess

import numpy as np
import pytest

import gaitspace as gs

DATA = os.environ.get("GAITSPACE_SHARED_DATA", os.path.join(os.path.dirname(__file__), "../../../shared/data"))
TOOL = os.environ.get("GAITSPACE_BIN", "gaitspace")
TAKES = [os.path.join(DATA, "bandai-namco-walk", f"dataset-2_walk_{s}_001.bvh") for s in ("normal", "elderly")]


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    """The two takes fitted by the module and by `gaitspace fit` (the same defaults)."""
    tmp = tmp_path_factory.mktemp("fit")
    s = gs.fit(TAKES, names=["normal", "elderly"])
    s.write(str(tmp / "module.json"))
    subprocess.run([TOOL, "fit", *TAKES, "-o", str(tmp / "tool.json")], check=True, capture_output=True)
    return s, tmp


def test_fit_equals_the_tool(fitted):
    s, tmp = fitted
    assert s.names == ["normal", "elderly"]
    assert (tmp / "module.json").read_bytes() == (tmp / "tool.json").read_bytes()
    assert gs.read_set(str(tmp / "tool.json")).names == s.names


def test_read_bvh_gives_unit_quaternions_and_metres():
    m = gs.read_bvh(TAKES[0])
    a = m.arrays()
    frames, joints = a["rotations"].shape[:2]
    assert frames == m.num_frames > 100 and a["rotations"].shape[2] == 4
    assert len(a["joint_names"]) == joints and a["root_positions"].shape == (frames, 3)
    assert np.allclose(np.linalg.norm(a["rotations"], axis=2), 1.0, atol=1e-12)
    height = a["root_positions"][:, 2]  # the body root (hips) above the floor, Z up, metres
    assert 0.7 < height.mean() < 1.3, (a["body_root"], height.mean())
    travel = np.linalg.norm(a["root_positions"][-1, :2] - a["root_positions"][0, :2])
    assert travel > 1.0  # a walk moves on
    p = m.world_positions()
    assert p.shape == (frames, len(m.joint_names), 3)
    assert np.allclose(p[:, m.joint_names.index(a["body_root"])], a["root_positions"])


def test_blend_sampled_and_written_equals_the_tool(fitted, tmp_path):
    s, tmp = fitted
    blend = s.blend({"elderly": 1.5})
    assert 0.8 < blend.period_s < 1.6 and 0.2 < blend.speed_mps < 2.0
    walk = s.sample(blend, fps=30, cycles=4)
    assert walk.num_frames == round(4 * blend.period_s * 30)
    arrays = walk.arrays()
    assert arrays["rotations"].shape == (walk.num_frames, len(arrays["joint_names"]), 4)
    walk.write_bvh(str(tmp_path / "module.bvh"))
    walk.write_gltf(str(tmp_path / "module.glb"), "elderly=1.5")
    subprocess.run([TOOL, "blend", str(tmp / "tool.json"), "--weights", "elderly=1.5", "--feet", "raw", "--gltf",
                    str(tmp_path / "tool.glb")], check=True, capture_output=True)
    assert (tmp_path / "module.glb").read_bytes() == (tmp_path / "tool.glb").read_bytes()
    subprocess.run([TOOL, "blend", str(tmp / "tool.json"), "--weights", "elderly=1.5", "--feet", "raw", "--bvh",
                    str(tmp_path / "tool.bvh")], check=True, capture_output=True)
    assert (tmp_path / "module.bvh").read_bytes() == (tmp_path / "tool.bvh").read_bytes()
    with pytest.raises(ValueError, match="unknown gait 'sleepy'"):
        s.blend({"sleepy": 1.0})


def test_check_is_the_tools_verdict(fitted):
    s, tmp = fitted
    r = s.check({"elderly": 1.5}, controller="none", cycles=4)
    out = subprocess.run([TOOL, "check", str(tmp / "tool.json"), "--weights", "elderly=1.5", "--controller", "none",
                          "--cycles", "4", "--json"], capture_output=True, text=True)
    tool = json.loads(out.stdout)
    assert r["verdict"] == tool["verdict"] and r["reasons"] == tool["reasons"]
    assert r["plausible"] == (r["verdict"] == "plausible")
    assert set(r["metrics"]) and all(np.isfinite(v) for v in r["metrics"].values())
    with pytest.raises(ValueError, match="unknown controller"):
        s.check({}, controller="nobody")


def test_sweep_visits_every_point_of_the_shape(fitted):
    s, _ = fitted
    rows = s.sweep("line", "normal:elderly", -0.5, 1.5, step=1.0, controller="none", cycles=2)
    assert [r["key"] for r in rows] == ["normal=1.5,elderly=-0.5", "normal=0.5,elderly=0.5", "normal=-0.5,elderly=1.5"]
    assert all(r["verdict"] in ("plausible", "implausible", "unstable") for r in rows)
    with pytest.raises(ValueError, match="is not A:B"):
        s.sweep("line", "normal", 0, 1)


def test_crowd_fills_numpy_arrays_in_place(fitted):
    s, _ = fitted
    n = 40
    crowd = gs.Crowd(s, n)
    rng = np.random.default_rng(3)
    for c in range(n):
        crowd.set_weights(c, list(rng.uniform(-0.5, 1.5, 2)))
    rotations = np.zeros((n, crowd.num_rotations, 4), dtype=np.float32)
    roots = np.zeros((n, 3), dtype=np.float32)
    angles = np.zeros((n, crowd.num_angles), dtype=np.float32)
    phases = rng.uniform(0, 1, n)
    address = rotations.__array_interface__["data"][0]
    crowd.evaluate(phases, rotations, roots, angles)
    assert rotations.__array_interface__["data"][0] == address  # the same memory, written in place
    assert np.allclose(np.linalg.norm(rotations, axis=2), 1.0, atol=1e-5)
    assert np.abs(roots).max() > 0
    before = phases.copy()
    crowd.advance(0.5, phases)
    assert np.all(phases > before)
    # Character 0 alone with the same weights gives the same pose (a crowd of one).
    one = gs.Crowd(s, 1)
    w = list(rng.uniform(-0.5, 1.5, 2))
    crowd.set_weights(0, w)
    one.set_weights(0, w)
    crowd.evaluate(phases, rotations, roots, angles)
    r1 = np.zeros((1, one.num_rotations, 4), dtype=np.float32)
    one.evaluate(phases[:1], r1, np.zeros((1, 3), np.float32), np.zeros((1, one.num_angles), np.float32))
    assert np.array_equal(r1[0], rotations[0])
    with pytest.raises(ValueError, match="float32"):
        crowd.evaluate(phases, rotations.astype(np.float64), roots, angles)  # a copy would be written, not refused


def test_crowd_shares_one_series_between_characters(fitted):
    s, _ = fitted
    n = 300
    crowd = gs.Crowd(s, n)
    own = crowd.state_bytes
    w = [1.25, -0.25]
    t = crowd.add_shared(w)
    assert t == 1  # shared series 0 is the average gait, everyone's at the start
    for c in range(n):
        crowd.use_shared(c, t)
    # Character 0 of a crowd with the blend of its own: the same pose to float accuracy.
    single = gs.Crowd(s, 1)
    single.set_weights(0, w)
    assert single.state_bytes > 0
    phases = np.linspace(-2.0, 3.0, n)
    rotations = np.zeros((n, crowd.num_rotations, 4), dtype=np.float32)
    crowd.evaluate(phases, rotations, np.zeros((n, 3), np.float32), np.zeros((n, crowd.num_angles), np.float32))
    for c in (0, 77, n - 1):
        r1 = np.zeros((1, single.num_rotations, 4), dtype=np.float32)
        single.evaluate(phases[c:c + 1], r1, np.zeros((1, 3), np.float32), np.zeros((1, single.num_angles), np.float32))
        assert np.abs(r1[0] - rotations[c]).max() < 1e-5
    # One more table, no series per character: the state grew by the table alone.
    assert crowd.state_bytes - own < 400_000
    with pytest.raises(ValueError, match="shared series 5"):
        crowd.use_shared(0, 5)
