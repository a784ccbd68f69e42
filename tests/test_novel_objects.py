"""The novel-object scene (tasks/novel.py): objects outside Table 1, as built and at rest.

That the scripted grasp lifts each is in tests/test_robust_training.py, with the Table 1 objects.
"""

import math

import mujoco
import numpy as np
import pytest
import robosuite
from object_checks import assert_rests_where_it_starts

from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.tasks import novel
from rs_panda_grasp.tasks.mixed import OBJECT_FAMILIES
from rs_panda_grasp.tasks.novel import NOVEL_FAMILIES
from rs_panda_grasp.tasks.state import OPEN_FINGER_QPOS

#: Volume (m^3) of each novel object, from its constants: the compiled mass must be 1000 kg/m^3 of it.
VOLUMES = {
    "cube_5cm": (2 * novel.CUBE_5CM_HALF) ** 3,
    "box": 8 * math.prod(novel.BOX_HALF),
    "tall_cylinder": math.pi * novel.TALL_CYLINDER[0] ** 2 * novel.TALL_CYLINDER[1],
    "ball": 4 / 3 * math.pi * novel.BALL_RADIUS**3,
    "puck": math.pi * novel.PUCK[0] ** 2 * novel.PUCK[1],
}
#: Width (m) across the fingers' closing line (world y) and height of each at rest.
WIDTH_HEIGHT = {
    "cube_5cm": (0.05, 0.05),
    "box": (0.04, 0.05),
    "tall_cylinder": (0.05, 0.08),
    "ball": (0.05, 0.05),
    "puck": (0.065, 0.02),
}
#: The open Panda gripper's span between its finger joints: 8 cm.
GRIPPER_OPENING = OPEN_FINGER_QPOS[0] - OPEN_FINGER_QPOS[1]


def test_the_novel_families_are_none_of_table_1s_and_the_scene_refuses_those():
    assert set(NOVEL_FAMILIES).isdisjoint(OBJECT_FAMILIES) and len(set(NOVEL_FAMILIES)) == 5
    with pytest.raises(ValueError, match=r"unknown family \['cube'\]; known: \['cube_5cm', 'box'"):
        robosuite.make("PandaGraspNovelObject", robots="Panda", objects=["cube", "ball"])
    with pytest.raises(ValueError, match="objects must be a non-empty list"):
        robosuite.make("PandaGraspNovelObject", robots="Panda", objects=[])


@pytest.mark.parametrize("family", NOVEL_FAMILIES)
def test_each_novel_object_is_its_size_and_mass_and_rests_where_it_starts(family):
    env = make_task("PandaGraspNovelObject", {"objects": [family]})
    env.reset()
    m = env._mj_model
    body = env._object_body
    assert m.body_mass[body] == pytest.approx(1000.0 * VOLUMES[family], rel=1e-6)
    width, height = WIDTH_HEIGHT[family]
    assert width <= GRIPPER_OPENING - 0.015  # room for the open fingers either side
    (geom,) = np.flatnonzero((m.geom_bodyid == body) & (m.geom_contype > 0))  # one collision geom
    size = m.geom_size[geom]
    if m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_BOX:
        np.testing.assert_allclose(2 * size[1:], [width, height], rtol=1e-12)
    elif m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_SPHERE:
        assert 2 * size[0] == pytest.approx(width) == pytest.approx(height)
    else:
        assert m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_CYLINDER
        np.testing.assert_allclose(2 * size[:2], [width, height], rtol=1e-12)
    assert_rests_where_it_starts(env, height)
    env.close()
