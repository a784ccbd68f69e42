"""The friction-trained obstacle stage against the shipped one: the paper's scene (success, episodes with a
collision), any object on R, on R with the cylinders, and on R at a tenth of the grasp friction and at four
times the object's mass; 200 episodes each, seeds 424242-424441, joint noise 2%.

    python docs/results/friction_obstacles/combine.py     (reads the JSON beside it, recommended/chain_weight3/, stress/)
"""

import json
import pathlib

HERE = pathlib.Path(__file__).parent
SHIPPED = HERE.parent / "recommended" / "chain_weight3"
STRESS = HERE.parent / "stress"
ROWS = [  # condition, shipped stage's file (seed {s}), friction-trained stage's file
    ("paper's scene", "s{s}_obstacles_obstacle_scene.json", "s{s}_obstacle_scene.json"),
    ("any object on R", "s{s}_obstacles_any_R.json", "s{s}_any_R.json"),
    ("R with the cylinders", "s{s}_obstacles_any_R_with_obstacles.json", "s{s}_any_R_with_obstacles.json"),
    ("R, friction x0.1", "stress:s{s}_obstacles/friction_x0.1.json", "s{s}_any_R_f01.json"),
    ("R, mass x4", "stress:s{s}_obstacles/mass_x4.json", "s{s}_any_R_mass_x4.json"),
]


def cell(path):
    if not path.exists():
        return "-"
    r = json.loads(path.read_text())
    text = f"{r['successes']}/{r['episodes']}"
    if r.get("episodes_with_collision") or "obstacle_scene" in path.name or "with_obstacles" in path.name:
        text += f", collisions in {r['episodes_with_collision']}"
    return text


def shipped_path(name, seed):
    name = name.format(s=seed)
    return STRESS / name[len("stress:"):] if name.startswith("stress:") else SHIPPED / name


def main():
    print("| condition | seed 0: shipped | seed 0: friction-trained | seed 1: shipped | seed 1: friction-trained |")
    print("|---|---|---|---|---|")
    for label, shipped, trained in ROWS:
        cells = [c for s in (0, 1) for c in (cell(shipped_path(shipped, s)), cell(HERE / trained.format(s=s)))]
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
