"""For each miss of a teacher on the 6 cm cube on R: the step it first starts closing, the step it first lifts and the
highest the cube rose. With the close gated on height (`close_height`, teacher_variants.patch) most misses are lifts
that start too late to reach 0.1 m within the 600 steps.

    python docs/results/blind_primitives/teacher_cube_anatomy/late_lifts.py TEACHER_SPEC FIRST_SEED EPISODES

(run where teacher_variants.patch is applied for the patched options; 6 cm cube, object_xy_range [0.08, 0.08], 2% noise)
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode


def main(spec: str, first_seed: int, episodes: int) -> None:
    env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    teacher = policies.TeacherPolicy(**policies.parse_teacher_spec(spec))
    print(spec)
    rows = []
    for seed in range(first_seed, first_seed + episodes):
        seen: dict = {"highest": 0.0}

        class Watch:
            def reset(self, e):
                teacher.reset(e)
                self.e, self.t = e, 0

            def __call__(self, obs):
                action, stage = teacher(obs), teacher.script.stage
                seen.setdefault(stage, self.t)
                seen["highest"] = max(seen["highest"], self.e.object_height())
                self.t += 1
                return action

        episode = run_episode(env, Watch(), seed)
        rows.append((seed, bool(episode.success), seen.get("close"), seen.get("lift"), seen["highest"]))
    for seed, success, close, lift, highest in rows:
        if not success:
            print(f"{seed} missed: first close at step {close}, first lift at step {lift}, cube rose {highest:.3f} m")
    lifts = [lift for _, success, _, lift, _ in rows if success]
    late = sum(1 for _, success, _, lift, _ in rows if not success and lift is not None)
    print(f"lifted {len(lifts)}/{len(rows)}, their first lift at step {np.mean(lifts):.0f} on average; "
          f"{late} of the {len(rows) - len(lifts)} misses started a lift")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
