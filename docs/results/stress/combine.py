"""The README's stress tables from the stress runs beside this file.

python docs/results/stress/combine.py                      the recommended chain (three columns)
python docs/results/stress/combine.py DIR [DIR ...]        those runs' columns (e.g. s0_obstacles bp_s0_obstacles bp_s1_obstacles)
"""
import json, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
from rs_panda_grasp.stress import CONDITIONS
HERE = os.path.dirname(os.path.abspath(__file__))
LABELS = {"s0_smoothing": "seed 0 smoothing stage", "s0_obstacles": "seed 0 obstacle stage", "s1_obstacles": "seed 1 obstacle stage",
          "bp_s0_obstacles": "blind-primitives seed 0 obstacle stage", "bp_s1_obstacles": "blind-primitives seed 1 obstacle stage"}
names = sys.argv[1:] or ["s0_smoothing", "s0_obstacles", "s1_obstacles"]
dirs = {LABELS.get(k, k): os.path.join(HERE, k) for k in names}
print("| condition | perturbation | " + " | ".join(dirs) + " |")
print("|---|---|" + "---|" * len(dirs))
for name in CONDITIONS:
    cells = []
    spec = ", ".join(f"`{k}={v}`" for k, v in CONDITIONS[name].items()) or "-"
    for label, d in dirs.items():
        try:
            r = json.load(open(f"{d}/{name}.json"))
        except FileNotFoundError:
            cells.append("-"); continue
        lo, hi = r["success_rate_ci95"]
        cells.append(f"{r['successes']}/200 ({100*lo:.0f}-{100*hi:.0f}%)")
    print(f"| {name} | {spec} | " + " | ".join(cells) + " |")
