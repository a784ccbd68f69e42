"""Objects outside Table 1, which no shipped policy was trained on: a zero-shot test of generalisation.

The robust base trains on all four Table 1 objects, so its Table 1 rows measure objects it has met.
This scene holds five others, one drawn per episode exactly as ``PandaGraspAnyObject`` draws (the
others parked out of the physics), so any policy evaluates on them unchanged:

    python -m rs_panda_grasp.evaluate POLICY --env PandaGraspNovelObject --env-option "object_xy_range=[0.08,0.08]" ...

Each departs from the training set along one axis (sizes in the constants below): a cube between the
two training cubes (interpolation), a box longer than it is wide, a cylinder taller than any training
object, a ball (it rolls when touched), and a puck lower and wider than the training cylinder. The
state does not say which object is on the table (it never does): the policy sees its position and
orientation only. All stay within the Panda gripper's 8 cm opening and have the training objects'
density (1000 kg/m^3) and MuJoCo's default contact ``solref``.
"""

from __future__ import annotations

from robosuite.models.objects import BallObject, BoxObject, MujocoObject

from rs_panda_grasp.tasks.cylinder import make_cylinder
from rs_panda_grasp.tasks.mixed import PandaGraspAnyObject

#: The families, named for what departs from the training set.
NOVEL_FAMILIES: tuple[str, ...] = ("cube_5cm", "box", "tall_cylinder", "ball", "puck")
#: Half-sizes (m). The 5 cm cube lies between the 4 cm and 6 cm training cubes.
CUBE_5CM_HALF = 0.025
#: The box: 4 cm across the fingers' closing line (world y), 8 cm along x, 5 cm tall.
BOX_HALF = (0.04, 0.02, 0.025)
#: The tall cylinder: radius 2.5 cm, 8 cm tall (the tallest training object is the 6 cm cube).
TALL_CYLINDER = (0.025, 0.08)
#: The ball: radius 2.5 cm. A sphere rests on one point and rolls from the first touch.
BALL_RADIUS = 0.025
#: The puck: radius 3.25 cm (6.5 cm across, 1.5 cm of clearance in the open gripper), 2 cm tall.
PUCK = (0.0325, 0.02)
#: Green, so that a video tells them from the red cubes and the blue cylinder of Table 1.
NOVEL_RGBA = (0.25, 0.7, 0.3, 1.0)
DENSITY = 1000.0


def make_novel_object(family: str) -> MujocoObject:
    """The object of one novel family, named after it."""
    if family == "cube_5cm":
        return BoxObject(name=family, size=[CUBE_5CM_HALF] * 3, rgba=list(NOVEL_RGBA), density=DENSITY)
    if family == "box":
        return BoxObject(name=family, size=list(BOX_HALF), rgba=list(NOVEL_RGBA), density=DENSITY)
    if family == "ball":
        return BallObject(name=family, size=[BALL_RADIUS], rgba=list(NOVEL_RGBA), density=DENSITY)
    if family in ("tall_cylinder", "puck"):
        radius, height = TALL_CYLINDER if family == "tall_cylinder" else PUCK
        return make_cylinder(family, radius, height, NOVEL_RGBA)
    raise ValueError(f"unknown novel object family {family!r}; known: {list(NOVEL_FAMILIES)}")


class PandaGraspNovelObject(PandaGraspAnyObject):
    """Grasp and lift one of five objects outside Table 1, drawn per episode (option ``objects``)."""

    description = ("one of five objects outside Table 1 (5 cm cube, 4 x 8 cm box, 8 cm tall cylinder, ball, puck), "
                   "drawn per episode (option objects): a zero-shot test")
    families = NOVEL_FAMILIES

    @staticmethod
    def make_family(family: str) -> MujocoObject:
        return make_novel_object(family)
