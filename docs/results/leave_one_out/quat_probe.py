"""Probe: does the held-out screwdriver's tilt, as the state shows it, stop the lift? Each episode twice from the same
seeded start on R: as evaluated, and with the state's object quaternion held at its value at reset (the object at
rest on the table, as every training object's is). Per episode: lifted or not, and the object's largest tilt
(degrees between its z axis and the world's) before the lift or over the episode.

    python docs/results/leave_one_out/quat_probe.py POLICY ENV FIRST_SEED N     (R: +-8 cm, 2% joint noise)
"""
import sys

import numpy as np

import rs_panda_grasp  # noqa: F401
from rs_panda_grasp import rollout
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import load
from rs_panda_grasp.tasks.state import STATE_LAYOUT
from rs_panda_grasp.threads import single_blas_thread

QUAT = STATE_LAYOUT["object_quat"]


class HeldQuaternion:
    """The policy, fed the object quaternion it saw at reset instead of the current one."""

    def __init__(self, policy):
        self.policy, self.held = policy, None

    def reset(self, env):
        self.held = None
        self.policy.reset(env)

    def __call__(self, obs):
        if self.held is None:
            self.held = obs[QUAT].copy()
        obs = obs.copy()
        obs[QUAT] = self.held
        return self.policy(obs)


policy_path, env_name, first, n = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
policy = load(policy_path)
env = make_task(env_name, {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
totals = {"as evaluated": 0, "quaternion held": 0}
print("seed    lifted  tilt_max_deg   lifted_held  tilt_max_deg_held")
for seed in range(first, first + n):
    row = []
    for name, p in (("as evaluated", policy), ("quaternion held", HeldQuaternion(policy))):
        tilt = []
        def on_step(step):
            z = env._mj_data.xmat[env._object_body].reshape(3, 3)[:, 2]
            tilt.append(np.degrees(np.arccos(np.clip(z[2], -1.0, 1.0))))
        with single_blas_thread():
            ep = rollout.run_episode(env, p, seed, on_step=on_step)
        totals[name] += int(ep.success)
        row += [int(ep.success), max(tilt)]
    print(f"{seed} {row[0]:7d} {row[1]:13.1f} {row[2]:13d} {row[3]:18.1f}")
print(", ".join(f"{k}: {v}/{n} lifted" for k, v in totals.items()))
