"""The dynamics-training tables: lifts on R (any object, 200 episodes, seeds 424242-424441) for the shipped
smoothing stages, the friction-trained ones (configs/recommended_friction.yaml) and the friction-and-mass-trained
ones (configs/recommended_dynamics.yaml, runs/recommended_dynamics/); each cell gives the lifts, then the
weakest object's. First the unknown cell (friction x0.1-1 and mass x0.5-4 drawn per episode, the training
ranges) with the lifts per friction and per mass bin; then the stress test's conditions; then the smoothness.

    python docs/results/dynamics/combine.py      (reads the JSON beside it and docs/results/friction/'s)
"""

import importlib.util
import json
import pathlib

HERE = pathlib.Path(__file__).parent
_spec = importlib.util.spec_from_file_location("friction_combine", HERE.parent / "friction" / "combine.py")
friction = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(friction)
cell = friction.cell

POLICIES = [("shipped", "shipped"), ("friction", "friction-trained"), ("dynamics", "friction-and-mass-trained")]
#: the stress table's rows with this folder's file names for the new stages
STRESS_FILES = {"none": "dynamics_s{seed}_none.json", "f03": "dynamics_s{seed}_f03.json", "f01": "dynamics_s{seed}_f01.json"}


def stress_path(kind, seed, key):
    if kind != "dynamics":
        return friction.stress_path(f"{kind} s{seed}", key)
    name = STRESS_FILES.get(key)
    return HERE / (name.format(seed=seed) if name else f"stress_s{seed}/{key}.json")


def bins(result, table):
    rows = (result or {}).get(table) or {}
    return ", ".join(f"{name} {row['successes']}/{row['episodes']}" for name, row in rows.items()) or "-"


#: The objects' masses in the model, kg (body_subtreemass of each candidate's root in PandaGraspAnyObject).
OBJECT_MASS = {"cube": 0.216, "small_cube": 0.064, "cylinder": 0.0848, "screwdriver": 0.1165}
#: robosuite's Panda gripper: each finger's position actuator is force-limited to 20 N (panda_gripper.xml,
#: actuator forcerange); the pads' sliding friction is 2.0, the objects' 1.0, and MuJoCo takes the larger.
FINGER_FORCE_N, PAD_FRICTION, GRAVITY = 20.0, 2.0, 9.81
MARGIN_EDGES = (4.0, 8.0, 16.0)


def grip_margin(episode):
    """How many times over the two fingers' friction can carry the object's weight (static, centred grip)."""
    hold = 2 * FINGER_FORCE_N * PAD_FRICTION * episode["grasp_friction_scale"]
    return hold / (episode["object_mass_scale"] * OBJECT_MASS[episode["object"]] * GRAVITY)


def margin_table():
    names = ("< 4", "4-8", "8-16", ">= 16")
    print("| policy | seed | " + " | ".join(f"grip margin {n}" for n in names) + " |")
    print("|---|---|" + "---|" * len(names))
    rows = [("smoothing teacher", "-", HERE / "teacher_dyn.json")]
    rows += [(label, seed, HERE / f"{kind}_s{seed}_dyn.json") for seed in (0, 1) for kind, label in POLICIES]
    for label, seed, path in rows:
        if not path.exists():
            continue
        counts = [[0, 0] for _ in names]
        for e in json.loads(path.read_text())["per_episode"]:
            m = grip_margin(e)
            row = counts[sum(m >= edge for edge in MARGIN_EDGES)]
            row[0] += int(e["success"])
            row[1] += 1
        print(f"| {label} | {seed} | " + " | ".join(f"{k}/{n}" for k, n in counts) + " |")


def joint_table():
    """Lifts by friction bin and mass bin together, each kind of policy's two seeds pooled (400 episodes)."""
    f_names, m_names = ("<0.2", "0.2-0.5", ">=0.5"), ("<1", "1-2", ">=2")
    print("| policy | " + " | ".join(f"friction {f}, mass {m}" for f in f_names for m in m_names) + " |")
    print("|---|" + "---|" * 9)
    rows = [("smoothing teacher (200)", [HERE / "teacher_dyn.json"])]
    rows += [(f"{label} (both seeds, 400)", [HERE / f"{kind}_s{seed}_dyn.json" for seed in (0, 1)]) for kind, label in POLICIES]
    for label, paths in rows:
        counts = {(f, m): [0, 0] for f in f_names for m in m_names}
        for path in paths:
            for e in json.loads(path.read_text())["per_episode"]:
                f, m = e["grasp_friction_scale"], e["object_mass_scale"]
                key = (f_names[(f >= 0.2) + (f >= 0.5)], m_names[(m >= 1) + (m >= 2)])
                counts[key][0] += int(e["success"])
                counts[key][1] += 1
        print(f"| {label} | " + " | ".join(f"{k}/{n}" for k, n in counts.values()) + " |")


def unknown_cell_table():
    print("| policy | seed | friction x0.1-1, mass x0.5-4 per episode | by friction | by mass |")
    print("|---|---|---|---|---|")
    text, result = cell(HERE / "teacher_dyn.json")
    print(f"| the smoothing stages' teacher | - | {text} | {bins(result, 'per_friction')} | {bins(result, 'per_mass')} |")
    for seed in (0, 1):
        for kind, label in POLICIES:
            text, result = cell(HERE / f"{kind}_s{seed}_dyn.json")
            print(f"| {label} | {seed} | {text} | {bins(result, 'per_friction')} | {bins(result, 'per_mass')} |")


def stress_table():
    header = [f"seed {seed}: {label}" for seed in (0, 1) for _, label in POLICIES]
    print("| condition | perturbation | " + " | ".join(header) + " |")
    print("|---|---|" + "---|" * len(header))
    for name, perturbation, key in friction.STRESS_ROWS:
        cells = [cell(stress_path(kind, seed, key))[0] for seed in (0, 1) for kind, _ in POLICIES]
        print(f"| {name} | {perturbation} | " + " | ".join(cells) + " |")


def smoothness_table():
    print("| policy | seed | mean abs(qddot), torque smoothness: share of the base's | joint-limit band |")
    print("|---|---|---|---|")
    for seed in (0, 1):
        _, r = cell(HERE / f"dynamics_s{seed}_none.json")
        if r is None:
            continue
        s = f"s{seed}"
        print(f"| friction-and-mass-trained | {seed} | {100 * r['mean_abs_qacc'] / friction.BASE_QACC[s]:.1f}%, "
              f"{100 * r['torque_smoothness'] / friction.BASE_TORQUE[s]:.1f}% | {r['joint_limit_step_percent']:.1f}% |")


def main():
    unknown_cell_table()
    print()
    margin_table()
    print()
    joint_table()
    print()
    stress_table()
    print()
    smoothness_table()


if __name__ == "__main__":
    main()
