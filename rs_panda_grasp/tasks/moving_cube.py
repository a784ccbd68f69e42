"""The paper's moving cube (Table 3): the nominal cube carried past the robot by a physical conveyor.

The conveyor is a belt slab on a slide joint along world y, driven by a MuJoCo velocity actuator
(force = kv (v_set - v), bounded): the cube rides on it by friction alone, so it is grasped and
lifted off the belt like any object, and the belt keeps running underneath. The belt floats 1 mm
above the table (the slide joint holds it), so belt and table never rub. At reset the belt and the
cube start at the set speed, so the conveyor is already running when the episode begins.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from robosuite.models.objects import BoxObject

from rs_panda_grasp.tasks.cube import PandaGraspCube

#: Belt slab half-sizes (m): 16 cm wide (x), 50 cm long (y, along the motion), 1 cm thick.
BELT_HALF_SIZE = (0.08, 0.25, 0.005)
BELT_TABLE_GAP = 0.001
#: The drive's reflected inertia (motor, gearbox, rollers) as slide-joint armature, kg. It makes
#: the belt as stiff as a geared drive against what the hand does to the cube, and lets the
#: velocity loop be stiff under MuJoCo's explicit Euler actuator update (kv dt / M = 0.46).
BELT_DRIVE_INERTIA = 20.0
#: Velocity-actuator gain (N s/m) and force bound (N): a 4 ms time constant; pressing the cube
#: into the belt with 50 N at friction 1 slows it by 1 cm/s.
BELT_KV = 5000.0
BELT_FORCE_LIMIT = 300.0
#: Speeds beyond this would carry the cube out of reach within one 2.4 s episode.
MAX_CONVEYOR_SPEED = 0.5


class PandaGraspMovingCube(PandaGraspCube):
    """Grasp and lift the nominal cube while a conveyor carries it along world y.

    Option ``conveyor_speed``: belt speed in m/s along +y (the robot's left); negative runs it the
    other way. Default 0.1, the paper's 100 mm/s.
    """

    description = "nominal cube carried at 100 mm/s (option conveyor_speed) by a friction-driven conveyor belt (Table 3)"

    @classmethod
    def _extra_option_names(cls) -> tuple[str, ...]:
        return ("conveyor_speed",)

    def _configure_extra(self, conveyor_speed: float = 0.1) -> None:
        if isinstance(conveyor_speed, bool) or not isinstance(conveyor_speed, (int, float)):
            raise ValueError(f"conveyor_speed must be a number of m/s, got {conveyor_speed!r}")
        if not (math.isfinite(conveyor_speed) and abs(conveyor_speed) <= MAX_CONVEYOR_SPEED):
            raise ValueError(f"conveyor_speed must be within +-{MAX_CONVEYOR_SPEED} m/s, got {conveyor_speed!r}")
        self.conveyor_speed = float(conveyor_speed)

    def _make_scene_objects(self) -> list[BoxObject]:
        self.belt = BoxObject(
            name="conveyor",
            size=list(BELT_HALF_SIZE),
            rgba=[0.15, 0.15, 0.17, 1.0],
            density=2000.0,  # rubber-and-fabric belt: 1.6 kg
            friction=[1.0, 0.005, 0.0001],
            joints=[
                dict(type="slide", axis="0 1 0", damping="0", limited="false", armature=str(BELT_DRIVE_INERTIA))
            ],
        )
        return [self.belt]

    def _load_model(self) -> None:
        super()._load_model()
        self.model.actuator.append(
            ET.Element(
                "velocity",
                attrib=dict(
                    name="conveyor_drive",
                    joint=self.belt.joints[0],
                    kv=str(BELT_KV),
                    ctrllimited="true",
                    ctrlrange=f"{-MAX_CONVEYOR_SPEED} {MAX_CONVEYOR_SPEED}",
                    forcelimited="true",
                    forcerange=f"{-BELT_FORCE_LIMIT} {BELT_FORCE_LIMIT}",
                ),
            )
        )

    def _setup_references(self) -> None:
        super()._setup_references()
        model = self.sim.model
        self._belt_body = model.body_name2id(self.belt.root_body)
        self._belt_qpos = model.get_joint_qpos_addr(self.belt.joints[0])
        self._belt_qvel = model.get_joint_qvel_addr(self.belt.joints[0])
        self._belt_act = model.actuator_name2id("conveyor_drive")

    def _object_support_z(self) -> float:
        return self.table_top_z + BELT_TABLE_GAP + 2 * BELT_HALF_SIZE[2]

    def _reset_scene(self) -> None:
        d = self._mj_data
        x, y = self.object_start_xy
        self._mj_model.body_pos[self._belt_body] = [x, y, self.table_top_z + BELT_TABLE_GAP + BELT_HALF_SIZE[2]]
        d.qpos[self._belt_qpos] = 0.0
        d.qvel[self._belt_qvel] = self.conveyor_speed
        d.ctrl[self._belt_act] = self.conveyor_speed
        d.qvel[self._object_qvel + 1] = self.conveyor_speed

    def belt_velocity(self) -> float:
        """The belt's current speed along y (m/s)."""
        return float(self._mj_data.qvel[self._belt_qvel])
