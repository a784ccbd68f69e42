"""The obstacle scenes: the paper's (the cube) and any object's, with obstacles in a share of the episodes."""

import mujoco
import numpy as np
import pytest
import robosuite

from rs_panda_grasp.tasks.obstacles import PAPER_OBSTACLE_GAP

R_RANGE = [0.08, 0.08]


def _obstacle_centres(env) -> np.ndarray:
    return env._mj_data.xpos[env._obstacle_bodies].copy()


def test_the_cylinders_stand_either_side_of_every_object_wherever_it_starts(make_env):
    env = make_env("PandaGraspAnyObjectObstacles", object_xy_range=R_RANGE)
    families = set()
    for seed in range(16):
        env.rng = np.random.default_rng(seed)
        env.reset()
        families.add(env.active_family)
        assert env.obstacles_present
        x, y = env.object_start_xy
        np.testing.assert_allclose(env._mj_data.xpos[env._object_body][:2], [x, y], atol=2e-3)  # resting where drawn
        centres = _obstacle_centres(env)
        np.testing.assert_allclose(centres[:, :2], [[x, y + PAPER_OBSTACLE_GAP], [x, y - PAPER_OBSTACLE_GAP]], atol=1e-9)
        np.testing.assert_allclose(centres[:, 2], env.table_top_z + env.obstacle_height / 2, atol=1e-9)
    assert families == {"cube", "small_cube", "cylinder", "screwdriver"}


def test_obstacle_probability_draws_the_cylinders_per_episode_and_parks_them_off_the_table(make_env):
    env = make_env("PandaGraspAnyObjectObstacles", object_xy_range=R_RANGE, obstacle_probability=0.5)
    present = []
    for seed in range(60):
        env.rng = np.random.default_rng(1000 + seed)
        env.reset()
        present.append(env.obstacles_present)
        centres = _obstacle_centres(env)
        if env.obstacles_present:
            assert np.abs(centres[:, 1] - env.object_start_xy[1]).max() == pytest.approx(PAPER_OBSTACLE_GAP)
        else:  # out of reach: over a metre from the robot's base, below the table top
            assert np.linalg.norm(centres[:, :2] - [env.robot_base_x, 0.0], axis=1).min() > 1.0
            assert centres[:, 2].max() < env.table_top_z
    assert 15 <= sum(present) <= 45, sum(present)


@pytest.mark.parametrize("p", [0.0, 1.0])
def test_a_certain_coin_is_never_drawn_so_the_episodes_are_those_of_the_scene_without_the_option(make_env, p):
    """p = 0 gives PandaGraspAnyObject's episodes exactly, p = 1 those of the default (the paper's layout always on)."""
    other = make_env("PandaGraspAnyObject" if p == 0.0 else "PandaGraspAnyObjectObstacles", object_xy_range=R_RANGE, joint_noise=0.02)
    env = make_env("PandaGraspAnyObjectObstacles", object_xy_range=R_RANGE, joint_noise=0.02, obstacle_probability=p)
    for seed in range(6):
        for e in (env, other):
            e.rng = np.random.default_rng(seed)
            e.reset()
        assert env.active_family == other.active_family
        np.testing.assert_array_equal(env.object_start_xy, other.object_start_xy)
        np.testing.assert_array_equal(env._mj_data.qpos[env._arm_qpos], other._mj_data.qpos[other._arm_qpos])
        assert env.obstacles_present == (p == 1.0)


def test_a_hand_touching_a_cylinder_is_a_collision_for_any_object(make_env):
    env = make_env("PandaGraspAnyObjectObstacles", objects=["screwdriver"])
    m, d = env._mj_model, env._mj_data
    assert env.obstacle_collision(object_lifted=False) is None
    hand = d.xpos[m.body("gripper0_right_right_gripper").id].copy()
    m.body_pos[env._obstacle_bodies[0]] = hand  # the left cylinder right through the hand
    mujoco.mj_forward(m, d)
    pair = env.obstacle_collision(object_lifted=False)
    assert pair is not None and "obstacle_left" in " ".join(pair)


@pytest.mark.parametrize("task", ["PandaGraspObstacles", "PandaGraspAnyObjectObstacles"])
@pytest.mark.parametrize("bad", [1.5, -0.1, "often", True, float("nan")])
def test_a_bad_obstacle_probability_is_rejected_by_name(task, bad):
    with pytest.raises(ValueError, match="obstacle_probability"):
        robosuite.make(task, robots="Panda", obstacle_probability=bad)


def test_the_gap_must_leave_room_for_the_widest_object():
    with pytest.raises(ValueError, match="obstacle_gap"):
        robosuite.make("PandaGraspAnyObjectObstacles", robots="Panda", obstacle_gap=0.045)
