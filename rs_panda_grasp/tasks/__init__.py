"""Task variants, one small file per object family; importing registers them in robosuite."""

from rs_panda_grasp.tasks.base import (
    GYM_WRAPPER_KEYS,
    PAPER_Q0,
    STATE_DIM,
    STATE_LAYOUT,
    PandaGraspEnv,
)
from rs_panda_grasp.tasks.cube import PandaGraspCube, PandaGraspSmallCube
from rs_panda_grasp.tasks.cylinder import PandaGraspCylinder
from rs_panda_grasp.tasks.mixed import OBJECT_FAMILIES, PandaGraspAnyObject
from rs_panda_grasp.tasks.moving_cube import PandaGraspMovingCube
from rs_panda_grasp.tasks.novel import NOVEL_FAMILIES, PandaGraspNovelObject
from rs_panda_grasp.tasks.obstacles import PandaGraspAnyObjectObstacles, PandaGraspObstacles
from rs_panda_grasp.tasks.primitives import PRIMITIVE_FAMILIES, PandaGraspPrimitives
from rs_panda_grasp.tasks.screwdriver import PandaGraspScrewdriver

#: The shipped tasks, by robosuite name.
TASKS = {
    cls.__name__: cls
    for cls in (
        PandaGraspCube,
        PandaGraspSmallCube,
        PandaGraspCylinder,
        PandaGraspScrewdriver,
        PandaGraspMovingCube,
        PandaGraspObstacles,
        PandaGraspAnyObject,
        PandaGraspAnyObjectObstacles,
        PandaGraspNovelObject,
        PandaGraspPrimitives,
    )
}



def registered_tasks() -> dict[str, type]:
    """Every env in robosuite's registry that is a grasp task (the shipped ones and any user subclass), by name."""
    from robosuite.environments.base import REGISTERED_ENVS

    return {k: v for k, v in REGISTERED_ENVS.items() if isinstance(v, type) and issubclass(v, PandaGraspEnv)}


__all__ = [
    "GYM_WRAPPER_KEYS",
    "NOVEL_FAMILIES",
    "OBJECT_FAMILIES",
    "PAPER_Q0",
    "PRIMITIVE_FAMILIES",
    "STATE_DIM",
    "STATE_LAYOUT",
    "TASKS",
    "registered_tasks",
    "PandaGraspAnyObject",
    "PandaGraspAnyObjectObstacles",
    "PandaGraspCube",
    "PandaGraspCylinder",
    "PandaGraspEnv",
    "PandaGraspMovingCube",
    "PandaGraspNovelObject",
    "PandaGraspObstacles",
    "PandaGraspPrimitives",
    "PandaGraspScrewdriver",
    "PandaGraspSmallCube",
]
