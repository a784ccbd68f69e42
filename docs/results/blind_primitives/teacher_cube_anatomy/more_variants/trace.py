"""Per-step trace of a teacher on the 6 cm cube on R: stage, grip-site offset from the cube, yaw, finger gap, pads, arm actions.

    python docs/results/blind_primitives/teacher_cube_anatomy/more_variants/trace.py TEACHER_SPEC SEED [EVERY]
"""
import sys
import numpy as np
from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode

spec, seed = sys.argv[1], int(sys.argv[2])
every = int(sys.argv[3]) if len(sys.argv) > 3 else 5
env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
teacher = policies.TeacherPolicy(**policies.parse_teacher_spec(spec))
class W:
    def reset(self, e):
        teacher.reset(e); self.e, self.t = e, 0
    def __call__(self, obs):
        a = teacher(obs); e = self.e; d = e._mj_data
        s = teacher.script
        rot = d.site_xmat[e._grip_site].reshape(3, 3)
        yaw = np.degrees(np.arctan2(rot[0, 0], rot[1, 0]))
        off = d.site_xpos[e._grip_site] - d.xpos[e._object_body]
        gap = float(np.sum(np.abs(d.qpos[e._finger_qpos])))
        if self.t % every == 0 or self.t < 3:
            print(f"{self.t:3d} {s.stage:8s} off {np.round(off,3)} yaw {yaw:+5.1f} gap {gap:.3f} pads {e.finger_contacts()} a {np.round(a[:7],2)}")
        self.t += 1
        return a
ep = run_episode(env, W(), seed)
print("success", ep.success)
