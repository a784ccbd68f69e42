"""Every Table 1 object in one scene, one of them drawn per episode: training for a policy that generalises.

All four objects (6 cm cube, 4 cm cube, cylinder, screwdriver) are in the MuJoCo model from the
start; each reset draws the family to grasp from ``self.rng`` and parks the others on the floor
well away from the robot, so switching objects never re-parses the XML (a hard reset costs
~0.15 s, docs/facts.md). The grasped object's ids (body, free joint, geoms) are re-pointed at reset;
everything else (state, reward, success, scripted grasp) reads them and is unchanged. The parked
objects are not in the state, so the policy sees exactly what it sees on the single-object tasks.

Parked objects are out of the physics too: their geoms stop colliding (``geom_contype`` and
``geom_conaffinity`` 0) and gravity compensation holds them still in the air where they were put,
so they add no contacts. Resting on the floor they added ~10 contacts a step to the constraint
solver, and the gym step of this scene ran at ~81% of the cube's; the constraint blocks are
decoupled, so the robot and the grasped object follow the same trajectory as before to ~1e-15
(``tests/test_recorded_trajectories.py`` checks them against the recording made with them on the floor).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from robosuite.models.objects import BoxObject, MujocoObject

from rs_panda_grasp.tasks.base import PandaGraspEnv
from rs_panda_grasp.tasks.cube import PandaGraspCube, PandaGraspSmallCube
from rs_panda_grasp.tasks.cylinder import PandaGraspCylinder, make_cylinder
from rs_panda_grasp.tasks.screwdriver import ScrewdriverObject

#: The object families, in the order of the paper's Table 1.
OBJECT_FAMILIES: tuple[str, ...] = ("cube", "small_cube", "cylinder", "screwdriver")

#: Where unused objects wait: on the floor, 1.5 m beside the table, 0.3 m apart (out of any reach).
_PARK_X = 1.5
_PARK_Y0 = -0.45
_PARK_DY = 0.3


def _make_family(family: str) -> MujocoObject:
    """The object of one family, named after it (same size, mass and colour as its own task)."""
    if family in ("cube", "small_cube"):
        half = (PandaGraspCube.cube_size if family == "cube" else PandaGraspSmallCube.cube_size) / 2
        return BoxObject(name=family, size=[half, half, half], rgba=[0.85, 0.2, 0.2, 1.0], density=1000.0)
    if family == "cylinder":
        return make_cylinder(family, PandaGraspCylinder.radius, PandaGraspCylinder.height)
    return ScrewdriverObject(family)


class PandaGraspAnyObject(PandaGraspEnv):
    """Grasp and lift one of the Table 1 objects, drawn uniformly per episode.

    Option ``objects``: the families to draw from (default all of ``OBJECT_FAMILIES``); a single
    family gives that object in this scene (useful to evaluate per object on one model). The draw is
    uniform over the list, so a family listed twice is drawn twice as often (a training mix's weights).
    """

    description = "one of the four Table 1 objects, drawn per episode (option objects); the others parked off the table"
    #: Every family the scene's model holds (option ``objects`` draws among a subset of them).
    families: tuple[str, ...] = OBJECT_FAMILIES

    @classmethod
    def _extra_option_names(cls) -> tuple[str, ...]:
        return ("objects",)

    @staticmethod
    def make_family(family: str) -> MujocoObject:
        """The object of one of :attr:`families`, named after it."""
        return _make_family(family)

    def _configure_extra(self, objects: Sequence[str] | None = None) -> None:
        known = list(self.families)
        objects = self.families if objects is None else objects
        if isinstance(objects, str) or not isinstance(objects, Sequence) or not objects:
            raise ValueError(f"objects must be a non-empty list of object families {known}, got {objects!r}")
        unknown = [o for o in objects if o not in self.families]
        if unknown:
            raise ValueError(f"objects: unknown famil{'y' if len(unknown) == 1 else 'ies'} {unknown}; known: {known}")
        self.object_families = tuple(objects)
        self.active_family = self.object_families[0]

    def _make_object(self) -> MujocoObject:
        self.candidates = {family: self.make_family(family) for family in self.families}
        return self.candidates[self.active_family]

    def _make_scene_objects(self) -> list[MujocoObject]:
        return [obj for family, obj in self.candidates.items() if obj is not self.object]

    def _load_model(self) -> None:
        super()._load_model()
        # The cylinder's contact patch (see tasks/cylinder.py) needs multi-point convex collision.
        ET.SubElement(self.model.create_default_element("option"), "flag", attrib={"multiccd": "enable"})
        # MuJoCo computes gravity compensation only if some body has it when the model compiles
        # (``ngravcomp``); each reset then sets it per body: 1 parked, 0 for the grasped object.
        for obj in self.candidates.values():
            obj.get_obj().set("gravcomp", "1")

    def _setup_references(self) -> None:
        super()._setup_references()
        m = self.sim.model._model
        if getattr(self, "_collision_model", None) is not m:  # a new model (first or hard reset): its flags as compiled
            self._collision_model = m
            self._geom_contype = m.geom_contype.copy()
            self._geom_conaffinity = m.geom_conaffinity.copy()
        self._family_bodies = {family: self.sim.model.body_name2id(obj.root_body) for family, obj in self.candidates.items()}
        self._family_ids = {
            family: (
                self.sim.model.get_joint_qpos_addr(obj.joints[0])[0],
                self.sim.model.get_joint_qvel_addr(obj.joints[0])[0],
            )
            for family, obj in self.candidates.items()
        }

    def _reset_internal(self) -> None:
        # robosuite's _reset_internal re-runs _setup_references, which re-points the task's object
        # ids (body, joint, geom mask) at ``self.object``: switching it here is all it takes.
        family = self.object_families[int(self.rng.integers(len(self.object_families)))]
        self.active_family = family
        self.object = self.candidates[family]
        super()._reset_internal()
        d = self.sim.data
        for i, (other, obj) in enumerate(self.candidates.items()):
            if other == family:
                continue
            qpos, qvel = self._family_ids[other]
            z = -float(obj.bottom_offset[2])
            d.qpos[qpos : qpos + 7] = [_PARK_X, _PARK_Y0 + i * _PARK_DY, z, 1.0, 0.0, 0.0, 0.0]
            d.qvel[qvel : qvel + 6] = 0.0
        self._take_out_of_physics(family)

    def _take_out_of_physics(self, active: str) -> None:
        """The grasped object collides and falls as compiled; the parked ones neither collide nor fall."""
        m = self.sim.model._model
        for family, body in self._family_bodies.items():
            geoms = m.geom_bodyid == body
            parked = family != active
            m.geom_contype[geoms] = 0 if parked else self._geom_contype[geoms]
            m.geom_conaffinity[geoms] = 0 if parked else self._geom_conaffinity[geoms]
            m.body_gravcomp[body] = 1.0 if parked else 0.0
