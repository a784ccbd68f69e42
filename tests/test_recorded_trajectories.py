"""The step path computes what it computed when the reference trajectories were recorded.

``tests/data/trajectories.npz`` was recorded by ``tests/record_trajectories.py`` at commit 8f06d43,
before the step path was optimised (issue 9). Same actions, same seeded start: every state,
reward, qpos and qvel must agree to 1e-9, for every scene. The two scenes holding the cylinder
(PandaGraspCylinder, PandaGraspAnyObject) were re-recorded on 2026-12-15, when the cylinder's contact
solref became MuJoCo's default (``tasks/cylinder.py``, a deliberate physics change: up to 0.4 mm
in qpos over these 300 steps); the other five still date from before the optimisation.

In PandaGraspAnyObject the three parked objects rested on the floor when it was recorded; they are
now out of the physics (no contacts, held by gravity compensation: ``tasks/mixed.py``). The robot,
the grasped object, the state and the reward must still agree with the recording to 1e-9; the
parked objects must not move at all. PandaGraspNovelObject was recorded when it was added (2026-12-21,
``python tests/record_trajectories.py PandaGraspNovelObject``), with its four parked objects out of the physics.
"""

from __future__ import annotations

import numpy as np
import pytest
from record_trajectories import OPTIONS, PATH, SEED, rollout

from rs_panda_grasp.gym_env import GraspGymEnv

from rs_panda_grasp.tasks import TASKS

RECORDED = np.load(PATH)


def parked_coordinates(task: str) -> tuple[np.ndarray, np.ndarray]:
    """Masks of the qpos and qvel entries of the objects parked off the table in the recorded episode (none outside AnyObject)."""
    env = GraspGymEnv(task=task, **OPTIONS)
    env.reset(seed=SEED)
    core = env.env
    qpos = np.zeros(core._mj_model.nq, dtype=bool)
    qvel = np.zeros(core._mj_model.nv, dtype=bool)
    for family, (qpos_addr, qvel_addr) in getattr(core, "_family_ids", {}).items():
        if family != core.active_family:
            qpos[qpos_addr : qpos_addr + 7] = True
            qvel[qvel_addr : qvel_addr + 6] = True
    env.close()
    return qpos, qvel


@pytest.mark.parametrize("task", sorted(TASKS))
def test_step_path_reproduces_recorded_trajectory(task):
    now = rollout(task, RECORDED["actions"])
    parked = dict(zip(("qpos", "qvel"), parked_coordinates(task)))
    families = getattr(TASKS[task], "families", ())  # the scenes holding several objects park all but one
    assert parked["qpos"].sum() == 7 * max(len(families) - 1, 0)
    for key in ("obs", "reward", "qpos", "qvel"):
        before = RECORDED[f"{task}/{key}"]
        assert now[key].shape == before.shape, key
        if key in parked:
            now_kept, before = now[key][:, ~parked[key]], before[:, ~parked[key]]
        else:
            now_kept = now[key]
        np.testing.assert_allclose(now_kept, before, rtol=0, atol=1e-9, err_msg=f"{task} {key}")
    if parked["qpos"].any():  # out of the physics: exactly where they were put, at rest
        held = now["qpos"][:, parked["qpos"]]
        np.testing.assert_array_equal(held, np.broadcast_to(held[0], held.shape))
        assert not now["qvel"][:, parked["qvel"]].any()


def test_recorded_trajectories_move_and_touch():
    """The reference is not trivial: the arm moves and the reward varies."""
    qpos = RECORDED["PandaGraspCube/qpos"]
    assert np.abs(qpos[-1, :7] - qpos[0, :7]).max() > 0.02
    assert np.ptp(RECORDED["PandaGraspCube/reward"]) > 0.01
