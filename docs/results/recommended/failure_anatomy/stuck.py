"""How a base's failed episodes end: for each seed, the last 200 steps' share with both pads on the object, the grip
site's distance to the object's centre, the highest the object rose, how often the stateless DAgger teacher would
lift, the policy's gripper command and its joint-2 action beside the teacher's label.

    python docs/results/recommended/failure_anatomy/stuck.py STAGE_DIR SEED[,SEED...] [nominal]

(6 cm cube on R: object_xy_range [0.08, 0.08], 2% joint noise, from q0; with ``nominal`` the cube at its nominal spot
with 2% joint noise; the teacher with recommended.yaml's base options limit_push 2.0, descend_funnel 4.0.)
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode

TAIL = slice(400, 600)


def main(stage_dir: str, seeds: list[int], nominal: bool = False) -> None:
    env = make_task("PandaGraspCube", {"joint_noise": 0.02} if nominal else {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    policy = policies.load(stage_dir)
    teacher = policies.TeacherPolicy(limit_push=2.0, descend_funnel=4.0)
    for seed in seeds:
        acted, seen = [], []

        class Both:  # the policy acts; the teacher is asked what it would do in the same state
            def reset(self, e):
                policy.reset(e)
                teacher.reset(e)

            def __call__(self, obs):
                a, b = policy(obs), teacher(obs)
                acted.append((teacher.script.stage, a[7], a[1], b[1]))
                return a

        episode = run_episode(env, Both(), seed, on_step=lambda s: seen.append(
            (s.info["grasped"], s.info["distance"], s.info["object_height"])))
        tail = acted[TAIL]
        print(f"{seed} success={episode.success} last 200 steps: both pads {np.mean([g for g, _, _ in seen[TAIL]]):.0%}, "
              f"distance {np.mean([d for _, d, _ in seen[TAIL]]):.3f} m, highest {max(h for _, _, h in seen):.3f} m, "
              f"teacher would lift {np.mean([t[0] == 'lift' for t in tail]):.0%}, policy gripper {np.mean([t[1] for t in tail]):+.2f}, "
              f"joint 2: policy {np.mean([t[2] for t in tail]):+.2f}, teacher {np.mean([t[3] for t in tail]):+.2f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], [int(s) for s in sys.argv[2].split(",")], nominal=sys.argv[3:] == ["nominal"])
