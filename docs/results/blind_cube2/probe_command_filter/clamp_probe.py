"""Probe: the redundancy stage's policy with its arm command clamped to within ALPHA rad/s of the current joint velocity."""
import json, sys
import numpy as np
import rs_panda_grasp.policies as P
from rs_panda_grasp import evaluate as E

orig = P.load
def load(spec):
    if spec.startswith("blend:"):
        _, alpha, path = spec.split(":", 2)
        alpha = float(alpha); inner = orig(path)
        class Blend:
            name = spec
            env_options = inner.env_options; env_name = inner.env_name
            sees_object_orientation = inner.sees_object_orientation
            def reset(self, env): inner.reset(env)
            def __call__(self, obs):
                a = np.array(inner(obs), dtype=np.float64)
                a[:7] = obs[14:21] + np.clip(a[:7] - obs[14:21], -alpha, alpha)
                return a
        return Blend()
    return orig(spec)
P.load = load
alpha, path, n, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
r = E.evaluate(f"blend:{alpha}:{path}", "PandaGraspAnyObject", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02}, episodes=n, seed=424242, workers=1)
json.dump({k: v for k, v in r.items() if k != "per_episode"}, open(out, "w"), indent=1, default=str)
print(alpha, path, r["successes"], n, round(r["joint_limit_step_percent"], 2), round(r["mean_abs_qacc"], 3), round(r["torque_smoothness"], 4), r["failures"], flush=True)
