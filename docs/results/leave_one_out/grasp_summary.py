"""Probe: each episode at its first grasped step (+10 steps): the grip site against the object centre, the mean finger
opening, joint 6 (the wrist), and over the episode joint 6's maximum and the object's highest lift.

    python docs/results/leave_one_out/grasp_summary.py POLICY ENV FIRST_SEED N     (R: +-8 cm, 2% joint noise)
"""
import sys
import numpy as np
import rs_panda_grasp  # noqa: F401
from rs_panda_grasp import rollout
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import load
from rs_panda_grasp.threads import single_blas_thread

policy_path, env_name, first, n = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
policy = load(policy_path)
env = make_task(env_name, {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
j6 = env._arm_qpos[5]
print("seed    ok  grasp_t grip_z_rel  finger_mm  q6@grasp  q6max  obj_h_max")
for seed in range(first, first + n):
    rows = []
    def on_step(step):
        d = env._mj_data
        rows.append((d.qpos[j6], np.mean(np.abs(d.qpos[env._finger_qpos])), step.info["object_height"],
                     d.site_xpos[env._grip_site][2] - d.xpos[env._object_body][2], float(step.info["grasped"])))
    with single_blas_thread():
        ep = rollout.run_episode(env, policy, seed, on_step=on_step)
    r = np.array(rows)
    g = np.flatnonzero(r[:, 4] > 0)
    if len(g) == 0:
        print(f"{seed} {int(ep.success)} never grasped"); continue
    t = g[0] + 10 if g[0] + 10 < len(r) else g[0]
    print(f"{seed} {int(ep.success):3d} {g[0]:8d} {1000*r[t,3]:10.1f} {1000*r[t,1]:10.1f} {r[t,0]:9.3f} {r[:,0].max():6.3f} {r[:,2].max():9.3f}")
