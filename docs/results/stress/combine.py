"""The README's stress table from the three stress runs beside this file (python docs/results/stress/combine.py)."""
import json, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
from rs_panda_grasp.stress import CONDITIONS
import os
HERE = os.path.dirname(os.path.abspath(__file__))
dirs = {k: os.path.join(HERE, k) for k in ("s0_smoothing", "s0_obstacles", "s1_obstacles")}
print("| condition | perturbation | seed 0 smoothing stage | seed 0 obstacle stage | seed 1 obstacle stage |")
print("|---|---|---|---|---|")
for name in CONDITIONS:
    cells = []
    spec = ", ".join(f"`{k}={v}`" for k, v in CONDITIONS[name].items()) or "-"
    for label, d in dirs.items():
        try:
            r = json.load(open(f"{d}/{name}.json"))
        except FileNotFoundError:
            cells.append("-"); continue
        lo, hi = r["success_rate_ci95"]
        f = r["failures"]
        fail = ", ".join(f"{k.split('_')[0] if k!='grasped_not_lifted' else 'not lifted'} {v}" for k, v in f.items() if v)
        cells.append(f"{r['successes']}/200 ({100*lo:.0f}-{100*hi:.0f}%)")
    print(f"| {name} | {spec} | " + " | ".join(cells) + " |")
