"""How a DAgger teacher's episodes on the 6 cm cube end: per episode, the hand's yaw against the cube's faces and the
grip site's offset from the cube's centre when the teacher first starts closing, and, for a miss, what the fingers
touch at step 560. Then the mean |yaw| of the lifts and of the misses.

    python docs/results/blind_primitives/teacher_cube_anatomy/anatomy.py TEACHER_SPEC FIRST_SEED EPISODES

(6 cm cube on R: object_xy_range [0.08, 0.08], 2% joint noise, from q0; TEACHER_SPEC as `evaluate` takes it,
`teacher:key=value,...`.) The cube starts unrotated and the fingers close along the world y axis at q0, so the yaw is
the angle of the grip site's x axis (the fingers' axis) from world y.
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode

LOOK_AT = 560  # a step near the episode's end (600), where a stuck grasp has settled


def main(spec: str, first_seed: int, episodes: int) -> None:
    env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    teacher = policies.TeacherPolicy(**policies.parse_teacher_spec(spec))
    print(spec)
    yaws, lifted = [], []
    for seed in range(first_seed, first_seed + episodes):
        seen: dict = {}

        class Watch:  # the teacher acts; the hand's state is read at its first "close" and at LOOK_AT
            def reset(self, e):
                teacher.reset(e)
                self.e, self.t = e, 0

            def __call__(self, obs):
                action, e = teacher(obs), self.e
                d = e._mj_data
                if teacher.script.stage == "close" and "yaw" not in seen:
                    rot = d.site_xmat[e._grip_site].reshape(3, 3)
                    seen["yaw"] = float(np.degrees(np.arctan2(rot[0, 0], rot[1, 0])))
                    seen["offset"] = d.site_xpos[e._grip_site] - d.xpos[e._object_body]
                if self.t == LOOK_AT:
                    seen["contacts"] = e.finger_contacts()
                    seen["late_offset"] = d.site_xpos[e._grip_site] - d.xpos[e._object_body]
                self.t += 1
                return action

        episode = run_episode(env, Watch(), seed)
        yaw = seen.get("yaw", float("nan"))
        yaws.append(abs(yaw))
        lifted.append(bool(episode.success))
        line = f"{seed} {'lifted' if episode.success else 'missed'} yaw at first close {yaw:+5.1f} deg, offset {np.round(seen.get('offset', [np.nan] * 3), 3)}"
        if not episode.success:
            left, right = seen.get("contacts", (None, None))
            line += f"; step {LOOK_AT}: pads touching left={left} right={right}, offset {np.round(seen.get('late_offset', [np.nan] * 3), 3)}"
        print(line, flush=True)
    yaws_arr, lifted_arr = np.array(yaws), np.array(lifted)
    print(f"lifted {lifted_arr.sum()}/{len(lifted_arr)}; mean |yaw| at first close: lifts {np.nanmean(yaws_arr[lifted_arr]):.1f} deg, "
          f"misses {np.nanmean(yaws_arr[~lifted_arr]) if (~lifted_arr).any() else float('nan'):.1f} deg")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
