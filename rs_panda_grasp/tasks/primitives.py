"""The Table 1 objects and three primitive shapes of other proportions, one drawn per episode: a wider training set.

The robust base trains on the four Table 1 objects and lifts them on R, yet lifts objects it never
met less well (README, "Objects the policy never met": the novel 8 cm tall cylinder 15-18 of 37, the
held-out screwdriver 63-75%). Robot-learning practice widens the training set with shapes of other
proportions. This scene holds the four Table 1 objects and three primitives, each along one axis
the Table 1 set does not span (sizes in the constants below):

- a tall box, 7 cm high: taller than any Table 1 object (the 6 cm cube is the tallest);
- a thin cylinder, 3 cm across: narrower than any (the 4 cm cube is the narrowest);
- a bar, 9 cm long and 2.5 cm high, lying along x: elongated and low.

They are drawn and parked exactly as in ``PandaGraspAnyObject`` (no model rebuild at reset), with
the training objects' density. None is one of ``PandaGraspNovelObject``'s five test objects: the
test's tall cylinder is 8 cm high and round, its box 8 x 4 x 5 cm, and the ball, the puck and the
5 cm cube have no counterpart here. So the novel objects stay a zero-shot test, one a policy trained
here meets with more kinds of shape behind it.
"""

from __future__ import annotations

from robosuite.models.objects import BoxObject, MujocoObject

from rs_panda_grasp.tasks.cylinder import make_cylinder
from rs_panda_grasp.tasks.mixed import OBJECT_FAMILIES, PandaGraspAnyObject

#: The primitives, named for their shape.
PRIMITIVE_FAMILIES: tuple[str, ...] = ("tall_box", "thin_cylinder", "bar")
#: Half-sizes (m): the tall box 3.5 x 3.5 cm across, 7 cm high.
TALL_BOX_HALF = (0.0175, 0.0175, 0.035)
#: The thin cylinder: radius 1.5 cm, 5 cm high.
THIN_CYLINDER = (0.015, 0.05)
#: The bar: 9 cm along x (the fingers close along y), 3 cm across the fingers, 2.5 cm high.
BAR_HALF = (0.045, 0.015, 0.0125)
#: Orange, so that a video tells them from the red cubes, the blue cylinder and the green novel objects.
PRIMITIVE_RGBA = (0.95, 0.55, 0.1, 1.0)
DENSITY = 1000.0


def make_primitive(family: str) -> MujocoObject:
    """The object of one primitive family, named after it."""
    if family in ("tall_box", "bar"):
        half = TALL_BOX_HALF if family == "tall_box" else BAR_HALF
        return BoxObject(name=family, size=list(half), rgba=list(PRIMITIVE_RGBA), density=DENSITY)
    if family == "thin_cylinder":
        return make_cylinder(family, *THIN_CYLINDER, PRIMITIVE_RGBA)
    raise ValueError(f"unknown primitive family {family!r}; known: {list(PRIMITIVE_FAMILIES)}")


class PandaGraspPrimitives(PandaGraspAnyObject):
    """Grasp and lift a Table 1 object or a primitive shape, drawn per episode (option ``objects``)."""

    description = ("one of the four Table 1 objects or three primitives (7 cm tall box, 3 cm thin cylinder, "
                   "9 cm bar), drawn per episode (option objects): a wider training set")
    families = OBJECT_FAMILIES + PRIMITIVE_FAMILIES

    @staticmethod
    def make_family(family: str) -> MujocoObject:
        if family in PRIMITIVE_FAMILIES:
            return make_primitive(family)
        return PandaGraspAnyObject.make_family(family)
