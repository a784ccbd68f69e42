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


@pytest.fixture
def object_support_force():
    """The normal force, newtons, of every contact between an object body and anything else (at rest on the
    table: the object's weight, from MuJoCo's contact solver)."""
    import mujoco

    from rs_panda_grasp.tasks.dynamics import object_bodies

    def force_on(env) -> float:
        m, d = env._mj_model, env._mj_data
        bodies = set(object_bodies(env).tolist())
        force = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if (m.geom_bodyid[c.geom1] in bodies) != (m.geom_bodyid[c.geom2] in bodies):
                mujoco.mj_contactForce(m, d, i, force)
                total += force[0]
        return total

    return force_on


def zero_action() -> np.ndarray:
    return np.zeros(8)


@pytest.fixture(scope="session")
def recorded_states() -> np.ndarray:
    """1,000 states from real episodes of the cube task under random actions (randomised starts):
    the inputs on which an exported policy must act as its checkpoint."""
    from rs_panda_grasp.gym_env import GraspGymEnv

    env = GraspGymEnv(object_xy_range=[0.05, 0.05], joint_noise=0.02, horizon=200)
    rng = np.random.default_rng(3)
    states, seed = [], 0
    obs, _ = env.reset(seed=seed)
    while len(states) < 1000:
        states.append(obs)
        obs, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 8))
        if terminated or truncated:
            seed += 1
            obs, _ = env.reset(seed=seed)
    env.close()
    return np.array(states)
