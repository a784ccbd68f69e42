"""The obstacle stage trained for a camera's calibration offset against the shipped one: any object on R with the
observed object position off by a per-episode offset of up to 0, 5, 10 and 20 mm, the paper's obstacle scene and R
with the cylinders; 200 episodes each, seeds 424242-424441, joint noise 2%.

    python docs/results/calibration/combine.py     (reads the JSON beside it, recommended/chain_weight3/, stress/)
"""

import json
import pathlib

HERE = pathlib.Path(__file__).parent
RESULTS = HERE.parent
ROWS = [  # condition, the shipped stage's file (seed {s}), the calibration-trained stage's file
    ("any object on R", "recommended/chain_weight3/s{s}_obstacles_any_R.json", "s{s}_any_R.json"),
    ("R, offset up to 5 mm", "stress/s{s}_obstacles/object_offset_5mm.json", "s{s}_offset5.json"),
    ("R, offset up to 10 mm (trained)", "stress/s{s}_obstacles/object_offset_10mm.json", "s{s}_offset10.json"),
    ("R, offset up to 20 mm", "calibration/shipped_s{s}_offset20.json", "s{s}_offset20.json"),
    ("paper's scene", "recommended/chain_weight3/s{s}_obstacles_obstacle_scene.json", "s{s}_obstacle_scene.json"),
    ("R with the cylinders", "recommended/chain_weight3/s{s}_obstacles_any_R_with_obstacles.json", "s{s}_any_R_with_obstacles.json"),
]


def cell(path: pathlib.Path) -> str:
    if not path.exists():
        return "-"
    r = json.loads(path.read_text())
    text = f"{r['successes']}/{r['episodes']}"
    if "obstacle_scene" in path.name or "with_obstacles" in path.name:
        text += f", collisions in {r['episodes_with_collision']}"
    return text


def main() -> None:
    print("| condition | seed 0: shipped | seed 0: calibration-trained | seed 1: shipped | seed 1: calibration-trained |")
    print("|---|---|---|---|---|")
    for label, shipped, trained in ROWS:
        cells = [c for s in (0, 1) for c in (cell(RESULTS / shipped.format(s=s)), cell(HERE / trained.format(s=s)))]
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
