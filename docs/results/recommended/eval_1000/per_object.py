"""Successes per object of evaluation JSONs on PandaGraspAnyObject written before evaluate recorded
each episode's object: the object a seed draws is read back by resetting the task with that seed.

    .venv/bin/python docs/results/recommended/eval_1000/per_object.py RESULT.json [...]
"""

import collections
import json
import sys

from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import reset_episode

results = [json.load(open(path)) for path in sys.argv[1:]]
seeds = sorted({e["seed"] for r in results for e in r["per_episode"]})
env = make_task("PandaGraspAnyObject", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02, "horizon": 600})
drawn = {}
for seed in seeds:
    reset_episode(env, seed)
    drawn[seed] = env.active_family
for path, result in zip(sys.argv[1:], results):
    counts = collections.defaultdict(lambda: [0, 0])
    for e in result["per_episode"]:
        counts[drawn[e["seed"]]][0] += int(e["success"])
        counts[drawn[e["seed"]]][1] += 1
    print(path, ", ".join(f"{name} {k}/{n}" for name, (k, n) in sorted(counts.items())))
