"""The zero-shot tables: lifts per novel object (PandaGraspNovelObject on R, 200 episodes, seeds 424242-424441)
for every policy evaluated here, then the leave-one-out bases (docs/results/leave_one_out/) on the Table 1
object each never met, beside the shipped base (trained on all four) on the same 200 episodes; then the bases
taught by a straight-descending teacher (docs/results/straight_descent/) beside the shipped bases; last the base recipe's
variants (docs/results/no_object_orientation/, docs/results/primitives/, docs/results/blind_primitives/:
docs/results/base_variant_eval.sh), and the blind-primitives chain stage by stage beside the shipped chain.

    python docs/results/novel_objects/combine.py      (reads the JSON files beside it and in ../leave_one_out/)
"""

import json
import pathlib

HERE = pathlib.Path(__file__).parent
LOO = HERE.parent / "leave_one_out"
STRAIGHT = HERE.parent / "straight_descent"
SHIPPED_BASE = HERE.parent / "recommended" / "base_eval_mean_rounds4"
NOVEL = ("cube_5cm", "box", "tall_cylinder", "ball", "puck")
#: Novel-scene results here, in table order: file stem -> row label.
POLICIES = {
    "teacher_base": "the base stage's teacher (scripted, reads the simulator)",
    "s0_base": "shipped base, seed 0",
    "s1_base": "shipped base, seed 1",
    "s0_smoothing": "shipped smoothing stage, seed 0",
    "s1_smoothing": "shipped smoothing stage, seed 1",
    "s0_obstacles": "shipped obstacle stage (the chain's last), seed 0",
    "s1_obstacles": "shipped obstacle stage, seed 1",
}
#: Leave-one-out stage -> (held-out object, the shipped base's result file, seed {k}, on that object's own task on R).
HELD_OUT = {
    "without_cube": ("6 cm cube", "s{k}_cube_R.json"),
    "without_screwdriver": ("screwdriver", "s{k}_PandaGraspScrewdriver_R.json"),
    "without_cylinder": ("cylinder", "s{k}_PandaGraspCylinder_R.json"),
    "without_small_cube": ("4 cm cube", "s{k}_PandaGraspSmallCube_R.json"),
}
#: Training seeds of the leave-one-out stages: record prefix ("" for seed 0, as run.sh writes them).
LOO_SEEDS = {0: "", 1: "seed_1_"}


#: Straight-descent records (file stem -> row label), novel scene; and the cube conditions beside the shipped base's.
STRAIGHT_NOVEL = {
    "teacher_novel": "the teacher descending straight (no funnel)",
    "base_novel": "base taught by it, seed 0",
    "seed_1_base_novel": "base taught by it, seed 1",
}
#: Condition -> (the straight-descent file, {prefix} "" for seed 0 and "seed_1_" for seed 1; the shipped base's file for seed {k}).
CUBE_CONDITIONS = {
    "6 cm cube on R": ("{prefix}base_cube_R.json", "s{k}_cube_R.json"),
    "nominal cube, 2% joint noise": ("{prefix}base_cube_noise.json", "s{k}_cube_noise.json"),
}

#: The base recipe's variants evaluated by docs/results/base_variant_eval.sh: records folder -> what differs.
VARIANTS = {
    "no_object_orientation": "blind to the object's orientation (observe_object_orientation: false)",
    "primitives": "trained with three primitives beside Table 1 (PandaGraspPrimitives)",
    "blind_primitives": "both, the 6 cm cube drawn twice as often (configs/recommended_blind_primitives.yaml)",
}
#: The chain of configs/recommended_blind_primitives.yaml beside the shipped chain's records, stage by stage: row ->
#: (its file, the shipped chain's file; {prefix} "" or "seed_1_", {k} the seed). The shipped rows are those the README's
#: results quote (docs/results/recommended/chain_mean_rounds4/, chain_weight3/; novel objects here).
CHAIN = HERE.parent / "blind_primitives"
SHIPPED_CHAIN = HERE.parent / "recommended"
CHAIN_ROWS = {
    "base": ("{prefix}base_any_R.json", "chain_mean_rounds4/s{k}_base_any_R.json"),
    "redundancy": ("{prefix}redundancy_any_R.json", "chain_mean_rounds4/s{k}_redundancy_any_R.json"),
    "smoothing": ("{prefix}smoothing_any_R.json", "chain_weight3/s{k}_smoothing_any_R.json"),
    "obstacles": ("{prefix}obstacles_any_R.json", "chain_weight3/s{k}_obstacles_any_R.json"),
}
CHAIN_OBSTACLES = {
    "the paper's obstacle scene, 2% joint noise": ("{prefix}obstacles_obstacle_scene.json", "chain_weight3/s{k}_obstacles_obstacle_scene.json"),
    "any object on R with the cylinders": ("{prefix}obstacles_any_R_with_obstacles.json", "chain_weight3/s{k}_obstacles_any_R_with_obstacles.json"),
}
#: Their Table 1 rows: condition -> (the variant's file, {prefix}; the shipped base's file for seed {k}).
VARIANT_CONDITIONS = {
    **CUBE_CONDITIONS,
    "4 cm cube on R": ("{prefix}base_PandaGraspSmallCube_R.json", "s{k}_PandaGraspSmallCube_R.json"),
    "cylinder on R": ("{prefix}base_PandaGraspCylinder_R.json", "s{k}_PandaGraspCylinder_R.json"),
    "screwdriver on R": ("{prefix}base_PandaGraspScrewdriver_R.json", "s{k}_PandaGraspScrewdriver_R.json"),
}


def load(path: pathlib.Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def lifts(result: dict) -> str:
    return f"{result['successes']}/{result['episodes']}"


def novel_row(label: str, result: dict) -> str:
    per = result["per_object"]
    cells = [f"{per[o]['successes']}/{per[o]['episodes']}" if o in per else "-" for o in NOVEL]
    return f"| {label} | {lifts(result)} | " + " | ".join(cells) + " |"


def per_seed(results: list) -> str:
    return " / ".join(lifts(r) if r else "-" for r in results)


def failures(result: dict) -> str:
    counts = result.get("failures") or {}
    return ", ".join(f"{k.replace('_', ' ')} {n}" for k, n in counts.items() if n) or "-"


def main() -> None:
    print("| policy | all | " + " | ".join(NOVEL) + " |")
    print("|---|---|" + "---|" * len(NOVEL))
    for stem, label in POLICIES.items():
        result = load(HERE / f"{stem}.json")
        if result:
            print(novel_row(label, result))
    for stage in HELD_OUT:
        for k, prefix in LOO_SEEDS.items():
            result = load(LOO / f"{prefix}{stage}_novel.json")
            if result:
                print(novel_row(f"base trained {stage.replace('_', ' ')}, seed {k}", result))
    print()
    print("| held-out object (its own task on R) | base trained without it, seed 0 / 1 | its failures, seed 0; seed 1 "
          "| shipped base (all four), seed 0 / 1 |")
    print("|---|---|---|---|")
    for stage, (name, shipped_file) in HELD_OUT.items():
        results = [load(LOO / f"{prefix}{stage}_heldout.json") for prefix in LOO_SEEDS.values()]
        shipped = [load(SHIPPED_BASE / shipped_file.format(k=k)) for k in LOO_SEEDS]
        if any(results):
            misses = "; ".join(failures(r) if r else "-" for r in results)
            print(f"| {name} | {per_seed(results)} | {misses} | {per_seed(shipped)} |")
    print()
    print("| policy | all | " + " | ".join(NOVEL) + " |")
    print("|---|---|" + "---|" * len(NOVEL))
    for stem, label in STRAIGHT_NOVEL.items():
        result = load(STRAIGHT / f"{stem}.json")
        if result:
            print(novel_row(label, result))
    print()
    print("| condition (200 episodes) | straight descent, seed 0 / 1 | shipped base (the funnel), seed 0 / 1 |")
    print("|---|---|---|")
    for condition, (ours, theirs) in CUBE_CONDITIONS.items():
        mine = [load(STRAIGHT / ours.format(prefix="" if k == 0 else f"seed_{k}_")) for k in (0, 1)]
        shipped = [load(SHIPPED_BASE / theirs.format(k=k)) for k in (0, 1)]
        print(f"| {condition} | {per_seed(mine)} | {per_seed(shipped)} |")

    variants()
    chain()


def variants() -> None:
    """The variants' novel-object rows, their held-out screwdriver and their Table 1 rows beside the shipped bases'."""
    print()
    print("| policy | all | " + " | ".join(NOVEL) + " |")
    print("|---|---|" + "---|" * len(NOVEL))
    for folder, label in VARIANTS.items():
        for stage, what in (("base", "base"), ("without_screwdriver", "base without the screwdriver")):
            for k, prefix in LOO_SEEDS.items():
                result = load(HERE.parent / folder / f"{prefix}{stage}_novel.json")
                if result:
                    print(novel_row(f"{what}, {label}, seed {k}", result))
    print()
    print("| condition (200 episodes) | " + " | ".join(f"{label}, seed 0 / 1" for label in VARIANTS.values())
          + " | shipped base, seed 0 / 1 |")
    print("|---|" + "---|" * (len(VARIANTS) + 1))
    held = [[load(HERE.parent / folder / f"{prefix}without_screwdriver_heldout.json") for prefix in LOO_SEEDS.values()]
            for folder in VARIANTS]
    loo = [load(LOO / f"{prefix}without_screwdriver_heldout.json") for prefix in LOO_SEEDS.values()]
    print("| screwdriver on R, held out of training | " + " | ".join(per_seed(r) for r in held)
          + f" | (the leave-one-out base: {per_seed(loo)}) |")
    for condition, (ours, theirs) in VARIANT_CONDITIONS.items():
        cells = [per_seed([load(HERE.parent / folder / ours.format(prefix=prefix)) for prefix in LOO_SEEDS.values()])
                 for folder in VARIANTS]
        shipped = [load(SHIPPED_BASE / theirs.format(k=k)) for k in LOO_SEEDS]
        print(f"| {condition} | " + " | ".join(cells) + f" | {per_seed(shipped)} |")


def stage_cells(results: list, base: list) -> str:
    """Lifts, band share, and mean |qddot| and torque smoothness as shares of the same seed's base, per seed."""
    cells = []
    for r, b in zip(results, base):
        if not r:
            cells.append("-")
            continue
        cell = f"{lifts(r)}, band {r['joint_limit_step_percent']:.1f}%"
        if b:
            cell += f", qddot {r['mean_abs_qacc'] / b['mean_abs_qacc']:.0%}, torque {r['torque_smoothness'] / b['torque_smoothness']:.0%}"
        cells.append(cell)
    return " / ".join(cells)


def chain() -> None:
    """The blind-primitives chain beside the shipped chain: any Table 1 object on R, the novel objects, the obstacles."""
    seeds = LOO_SEEDS
    ours = {st: [load(CHAIN / f.format(prefix=p)) for p in seeds.values()] for st, (f, _) in CHAIN_ROWS.items()}
    theirs = {st: [load(SHIPPED_CHAIN / g.format(k=k)) for k in seeds] for st, (_, g) in CHAIN_ROWS.items()}
    print()
    print("| stage, any Table 1 object on R (seed 0 / 1; shares of the same chain's base) | blind primitives chain "
          "| shipped chain | novel objects on R, blind primitives / shipped |")
    print("|---|---|---|---|")
    for st in CHAIN_ROWS:
        novel = per_seed([load(CHAIN / f"{p}{st}_novel.json") for p in seeds.values()])
        shipped_novel = per_seed([load(HERE / f"s{k}_{st}.json") for k in seeds])
        print(f"| {st} | {stage_cells(ours[st], ours['base'])} | {stage_cells(theirs[st], theirs['base'])} "
              f"| {novel} ; {shipped_novel} |")
    for condition, (f, g) in CHAIN_OBSTACLES.items():
        cells = []
        for results in ([load(CHAIN / f.format(prefix=p)) for p in seeds.values()], [load(SHIPPED_CHAIN / g.format(k=k)) for k in seeds]):
            cells.append(" / ".join(f"{lifts(r)}, {r['episodes_with_collision']} with a collision" if r else "-" for r in results))
        print(f"| obstacle stage: {condition} | {cells[0]} | {cells[1]} | |")


if __name__ == "__main__":
    main()
