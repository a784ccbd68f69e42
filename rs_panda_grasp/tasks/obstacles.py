"""The paper's obstacle scene (section 5.2.3): the nominal cube between two fixed upright cylinders.

The authors' layout puts the cube at (0, -0.1) and the cylinders at y = +0.03 and y = -0.23: each
13 cm from the cube along y, the line along which the Panda's fingers close. Their inner faces are
then 11 cm from the cube's centre, against the hand housing's half-width of 10.5 cm (measured from
the compiled collision mesh): 5 mm of clearance each side when the hand comes straight down, so the
layout is kept as is. The cylinders follow the cube's episode position (offset and random
placement alike), so the gap stays the same in every episode.
"""

from __future__ import annotations

import math

import numpy as np
from robosuite.models.objects import CylinderObject

from rs_panda_grasp.tasks.cube import PandaGraspCube


class PandaGraspObstacles(PandaGraspCube):
    """Grasp and lift the nominal cube without touching the cylinders on either side of it.

    Option ``obstacle_gap``: centre-to-centre distance (m) along y from the cube to each cylinder
    (default 0.13, the authors' layout).
    """

    description = "nominal cube between two fixed cylinders (r 2 cm, h 8 cm) leaving just room for the hand (sec. 5.2.3)"
    obstacle_radius = 0.02
    obstacle_height = 0.08

    @classmethod
    def _extra_option_names(cls) -> tuple[str, ...]:
        return ("obstacle_gap",)

    def _configure_extra(self, obstacle_gap: float = 0.13) -> None:
        half_cube = self.cube_size / 2
        if not (isinstance(obstacle_gap, (int, float)) and math.isfinite(obstacle_gap)):
            raise ValueError(f"obstacle_gap must be a number of metres, got {obstacle_gap!r}")
        if obstacle_gap <= half_cube + self.obstacle_radius:
            raise ValueError(
                f"obstacle_gap must exceed {half_cube + self.obstacle_radius} m (cube half-size + cylinder radius), "
                f"got {obstacle_gap!r}"
            )
        self.obstacle_gap = float(obstacle_gap)

    def _make_scene_objects(self) -> list[CylinderObject]:
        self.obstacles = [
            CylinderObject(
                name=f"obstacle_{side}",
                size=[self.obstacle_radius, self.obstacle_height / 2],
                rgba=[0.3, 0.3, 0.3, 1.0],
                joints=None,  # fixed to the world: a touch is penalised, never a knock-over
            )
            for side in ("left", "right")
        ]
        return self.obstacles

    def _obstacle_geom_names(self) -> list[str]:
        return [g for obstacle in self.obstacles for g in obstacle.contact_geoms]

    def _setup_references(self) -> None:
        super()._setup_references()
        self._obstacle_bodies = [self.sim.model.body_name2id(o.root_body) for o in self.obstacles]

    def obstacle_positions(self) -> np.ndarray:
        """Centres (2, 3) of the left (+y) and right (-y) cylinders for this episode's cube spot."""
        x, y = self.object_start_xy
        z = self.table_top_z + self.obstacle_height / 2
        return np.array([[x, y + self.obstacle_gap, z], [x, y - self.obstacle_gap, z]])

    def _reset_scene(self) -> None:
        # Fixed bodies are placed by their model position, which MuJoCo reads at every kinematics pass.
        self._mj_model.body_pos[self._obstacle_bodies] = self.obstacle_positions()
