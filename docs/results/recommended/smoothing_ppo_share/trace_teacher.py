"""Trace the smoothing teacher on the 6 cm cube on R: stage, grip-site offset from the cube, fingers, every N steps.

Usage: .venv/bin/python trace_teacher.py "teacher:..." SEED [EVERY]
"""
import sys

import numpy as np

from rs_panda_grasp import rollout
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import TeacherPolicy, parse_teacher_spec

spec, seed = sys.argv[1], int(sys.argv[2])
every = int(sys.argv[3]) if len(sys.argv) > 3 else 20
env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02, "horizon": 600})
policy = TeacherPolicy(**parse_teacher_spec(spec))
d = env._mj_data


def show(step) -> None:
    if step.t % every:
        return
    grip, obj = d.site_xpos[env._grip_site], d.xpos[env._object_body]
    left, right = env.finger_contacts()
    gap = float(np.sum(np.abs(d.qpos[env._finger_qpos])))
    closing = int(policy.script.stage in ("close", "lift", "hold"))
    print(step.t, policy.script.stage, "off_xy %.4f" % np.linalg.norm(grip[:2] - obj[:2]), "dz %.4f" % (grip[2] - obj[2]),
          "objz %.4f" % obj[2], "gap %.4f" % gap, left, right, "grip", 1 if closing else -1, "succ", step.info["success"])


rollout.run_episode(env, policy, seed, on_start=lambda task: print("obj0", d.xpos[env._object_body]), on_step=show)
