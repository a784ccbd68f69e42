"""A short upright cylinder (Table 1): a round object the size of the nominal cube's footprint."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from robosuite.models.objects import CylinderObject

from rs_panda_grasp.tasks.base import PandaGraspEnv

#: The cylinder's contact solref: MuJoCo's default (time constant 0.02 s, damping ratio 1), which every
#: other object here has. robosuite's CylinderObject overrides it to (0.01, 0.5); with this model's
#: elliptic cones and impratio 20 the table contact then gave way when a fingertip pressed the cylinder's
#: side (18 mm into the table at zero normal force) and the cylinder tipped out of the closing grasp. The
#: teacher lifted the cylinder at its nominal spot 92/100 that way, 100/100 with this (docs/measurements.md).
CONTACT_SOLREF = (0.02, 1.0)


#: The Table 1 cylinder's colour.
CYLINDER_RGBA = (0.2, 0.45, 0.85, 1.0)


def make_cylinder(name: str, radius: float, height: float, rgba: tuple[float, ...] = CYLINDER_RGBA) -> CylinderObject:
    """An upright cylinder object (its own task and the any-object scene build the same one)."""
    return CylinderObject(
        name=name, size=[radius, height / 2], rgba=list(rgba), density=1000.0, solref=list(CONTACT_SOLREF)
    )


class PandaGraspCylinder(PandaGraspEnv):
    """Grasp and lift an upright cylinder, radius 3 cm and height 3 cm, standing at the nominal spot."""

    description = "upright cylinder, radius 3 cm, height 3 cm, at the nominal spot (Table 1)"
    radius = 0.03
    height = 0.03

    def _make_object(self) -> CylinderObject:
        return make_cylinder("object", self.radius, self.height)

    def _load_model(self) -> None:
        super()._load_model()
        # A cylinder standing on the table box meets it through MuJoCo's general convex collider,
        # which gives one contact point: the cylinder rocks on it (1e-3 rad, sliding 1 cm/s at rest).
        # Multi-point convex collision gives a stable contact patch of four points.
        ET.SubElement(self.model.create_default_element("option"), "flag", attrib={"multiccd": "enable"})
