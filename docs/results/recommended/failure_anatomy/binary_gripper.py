"""A trained base with its gripper command binarised at 0 (+1 closes fully, -1 opens fully), at evaluation only.

    python docs/results/recommended/failure_anatomy/binary_gripper.py STAGE_DIR FIRST_SEED EPISODES

6 cm cube on R (object_xy_range [0.08, 0.08], 2% joint noise), from q0, episode i seeded FIRST_SEED + i as evaluate
seeds them; prints each episode's outcome and the count.
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode


def main(stage_dir: str, first_seed: int, episodes: int) -> None:
    env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    policy = policies.load(stage_dir)

    class Binary:
        def reset(self, e):
            policy.reset(e)

        def __call__(self, obs):
            action = np.array(policy(obs), dtype=float)
            action[7] = 1.0 if action[7] > 0.0 else -1.0
            return action

    lifts = 0
    for seed in range(first_seed, first_seed + episodes):
        success = run_episode(env, Binary(), seed).success
        lifts += success
        print(seed, success, flush=True)
    print(f"successes {lifts} / {episodes}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
