"""Compatibility: the curriculum config moved to :mod:`rs_panda_grasp.training.config`."""

from rs_panda_grasp.training.config import *  # noqa: F401,F403
from rs_panda_grasp.training.config import _teacher_problem  # noqa: F401
from rs_panda_grasp.training.sections import squash_mode  # noqa: F401
