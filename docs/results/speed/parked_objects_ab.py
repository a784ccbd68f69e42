"""Gym step of PandaGraspAnyObject with its parked objects out of the physics (as shipped) against the
same scene with them resting on the floor (as before, restored by replacing ``_take_out_of_physics``),
beside the cube, in one process: 5 interleaved rounds of 6,000 random-action steps (resets every 600).

    OMP_NUM_THREADS=1 .venv/bin/python docs/results/speed/parked_objects_ab.py
"""
import time

import numpy as np

from rs_panda_grasp.train import make_env

ROUNDS, STEPS, HORIZON = 5, 6000, 600
actions = np.random.default_rng(0).uniform(-1, 1, size=(1024, 8)).astype(np.float32)
envs = {"cube": make_env("PandaGraspCube", {}), "any, parked on the floor": make_env("PandaGraspAnyObject", {}),
        "any, parked out of the physics": make_env("PandaGraspAnyObject", {})}
floor = envs["any, parked on the floor"].unwrapped.env


def on_the_floor(active: str) -> None:
    """Every geom collides as compiled and nothing is gravity-compensated: the scene as it was."""
    m = floor.sim.model._model
    m.geom_contype[:] = floor._geom_contype
    m.geom_conaffinity[:] = floor._geom_conaffinity
    m.body_gravcomp[list(floor._family_bodies.values())] = 0.0


floor._take_out_of_physics = on_the_floor
for env in envs.values():
    env.reset(seed=0)
rates = {name: [] for name in envs}
for _ in range(ROUNDS):
    for name, env in envs.items():
        t0 = time.perf_counter()
        for i in range(STEPS):
            env.step(actions[i % 1024])
            if (i + 1) % HORIZON == 0:
                env.reset()
        rates[name].append(STEPS / (time.perf_counter() - t0))
cube = max(rates["cube"])
for name, r in rates.items():
    print(f"{name:<32} best {max(r):6,.0f}  median {np.median(r):6,.0f} steps/s   best {max(r) / cube:4.0%} of the cube's best")
print("contacts at the last step:", {name: env.unwrapped.env._mj_data.ncon for name, env in envs.items()})
