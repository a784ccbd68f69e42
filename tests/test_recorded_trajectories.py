"""The step path computes what it computed when the reference trajectories were recorded.

``tests/data/trajectories.npz`` was recorded by ``tests/record_trajectories.py`` at commit 8f06d43,
before the step path was optimised (issue 9). Same actions, same seeded start: every state,
reward, qpos and qvel must agree to 1e-9, for every scene. The two scenes holding the cylinder
(PandaGraspCylinder, PandaGraspAnyObject) were re-recorded on 2026-12-15, when the cylinder's contact
solref became MuJoCo's default (``tasks/cylinder.py``, a deliberate physics change: up to 0.4 mm
in qpos over these 300 steps); the other five still date from before the optimisation.
"""

from __future__ import annotations

import numpy as np
import pytest
from record_trajectories import PATH, rollout

from rs_panda_grasp.tasks import TASKS

RECORDED = np.load(PATH)


@pytest.mark.parametrize("task", sorted(TASKS))
def test_step_path_reproduces_recorded_trajectory(task):
    now = rollout(task, RECORDED["actions"])
    for key in ("obs", "reward", "qpos", "qvel"):
        before = RECORDED[f"{task}/{key}"]
        assert now[key].shape == before.shape, key
        np.testing.assert_allclose(now[key], before, rtol=0, atol=1e-9, err_msg=f"{task} {key}")


def test_recorded_trajectories_move_and_touch():
    """The reference is not trivial: the arm moves and the reward varies."""
    qpos = RECORDED["PandaGraspCube/qpos"]
    assert np.abs(qpos[-1, :7] - qpos[0, :7]).max() > 0.02
    assert np.ptp(RECORDED["PandaGraspCube/reward"]) > 0.01
