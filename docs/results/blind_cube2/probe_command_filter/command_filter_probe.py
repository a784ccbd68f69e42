"""Probe: a stage's policy with its arm command pulled toward the current joint velocity, evaluated on any Table 1 object on R.

    python docs/results/blind_cube2/probe_command_filter/command_filter_probe.py blend|clamp AMOUNT STAGE_DIR EPISODES OUT.json

blend AMOUNT: command <- AMOUNT * qdot + (1 - AMOUNT) * command;  clamp AMOUNT: command within AMOUNT rad/s of qdot.
Under the paper's law the arm accelerates by about kv * (reference - qdot), so either should cut mean abs(qddot)
without training; the question is whether the task survives it (episodes from q0, seeds 424242+).
"""
import json
import sys

import numpy as np

import rs_panda_grasp.policies as policies
from rs_panda_grasp import evaluate
from rs_panda_grasp.tasks.state import STATE_LAYOUT

JOINT_VEL = STATE_LAYOUT["joint_vel"]
ARM = slice(0, 7)
_load = policies.load


def filtered(mode: str, amount: float, inner):
    """``inner`` with its arm command filtered (``mode`` blend or clamp); the gripper command untouched."""

    class Filtered:
        name = f"{mode}:{amount}:{inner.name}"
        env_options, env_name = inner.env_options, inner.env_name
        sees_object_orientation = inner.sees_object_orientation

        def reset(self, env):
            inner.reset(env)

        def __call__(self, obs):
            action = np.array(inner(obs), dtype=np.float64)
            qdot = obs[JOINT_VEL]
            if mode == "blend":
                action[ARM] = amount * qdot + (1.0 - amount) * action[ARM]
            else:
                action[ARM] = qdot + np.clip(action[ARM] - qdot, -amount, amount)
            return action

    return Filtered()


def load(spec: str):
    """``blend:AMOUNT:PATH`` or ``clamp:AMOUNT:PATH``, else the usual policy spec (evaluate's workers call this)."""
    mode, _, rest = spec.partition(":")
    if mode in ("blend", "clamp"):
        amount, _, path = rest.partition(":")
        return filtered(mode, float(amount), _load(path))
    return _load(spec)


def main(mode: str, amount: str, stage: str, episodes: int, out: str) -> None:
    policies.load = load
    r = evaluate.evaluate(f"{mode}:{amount}:{stage}", "PandaGraspAnyObject", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02},
                          episodes=episodes, seed=424242, workers=1)
    json.dump({k: v for k, v in r.items() if k != "per_episode"}, open(out, "w"), indent=1, default=str)
    print(mode, amount, stage, r["successes"], episodes, round(r["joint_limit_step_percent"], 2), round(r["mean_abs_qacc"], 3),
          round(r["torque_smoothness"], 4), r["failures"], flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5])
