"""The paper's obstacle scene (section 5.2.3): the object between two fixed upright cylinders.

The authors' layout puts the cube at (0, -0.1) and the cylinders at y = +0.03 and y = -0.23: each
13 cm from the cube along y, the line along which the Panda's fingers close. Their inner faces are
then 11 cm from the cube's centre, against the hand housing's half-width of 10.5 cm (measured from
the compiled collision mesh): 5 mm of clearance each side when the hand comes straight down, so the
layout is kept as is. The cylinders follow the object's episode position (offset and random
placement alike), so the gap stays the same in every episode.

:class:`PandaGraspObstacles` is the paper's scene (the 6 cm cube). :class:`PandaGraspAnyObjectObstacles`
puts the same two cylinders around whichever Table 1 object is drawn, present in a share of the
episodes (option ``obstacle_probability``) and parked off the table in the rest: a fine-tuning stage
trained on it learns to avoid them without forgetting the open table (issue 8: trained on the paper's
scene alone, the obstacle stage lifted 73% / 59% on R). Every object fits the gap: the screwdriver
lies along x, across the line of the cylinders, and the 3 cm cylinder is narrower than the cube.
"""

from __future__ import annotations

import math

import numpy as np
from robosuite.models.objects import CylinderObject, MujocoObject

from rs_panda_grasp.tasks.cube import PandaGraspCube
from rs_panda_grasp.tasks.mixed import PandaGraspAnyObject

#: Where absent obstacles wait: on the floor 1.5 m behind the robot's side of the table, out of any reach.
_PARK_XY = (-1.5, 0.0)
#: The authors' cube-to-cylinder distance along y (m), section 5.2.3.
PAPER_OBSTACLE_GAP = 0.13
#: The widest Table 1 object's half-width along y (m): the 6 cm cube (the cylinder is 3 cm, the screwdriver 1.75 cm).
_WIDEST_HALF_WIDTH = PandaGraspCube.cube_size / 2


class ObstacleScene:
    """Two fixed upright cylinders (r 2 cm, h 8 cm) either side of the object along y: a mixin for a grasp task.

    Options ``obstacle_gap`` (centre-to-centre distance along y from the object to each cylinder, m;
    default 0.13, the authors' layout) and ``obstacle_probability`` (the chance that an episode has
    them; default 1; otherwise they are parked off the table and the episode is the task without them).
    """

    obstacle_radius = 0.02
    obstacle_height = 0.08

    @classmethod
    def _extra_option_names(cls) -> tuple[str, ...]:
        return (*super()._extra_option_names(), "obstacle_gap", "obstacle_probability")  # type: ignore[misc]

    def _configure_extra(self, obstacle_gap: float = PAPER_OBSTACLE_GAP, obstacle_probability: float = 1.0, **options) -> None:
        super()._configure_extra(**options)  # type: ignore[misc]
        if isinstance(obstacle_gap, bool) or not (isinstance(obstacle_gap, (int, float)) and math.isfinite(obstacle_gap)):
            raise ValueError(f"obstacle_gap must be a number of metres, got {obstacle_gap!r}")
        if obstacle_gap <= _WIDEST_HALF_WIDTH + self.obstacle_radius:
            raise ValueError(
                f"obstacle_gap must exceed {_WIDEST_HALF_WIDTH + self.obstacle_radius} m (cube half-size + cylinder radius), "
                f"got {obstacle_gap!r}"
            )
        if isinstance(obstacle_probability, bool) or not isinstance(obstacle_probability, (int, float)) or not 0.0 <= obstacle_probability <= 1.0:
            raise ValueError(f"obstacle_probability must be a number in [0, 1], got {obstacle_probability!r}")
        self.obstacle_gap = float(obstacle_gap)
        self.obstacle_probability = float(obstacle_probability)
        self.obstacles_present = True

    def _make_scene_objects(self) -> list[MujocoObject]:
        self.obstacles = [
            CylinderObject(
                name=f"obstacle_{side}",
                size=[self.obstacle_radius, self.obstacle_height / 2],
                rgba=[0.3, 0.3, 0.3, 1.0],
                joints=None,  # fixed to the world: a touch is penalised, never a knock-over
            )
            for side in ("left", "right")
        ]
        return [*super()._make_scene_objects(), *self.obstacles]  # type: ignore[misc]

    def _obstacle_geom_names(self) -> list[str]:
        return [g for obstacle in self.obstacles for g in obstacle.contact_geoms]

    def _setup_references(self) -> None:
        super()._setup_references()  # type: ignore[misc]
        self._obstacle_bodies = [self.sim.model.body_name2id(o.root_body) for o in self.obstacles]

    def obstacle_positions(self) -> np.ndarray:
        """Centres (2, 3) of the left (+y) and right (-y) cylinders for this episode's object spot."""
        x, y = self.object_start_xy
        z = self.table_top_z + self.obstacle_height / 2
        return np.array([[x, y + self.obstacle_gap, z], [x, y - self.obstacle_gap, z]])

    def _reset_scene(self) -> None:
        super()._reset_scene()  # type: ignore[misc]
        # The coin is drawn only when it can come up either way, so a scene that always has its
        # obstacles (the paper's) draws exactly what it drew before the option existed.
        p = self.obstacle_probability
        self.obstacles_present = p >= 1.0 or (p > 0.0 and self.rng.uniform() < p)
        if self.obstacles_present:
            positions = self.obstacle_positions()
        else:
            z = self.obstacle_height / 2  # standing on the floor, 0.3 m apart
            positions = np.array([[_PARK_XY[0], _PARK_XY[1] + 0.15, z], [_PARK_XY[0], _PARK_XY[1] - 0.15, z]])
        # Fixed bodies are placed by their model position, which MuJoCo reads at every kinematics pass.
        self._mj_model.body_pos[self._obstacle_bodies] = positions


class PandaGraspObstacles(ObstacleScene, PandaGraspCube):
    """Grasp and lift the nominal cube without touching the cylinders on either side of it (the paper's scene)."""

    description = "nominal cube between two fixed cylinders (r 2 cm, h 8 cm) leaving just room for the hand (sec. 5.2.3)"


class PandaGraspAnyObjectObstacles(ObstacleScene, PandaGraspAnyObject):
    """One of the Table 1 objects, drawn per episode, between the two cylinders (in ``obstacle_probability`` of the episodes)."""

    description = (
        "one of the four Table 1 objects between the two cylinders of sec. 5.2.3 "
        "(options objects, obstacle_probability: the share of episodes with them)"
    )
