"""The friction-training table: lifts on R (any object, 200 episodes, seeds 424242-424441) at the model's
friction, three tenths and a tenth of it, for the shipped smoothing stages and the friction-trained ones;
each cell gives the lifts, then the weakest object's. First the shipped stages against the friction-trained
ones (configs/recommended_friction.yaml, runs/recommended_friction/) under the stress test's conditions that
cost the shipped stages lifts; then every friction-trained run at three frictions.

    python docs/results/friction/combine.py      (reads the JSON beside it, recommended/chain_weight3/, stress/)
"""

import json
import pathlib

HERE = pathlib.Path(__file__).parent
STRESS = HERE.parent / "stress"
#: each seed's base on these 200 episodes, as the README's fine-tuning table gives them (its shares' reference)
BASE_QACC = {"s0": 0.674, "s1": 0.670}
BASE_TORQUE = {"s0": 0.0985, "s1": 0.0970}
SHIPPED = HERE.parent / "recommended" / "chain_weight3"

ROWS = [
    ("shipped smoothing, seed 0", "s0", SHIPPED / "s0_smoothing_any_R.json", HERE / "first/shipped_s0_f03.json", STRESS / "s0_smoothing/friction_x0.1.json"),
    ("shipped smoothing, seed 1", "s1", SHIPPED / "s1_smoothing_any_R.json", HERE / "first/shipped_s1_f03.json", HERE / "first/shipped_s1_f01.json"),
    ("funnel ceiling only (2026-12-20), seed 0", "s0", HERE.parent / "recommended/teacher_ceiling/s0_smoothing_any_R.json", None, None),
    ("friction-trained, seed 0", "s0", *(HERE / f"first/friction_s0_{c}.json" for c in ("none", "f03", "f01"))),
    ("friction-trained, seed 1", "s1", *(HERE / f"first/friction_s1_{c}.json" for c in ("none", "f03", "f01"))),
    ("friction-trained + funnel ceiling, seed 0", "s0", *(HERE / f"ceiling/ceil_friction_s0_{c}.json" for c in ("none", "f03", "f01"))),
    ("friction-trained + funnel ceiling, seed 1", "s1", *(HERE / f"ceiling/ceil_friction_s1_{c}.json" for c in ("none", "f03", "f01"))),
]


def cell(path):
    if path is None or not path.exists():
        return "-", None
    r = json.loads(path.read_text())
    name, row = min(r["per_object"].items(), key=lambda kv: kv[1]["successes"] / kv[1]["episodes"])
    return f"{r['successes']}/{r['episodes']} ({name} {row['successes']}/{row['episodes']})", r


STRESS_ROWS = [  # condition, its perturbation, then the file name in stress/, friction/first/ or friction/ceiling/
    ("none", "-", "none"),
    ("delay_20ms", "`action_delay=5`", "delay_20ms"),
    ("object_offset_10mm", "`object_position_bias=0.01`", "object_offset_10mm"),
    ("mass_x4", "`object_mass_scale=4.0`", "mass_x4"),
    ("friction_x0.3", "`grasp_friction_scale=0.3`", "f03"),
    ("friction_x0.1", "`grasp_friction_scale=0.1`", "f01"),
]


def stress_path(policy, key):
    """Where each policy's result for a condition is."""
    seed = policy[-1]
    if policy.startswith("shipped"):
        if key == "none":
            return SHIPPED / f"s{seed}_smoothing_any_R.json"
        if key in ("f03", "f01"):
            if seed == "0" and key == "f01":
                return STRESS / "s0_smoothing/friction_x0.1.json"
            return HERE / f"first/shipped_s{seed}_{key}.json"
        return STRESS / f"s0_smoothing/{key}.json" if seed == "0" else HERE / f"shipped_s1_stress/{key}.json"
    if key in ("none", "f03", "f01"):
        return HERE / f"ceiling/ceil_friction_s{seed}_{key}.json"
    return HERE / f"ceiling/stress_s{seed}/{key}.json"


def stress_table():
    policies = ("shipped s0", "friction s0", "shipped s1", "friction s1")
    print("| condition | perturbation | seed 0: shipped | seed 0: friction-trained | seed 1: shipped | seed 1: friction-trained |")
    print("|---|---|---|---|---|---|")
    for name, perturbation, key in STRESS_ROWS:
        print(f"| {name} | {perturbation} | " + " | ".join(cell(stress_path(p, key))[0] for p in policies) + " |")


def main():
    stress_table()
    print()
    print("| policy | model's friction | x0.3 | x0.1 | mean abs(qddot), torque smoothness: share of the base's |")
    print("|---|---|---|---|---|")
    for name, seed, *paths in ROWS:
        cells = [cell(p) for p in paths]
        nominal = cells[0][1]
        share = (f"{100 * nominal['mean_abs_qacc'] / BASE_QACC[seed]:.1f}%, {100 * nominal['torque_smoothness'] / BASE_TORQUE[seed]:.1f}%"
                 if nominal else "-")
        print(f"| {name} | " + " | ".join(c[0] for c in cells) + f" | {share} |")


if __name__ == "__main__":
    main()
