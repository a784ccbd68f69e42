"""rs_panda_grasp: robosuite tasks in which a Panda learns to grasp and lift objects.

Importing the package registers our composite controller, every task in robosuite's
env registry (``robosuite.make("PandaGraspCube", robots="Panda")``) and the matching
gymnasium ids (``gymnasium.make("rs_panda_grasp/PandaGraspCube-v0")``), for the shipped tasks and
those of the modules named by entry points or ``$RS_PANDA_GRASP_TASKS`` (``plugins.py``).
"""

from rs_panda_grasp.console import quiet_robosuite
from rs_panda_grasp.rendering import choose_gl_backend

quiet_robosuite()  # before robosuite is imported: its start-up notes are filtered (see console.py)
choose_gl_backend()  # before robosuite/MuJoCo are imported

from rs_panda_grasp import controllers  # noqa: E402,F401  (registers PAPER_JOINT_VELOCITY)
from rs_panda_grasp.tasks import TASKS  # noqa: E402,F401  (registers the robosuite envs)
from rs_panda_grasp.gym_env import GraspGymEnv, register_gymnasium_envs  # noqa: E402
from rs_panda_grasp.plugins import load_task_plugins  # noqa: E402

__version__ = "0.1.0"
__all__ = ["GraspGymEnv", "TASKS", "register_gymnasium_envs"]

load_task_plugins()  # tasks of other packages ($RS_PANDA_GRASP_TASKS, entry points): see plugins.py
register_gymnasium_envs()
