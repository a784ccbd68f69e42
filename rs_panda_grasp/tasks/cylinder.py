"""A short upright cylinder (Table 1): a round object the size of the nominal cube's footprint."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from robosuite.models.objects import CylinderObject

from rs_panda_grasp.tasks.base import PandaGraspEnv


class PandaGraspCylinder(PandaGraspEnv):
    """Grasp and lift an upright cylinder, radius 3 cm and height 3 cm, standing at the nominal spot."""

    description = "upright cylinder, radius 3 cm, height 3 cm, at the nominal spot (Table 1)"
    radius = 0.03
    height = 0.03

    def _make_object(self) -> CylinderObject:
        return CylinderObject(
            name="object", size=[self.radius, self.height / 2], rgba=[0.2, 0.45, 0.85, 1.0], density=1000.0
        )

    def _load_model(self) -> None:
        super()._load_model()
        # A cylinder standing on the table box meets it through MuJoCo's general convex collider,
        # which gives one contact point: the cylinder rocks on it (1e-3 rad, sliding 1 cm/s at rest).
        # Multi-point convex collision gives a stable contact patch of four points.
        ET.SubElement(self.model.create_default_element("option"), "flag", attrib={"multiccd": "enable"})
