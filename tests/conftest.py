import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import robosuite  # noqa: E402

import rs_panda_grasp  # noqa: E402,F401


@pytest.fixture(scope="session")
def _offscreen_problem():
    from rs_panda_grasp.rendering import offscreen_problem

    return offscreen_problem()


@pytest.fixture
def offscreen_gl(_offscreen_problem):
    """For tests that render: without an offscreen GL context they fail with the render hint
    (what to install), rather than skip; tests that need no GL do not take this fixture."""
    if _offscreen_problem is not None:
        pytest.fail(_offscreen_problem, pytrace=False)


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
