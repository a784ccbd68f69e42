import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import robosuite  # noqa: E402

import rs_panda_grasp  # noqa: E402,F401


@pytest.fixture
def make_env():
    """Factory for robosuite task envs, closed at teardown."""
    made = []

    def factory(name: str = "PandaGraspCube", **options):
        env = robosuite.make(name, robots="Panda", **options)
        env.reset()
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()


@pytest.fixture
def cube_env(make_env):
    return make_env("PandaGraspCube")


def zero_action() -> np.ndarray:
    return np.zeros(8)
