"""A screwdriver lying on the table (Table 1): a long, thin, unevenly weighted object grasped by its handle.

The model is MJCF (``objects/screwdriver.xml`` at the repository root, shipped inside the package as
``rs_panda_grasp/objects``), loaded through robosuite's ``MujocoXMLObject``.
"""

from __future__ import annotations

import pathlib

from robosuite.models.objects import MujocoXMLObject

from rs_panda_grasp.tasks.base import PandaGraspEnv

#: Folder of our MJCF objects: ``rs_panda_grasp/objects`` links to the repository's ``objects/`` and
#: is installed with the package (``package_data``), so both checkouts and wheels resolve it.
OBJECTS_DIR = pathlib.Path(__file__).resolve().parents[1] / "objects"


class ScrewdriverObject(MujocoXMLObject):
    """The screwdriver MJCF as a robosuite object with a free joint; its origin is the handle centre."""

    def __init__(self, name: str = "object") -> None:
        path = OBJECTS_DIR / "screwdriver.xml"
        if not path.is_file():
            raise FileNotFoundError(f"screwdriver model not found at {path}: the package's objects/ folder is missing")
        super().__init__(
            str(path),
            name=name,
            joints=[dict(type="free", damping="0.0005")],
            obj_type="all",
            duplicate_collision_geoms=True,
        )


class PandaGraspScrewdriver(PandaGraspEnv):
    """Grasp a screwdriver by its handle and lift it; the handle lies across the fingers' closing line.

    The fingers close along world y, so the screwdriver lies along +x (shaft pointing away from the
    robot) with the handle centre at the nominal spot.
    """

    description = "screwdriver (red handle, steel shaft, ~117 g) lying on the table, grasped by the handle (Table 1)"

    def _make_object(self) -> ScrewdriverObject:
        return ScrewdriverObject("object")
