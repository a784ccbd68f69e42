"""The primitives scene (tasks/primitives.py): three shapes beside Table 1's, as built and at rest, none a test object.

That the scripted grasp lifts each is in tests/test_robust_training.py, with the other scenes' objects.
"""

import math

import mujoco
import numpy as np
import pytest
import robosuite
from object_checks import assert_rests_where_it_starts

from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.tasks import novel, primitives
from rs_panda_grasp.tasks.mixed import OBJECT_FAMILIES
from rs_panda_grasp.tasks.novel import NOVEL_FAMILIES
from rs_panda_grasp.tasks.primitives import PRIMITIVE_FAMILIES, PandaGraspPrimitives
from rs_panda_grasp.tasks.state import OPEN_FINGER_QPOS

#: Volume (m^3) of each primitive, from its constants: the compiled mass must be 1000 kg/m^3 of it.
VOLUMES = {
    "tall_box": 8 * math.prod(primitives.TALL_BOX_HALF),
    "thin_cylinder": math.pi * primitives.THIN_CYLINDER[0] ** 2 * primitives.THIN_CYLINDER[1],
    "bar": 8 * math.prod(primitives.BAR_HALF),
}
#: Length along x, width across the fingers' closing line (world y) and height of each at rest (m).
EXTENT = {"tall_box": (0.035, 0.035, 0.07), "thin_cylinder": (0.03, 0.03, 0.05), "bar": (0.09, 0.03, 0.025)}
#: The same extents of the novel test objects (tasks/novel.py).
NOVEL_EXTENT = {
    "cube_5cm": (0.05, 0.05, 0.05),
    "box": tuple(2 * h for h in novel.BOX_HALF),
    "tall_cylinder": (0.05, 0.05, 0.08),
    "ball": (0.05, 0.05, 0.05),
    "puck": (0.065, 0.065, 0.02),
}
#: The open Panda gripper's span between its finger joints: 8 cm.
GRIPPER_OPENING = OPEN_FINGER_QPOS[0] - OPEN_FINGER_QPOS[1]


def test_the_scene_holds_table_1_and_the_primitives_and_none_is_a_novel_test_object():
    assert PandaGraspPrimitives.families == OBJECT_FAMILIES + PRIMITIVE_FAMILIES
    assert set(PRIMITIVE_FAMILIES).isdisjoint(NOVEL_FAMILIES)
    for family, extent in EXTENT.items():  # every primitive at least 1 cm off each test object along some axis
        for test_object, test_extent in NOVEL_EXTENT.items():
            assert max(abs(a - b) for a, b in zip(extent, test_extent)) >= 0.01, (family, test_object)
    with pytest.raises(ValueError, match=r"unknown family \['ball'\]; known: \['cube', 'small_cube', 'cylinder', 'screwdriver', 'tall_box'"):
        robosuite.make("PandaGraspPrimitives", robots="Panda", objects=["bar", "ball"])


@pytest.mark.parametrize("family", PRIMITIVE_FAMILIES)
def test_each_primitive_is_its_size_and_mass_and_rests_where_it_starts(family):
    env = make_task("PandaGraspPrimitives", {"objects": [family]})
    env.reset()
    m = env._mj_model
    body = env._object_body
    assert m.body_mass[body] == pytest.approx(1000.0 * VOLUMES[family], rel=1e-6)
    length, width, height = EXTENT[family]
    assert width <= GRIPPER_OPENING - 0.015  # room for the open fingers either side
    (geom,) = np.flatnonzero((m.geom_bodyid == body) & (m.geom_contype > 0))  # one collision geom
    size = m.geom_size[geom]
    if m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_BOX:
        np.testing.assert_allclose(2 * size, [length, width, height], rtol=1e-12)
    else:
        assert m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_CYLINDER
        np.testing.assert_allclose(2 * size[:2], [width, height], rtol=1e-12)
    assert_rests_where_it_starts(env, height)
    env.close()
