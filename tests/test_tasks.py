"""Every task of the family: builds, steps, renders; object sizes as compiled; scenes behave physically."""

import os

import gymnasium as gym
import mujoco
import numpy as np
import pytest
import robosuite

from rs_panda_grasp.scripted import ScriptedGrasp, run_scripted_episode
from rs_panda_grasp.tasks import TASKS, PandaGraspEnv


def _geom(env, name):
    m = env._mj_model
    return m.geom(name)


@pytest.mark.parametrize("name", list(TASKS))
def test_each_task_builds_resets_and_steps(name):
    """Needs no GL: runs (and must pass) on a machine without an offscreen context."""
    env = robosuite.make(name, robots="Panda")
    try:
        assert isinstance(env, PandaGraspEnv) and env.description
        env.reset()
        rng = np.random.default_rng(0)
        for _ in range(5):
            obs, reward, terminated, truncated, info = env.step_vector(rng.uniform(-1, 1, 8))
            assert obs.shape == (46,) and np.isfinite(obs).all() and np.isfinite(reward)
            assert not info["sim_unstable"]
        obs_dict, *_ = env.step(np.zeros(8))
        assert obs_dict["robot0_proprio-state"].shape == (36,) and obs_dict["object-state"].shape == (10,)
    finally:
        env.close()
    genv = gym.make(f"rs_panda_grasp/{name}-v0")
    assert genv.observation_space.shape == (46,)
    genv.close()


@pytest.mark.parametrize("name", list(TASKS))
def test_each_task_renders(offscreen_gl, name):
    """Like the video tests: without GL this fails with the render hint (offscreen_gl), never skips."""
    env = robosuite.make(name, robots="Panda", has_offscreen_renderer=True)
    try:
        env.reset()
        frame = env.sim.render(width=64, height=48, camera_name="frontview")
        assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
        assert frame.std() > 5, "a blank frame"
    finally:
        env.close()


def test_gym_env_rgb_array_render_returns_the_frame(offscreen_gl):
    env = gym.make("rs_panda_grasp/PandaGraspCube-v0", render_mode="rgb_array", render_width=80, render_height=60, horizon=40)
    env.reset(seed=0)
    first = env.render()
    assert isinstance(first, np.ndarray) and first.shape == (60, 80, 3) and first.dtype == np.uint8
    assert first.flags["C_CONTIGUOUS"] and first.std() > 5, "a blank frame"
    task = env.unwrapped.env
    raw = task.sim.render(width=80, height=60, camera_name="frontview")
    np.testing.assert_array_equal(first, raw[::-1])  # MuJoCo's bottom-up rows, turned upright
    # the frame shows the current state: drive the arm (scripted grasp) and the picture changes
    script = ScriptedGrasp()
    script.reset(task)
    for _ in range(40):
        env.step(script())
    moved = env.render()
    assert np.abs(moved.astype(float) - first.astype(float)).mean() > 0.5
    env.close()
    plain = gym.make("rs_panda_grasp/PandaGraspCube-v0", horizon=40)
    plain.reset(seed=0)
    assert plain.render() is None and plain.unwrapped.env.sim._render_context_offscreen is None  # no GL asked for
    plain.close()


def test_object_dimensions_in_the_compiled_models(make_env):
    cube = make_env("PandaGraspCube")
    np.testing.assert_allclose(_geom(cube, "object_g0").size, [0.03, 0.03, 0.03])
    small = make_env("PandaGraspSmallCube")
    np.testing.assert_allclose(_geom(small, "object_g0").size, [0.02, 0.02, 0.02])
    assert small._mj_data.xpos[small._object_body][2] == pytest.approx(small.table_top_z + 0.02, abs=1e-3)
    cyl = make_env("PandaGraspCylinder")
    g = _geom(cyl, "object_g0")
    assert g.type[0] == mujoco.mjtGeom.mjGEOM_CYLINDER
    np.testing.assert_allclose(g.size[:2], [0.03, 0.015])  # radius 3 cm, height 3 cm
    sd = make_env("PandaGraspScrewdriver")
    m, d = sd._mj_model, sd._mj_data
    handle, shaft = _geom(sd, "object_handle"), _geom(sd, "object_shaft")
    assert handle.type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE and shaft.type[0] == mujoco.mjtGeom.mjGEOM_CYLINDER
    np.testing.assert_allclose(handle.size[:2], [0.0175, 0.04])  # 3.5 cm thick, 11.5 cm end to end
    np.testing.assert_allclose(shaft.size[:2], [0.003, 0.06])  # 6 mm thick, 12 cm long
    mass = m.body_subtreemass[sd._object_body]
    assert 0.10 < mass < 0.14, mass  # ~90 g polypropylene handle + ~27 g steel shaft
    # lying down: the handle's axis (geom z) is horizontal, along world x, across the fingers' closing line
    axis = d.geom_xmat[handle.id].reshape(3, 3)[:, 2]
    assert abs(axis[0]) > 0.999
    obs = make_env("PandaGraspObstacles")
    for side in ("left", "right"):
        geom = _geom(obs, f"obstacle_{side}_g0")
        np.testing.assert_allclose(geom.size[:2], [0.02, 0.04])  # radius 2 cm, height 8 cm
    centres = obs._mj_data.xpos[obs._obstacle_bodies]
    np.testing.assert_allclose(centres[:, 1], [0.03, -0.23], atol=1e-9)  # the authors' layout
    np.testing.assert_allclose(centres[:, 2], obs.table_top_z + 0.04)


@pytest.mark.parametrize("name", ["PandaGraspCylinder", "PandaGraspScrewdriver"])
def test_round_objects_lie_still(make_env, name):
    env = make_env(name)
    d = env._mj_data
    start = d.xpos[env._object_body].copy()
    for _ in range(150):
        env.step_vector(np.zeros(8))
    assert np.linalg.norm(d.xpos[env._object_body] - start) < 1e-3
    assert np.linalg.norm(d.qvel[env._object_qvel : env._object_qvel + 6]) < 1e-2


@pytest.mark.parametrize("name", ["PandaGraspSmallCube", "PandaGraspCylinder", "PandaGraspScrewdriver"])
def test_scripted_grasp_lifts_every_object(make_env, name):
    env = make_env(name)
    result = run_scripted_episode(env, ScriptedGrasp())
    assert result["success"] and result["success_steps"] > 50, result
    assert result["max_object_height"] > 0.1
    if name == "PandaGraspScrewdriver":  # held by the handle, not the shaft
        d = env._mj_data
        handle = env._mj_model.geom("object_handle").id
        pads = {env._mj_model.geom(f"gripper0_right_finger{i}_pad_collision").id for i in (1, 2)}
        touching = {
            (int(d.contact.geom1[i]), int(d.contact.geom2[i])) for i in range(d.ncon)
        }
        for pad in pads:
            assert (pad, handle) in touching or (handle, pad) in touching


def _robot_touches_object(env):
    d = env._mj_data
    g1, g2 = d.contact.geom1[: d.ncon], d.contact.geom2[: d.ncon]
    return bool(np.any((env._is_robot[g1] & env._is_object[g2]) | (env._is_robot[g2] & env._is_object[g1])))


@pytest.mark.parametrize("speed", [0.1, -0.05])
def test_conveyor_carries_the_cube_at_the_set_speed_until_grasped(make_env, speed):
    env = make_env("PandaGraspMovingCube", conveyor_speed=speed)
    policy = ScriptedGrasp()
    policy.reset(env)
    d = env._mj_data
    touched, checked, succeeded = False, 0, 0
    for _ in range(600):
        _, _, _, info = env.step(policy())
        touched = touched or _robot_touches_object(env)
        if not touched:
            v = d.qvel[env._object_qvel : env._object_qvel + 2]
            assert abs(v[1] - speed) <= 0.05 * abs(speed) and abs(v[0]) <= 0.05 * abs(speed), v
            checked += 1
            assert env.belt_velocity() == pytest.approx(speed, rel=1e-3)
        succeeded += int(info["success"])
    assert checked > 150  # the cube rode the belt for most of a second before the hand reached it
    assert env.belt_velocity() == pytest.approx(speed, rel=0.01)  # the drive holds the belt's speed
    if speed == 0.1:
        # lifted off the running belt: the cube no longer moves with it
        assert succeeded > 50 and abs(d.qvel[env._object_qvel + 1] - speed) > 0.05


def test_conveyor_speed_option_is_validated():
    for bad in (1.0, float("nan"), "fast"):
        with pytest.raises(ValueError, match="conveyor_speed"):
            robosuite.make("PandaGraspMovingCube", robots="Panda", conveyor_speed=bad)


def test_obstacles_scripted_grasp_comes_straight_down_between_the_cylinders(make_env):
    env = make_env("PandaGraspObstacles")
    policy = ScriptedGrasp()
    policy.reset(env)
    m, d = env._mj_model, env._mj_data
    robot_geoms = [g for g in np.flatnonzero(env._is_robot) if m.geom_contype[g] or m.geom_conaffinity[g]]
    obstacle_geoms = np.flatnonzero(env._is_obstacle)
    fromto = np.zeros(6)
    clearance, successes = np.inf, 0
    for _ in range(600):
        _, _, _, info = env.step(policy())
        assert not info["collision"], info["collision_pair"]
        successes += int(info["success"])
        if policy.stage in ("descend", "close"):
            for g in robot_geoms:
                for o in obstacle_geoms:
                    clearance = min(clearance, mujoco.mj_geomDistance(m, d, int(g), int(o), 0.05, fromto))
    assert successes > 50
    assert 0.0 < clearance < 0.02  # it passed close by the cylinders ("just room for the hand")


def test_obstacles_follow_the_cube_and_validate_the_gap(make_env):
    env = make_env("PandaGraspObstacles", object_offset=(0.05, 0.02), obstacle_gap=0.15)
    centres = env._mj_data.xpos[env._obstacle_bodies]
    np.testing.assert_allclose(centres[:, :2], [[0.05, -0.08 + 0.15], [0.05, -0.08 - 0.15]], atol=1e-9)
    with pytest.raises(ValueError, match="obstacle_gap"):
        robosuite.make("PandaGraspObstacles", robots="Panda", obstacle_gap=0.04)


def test_docs_list_every_task_with_its_picture():
    import pathlib

    from rs_panda_grasp.tasks.gallery import task_table

    docs = pathlib.Path(__file__).resolve().parents[1] / "docs"
    text = (docs / "tasks.md").read_text()
    assert task_table(TASKS) in text  # regenerate with python -m rs_panda_grasp.tasks.gallery
    for name in TASKS:
        png = docs / "img" / f"{name}.png"
        assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    readme = (docs.parent / "README.md").read_text()
    listed = {line.split("`")[1] for line in readme.splitlines() if line.startswith("| `PandaGrasp")}
    assert listed >= set(TASKS), f"README's task table lacks {sorted(set(TASKS) - listed)}"


def _gallery_without_rendering(monkeypatch):
    """The gallery module with ``render_task`` replaced by a 4x4 picture (and MUJOCO_GL restored afterwards)."""
    from rs_panda_grasp.tasks import gallery

    monkeypatch.setenv("MUJOCO_GL", os.environ.get("MUJOCO_GL", "egl"))
    monkeypatch.setattr(gallery, "render_task", lambda name: np.zeros((4, 4, 3), dtype=np.uint8))
    return gallery


@pytest.mark.parametrize("layout, wrong", [
    ({}, "no such folder"),
    ({"notes.md": "x"}, "no tasks.md there"),
    ({"tasks.md": "# Tasks\n\nno markers\n"}, "lacks the <!-- tasks:begin -->"),
    ({"tasks.md": "<!-- tasks:end -->\n<!-- tasks:begin -->\n"}, "lacks the <!-- tasks:begin -->"),
    ({"tasks.md": "<!-- tasks:begin -->\n<!-- tasks:end -->\n", "img": "a file"}, "is a file, not a folder"),
])
def test_gallery_refuses_a_wrong_docs_folder_before_rendering(tmp_path, monkeypatch, capsys, layout, wrong):
    gallery = _gallery_without_rendering(monkeypatch)
    monkeypatch.setattr(gallery, "render_task", lambda name: pytest.fail("rendered before checking --docs"))
    docs = tmp_path / "docs"
    if layout:
        docs.mkdir()
        for name, text in layout.items():
            (docs / name).write_text(text)
    assert gallery.main(["--docs", str(docs)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and wrong in err
    assert not (docs / "img").is_dir()


def test_gallery_rewrites_only_the_marked_table(tmp_path, monkeypatch):
    gallery = _gallery_without_rendering(monkeypatch)
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "tasks.md").write_text("before\n<!-- tasks:begin -->\nold table\n<!-- tasks:end -->\nafter\n")
    assert gallery.main(["--docs", str(docs)]) == 0
    text = (docs / "tasks.md").read_text()
    assert text.startswith("before\n<!-- tasks:begin -->\n") and text.endswith("<!-- tasks:end -->\nafter\n")
    assert gallery.task_table(TASKS) in text and "old table" not in text
    assert sorted(p.name for p in (docs / "img").iterdir()) == sorted(f"{name}.png" for name in TASKS)
