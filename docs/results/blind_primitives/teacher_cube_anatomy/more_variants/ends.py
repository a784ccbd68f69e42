"""How each miss of a teacher on the 6 cm cube on R ends: the step each stage began, the final height, pads, offset, finger gap.

    python docs/results/blind_primitives/teacher_cube_anatomy/more_variants/ends.py TEACHER_SPEC FIRST_SEED EPISODES
"""
import sys
import numpy as np
from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode
spec, s0, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
teacher = policies.TeacherPolicy(**policies.parse_teacher_spec(spec))
for seed in range(s0, s0 + n):
    rec = {}
    class W:
        def reset(self, e):
            teacher.reset(e); self.e, self.t = e, 0
        def __call__(self, obs):
            a = teacher(obs); e = self.e; d = e._mj_data; st = teacher.script.stage
            rec.setdefault(st, self.t)
            rec["h"] = e.object_height(); rec["maxh"] = max(rec.get("maxh", 0), rec["h"])
            rec["pads"] = e.finger_contacts(); rec["stage"] = st
            rec["off"] = np.round(d.site_xpos[e._grip_site] - d.xpos[e._object_body], 3)
            rec["gap"] = round(float(np.sum(np.abs(d.qpos[e._finger_qpos]))), 3)
            self.t += 1
            return a
    ep = run_episode(env, W(), seed)
    if not ep.success:
        print(seed, "MISS", {k: v for k, v in rec.items()})
print("done")
