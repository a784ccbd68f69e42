"""Trace the smoothing teacher on the 6 cm cube on R: stage, grip-site offset from the cube, fingers, every N steps.

Usage: .venv/bin/python trace_teacher.py "teacher:..." SEED [EVERY]
"""
import sys, numpy as np
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import TeacherPolicy, parse_teacher_spec
from rs_panda_grasp import rollout
spec = sys.argv[1]; seed = int(sys.argv[2]); every = int(sys.argv[3]) if len(sys.argv) > 3 else 20
env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02, "horizon": 600})
pol = TeacherPolicy(**parse_teacher_spec(spec))
rollout.reset_episode(env, seed); pol.reset(env)
d = env._mj_data
obs = env.state_vector().copy()
print("obj0", d.xpos[env._object_body])
for t in range(600):
    a = pol(obs)
    obs, r, term, trunc, info = env.step_vector(a)
    if t % every == 0:
        g = d.site_xpos[env._grip_site]; o = d.xpos[env._object_body]
        l, rr = env.finger_contacts()
        gap = float(np.sum(np.abs(d.qpos[env._finger_qpos])))
        print(t, pol.script.stage, "off_xy %.4f" % np.linalg.norm(g[:2]-o[:2]), "dz %.4f" % (g[2]-o[2]), "objz %.4f" % o[2], "gap %.4f" % gap, l, rr, "grip", int(a[-1]), "succ", info["success"])
