"""Cubes: the paper's nominal 6 cm cube and its 4 cm small cube (Table 1)."""

from __future__ import annotations

from robosuite.models.objects import BoxObject

from rs_panda_grasp.tasks.base import PandaGraspEnv


class PandaGraspCube(PandaGraspEnv):
    """Grasp and lift the nominal 6 cm cube at a fixed spot in front of the robot."""

    description = "nominal 6 cm cube at a fixed spot (the paper's base task)"
    cube_size = 0.06

    def _make_object(self) -> BoxObject:
        half = self.cube_size / 2
        return BoxObject(name="object", size=[half, half, half], rgba=[0.85, 0.2, 0.2, 1.0], density=1000.0)


class PandaGraspSmallCube(PandaGraspCube):
    """The 4 cm cube of the paper's Table 1: same spot, two thirds the width of the nominal cube."""

    description = "small 4 cm cube at the nominal spot (Table 1)"
    cube_size = 0.04
