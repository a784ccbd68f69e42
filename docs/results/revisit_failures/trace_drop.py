"""Per-step trace of a base's missed episodes on the nominal cube with 2% joint noise, around the cube's highest point:
its height, both pads on it, the gripper command, the finger positions, the grip site's distance to the cube's centre.

    python docs/results/revisit_failures/trace_drop.py STAGE_DIR SEED[,SEED...]
"""
import sys
import numpy as np
from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode
env = make_task("PandaGraspCube", {"joint_noise": 0.02})
policy = policies.load(sys.argv[1])
for seed in map(int, sys.argv[2].split(",")):
    rec = []
    class P:
        def reset(self, e): policy.reset(e)
        def __call__(self, obs):
            a = policy(obs); rec.append([a[7], obs[21], obs[22]]); return a
    seen = []
    ep = run_episode(env, P(), seed, on_step=lambda s: seen.append((s.info["grasped"], s.info["object_height"], s.info["distance"])))
    h = np.array([x[1] for x in seen]); g = np.array([x[0] for x in seen]); a = np.array(rec)
    peak = int(h.argmax())
    print(f"seed {seed} success={ep.success} peak {h.max():.3f} m at step {peak}")
    for t in list(range(max(peak - 60, 0), min(peak + 40, len(h)), 10)):
        print(f"  step {t:3d} height {h[t]:.3f} both pads {int(g[t])} gripper cmd {a[t,0]:+.2f} fingers {a[t,1]:.3f} {a[t,2]:.3f} dist {seen[t][2]:.3f}")
