"""The scripted teacher computes what it computed when its actions were recorded.

``tests/data/teacher_actions.npz`` was recorded by ``tests/record_teacher_actions.py`` before the
teacher's per-step work was cut (2026-12-16): the same seeded episodes, the teacher acting, must
give the same actions bit for bit, for every recorded teacher (the stateful script, the stateless
teachers of configs/recommended.yaml's stages, the limit-clamped and null-space variants).
"""

from __future__ import annotations

import numpy as np
import pytest
from record_teacher_actions import PATH, TEACHERS, teacher_actions

RECORDED = np.load(PATH)
EPISODES = [(name, seed) for name, (_, seeds, _, _) in TEACHERS.items() for seed in seeds]


@pytest.mark.parametrize(("name", "seed"), EPISODES)
def test_teacher_reproduces_recorded_actions(name, seed):
    np.testing.assert_array_equal(teacher_actions(name, seed), RECORDED[f"{name}/{seed}"], err_msg=f"{name} seed {seed}")


def test_recorded_teachers_grasp_and_move_every_joint():
    """The reference is not trivial: every teacher closes the gripper and every arm joint moves."""
    for name, seed in EPISODES:
        actions = RECORDED[f"{name}/{seed}"]
        assert (actions[:, 7] == 1.0).any(), (name, seed)
        assert (np.ptp(actions[:, :7], axis=0) > 0.01).all(), (name, seed)
