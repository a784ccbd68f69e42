"""Task variants, one small file per object family; importing registers them in robosuite."""

from rs_panda_grasp.tasks.base import GYM_WRAPPER_KEYS, PAPER_Q0, STATE_DIM, STATE_LAYOUT, PandaGraspEnv
from rs_panda_grasp.tasks.cube import PandaGraspCube

#: Every registered task, by robosuite name.
TASKS = {cls.__name__: cls for cls in (PandaGraspCube,)}

__all__ = ["GYM_WRAPPER_KEYS", "PAPER_Q0", "STATE_DIM", "STATE_LAYOUT", "TASKS", "PandaGraspCube", "PandaGraspEnv"]
