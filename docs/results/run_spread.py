"""How much of the base recipes' run-to-run spread is the evaluation's own noise?

Reads the two cube rows (the 6 cm cube on R, the nominal cube with 2% joint noise; 200 episodes from q0,
seeds 424242-424441, the same starts for every run) of every base run recorded for seven recipes, and asks:
- do the runs differ by more than 200 binomial episodes would (a chi-square test of equal rates)?
- if every run were the pooled policy, how often would one meet both targets (>= 95% and >= 98%)?
- which starts fail in most runs (hard starts, not run noise)?

    python docs/results/run_spread.py        (from the repository root; prints the tables of docs/measurements.md; the recipes added after its run-spread section are in their own sections)
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from scipy.stats import binom, chi2

RESULTS = Path(__file__).resolve().parent
EPISODES = 200
#: Issue 8's base targets: the 6 cm cube on R >= 95%, the nominal cube with 2% joint noise >= 98%.
NEEDED = {"R": 190, "noise": 196}

#: (recipe, [(cube-on-R file, cube-with-noise file) per run]), relative to docs/results/.
RUNS: dict[str, list[tuple[str, str]]] = {
    "recommended.yaml": [(f"recommended/base_eval_mean_rounds4/s{k}_cube_R.json", f"recommended/base_eval_mean_rounds4/s{k}_cube_noise.json")
                         for k in range(4)]
    + [(f"recommended/rerun_2026-12-22/s{k}_base_cube_R.json", f"recommended/rerun_2026-12-22/s{k}_base_cube_noise.json") for k in (2, 4, 5, 6)],
    "blind-primitives": [("blind_primitives/base_cube_R.json", "blind_primitives/base_cube_noise.json")]
    + [(f"blind_primitives/seed_{k}_base_cube_R.json", f"blind_primitives/seed_{k}_base_cube_noise.json") for k in range(1, 7)],
    "primitives reading the orientation": [("primitives_cube2/base_cube_R.json", "primitives_cube2/base_cube_noise.json")]
    + [(f"primitives_cube2/seed_{k}_base_cube_R.json", f"primitives_cube2/seed_{k}_base_cube_noise.json") for k in range(1, 6)],
    "cube drawn twice": [("cube_share/base_cube_R.json", "cube_share/base_cube_noise.json")]
    + [(f"cube_share/seed_{k}_base_cube_R.json", f"cube_share/seed_{k}_base_cube_noise.json") for k in range(1, 4)],
    "blind to the object's orientation": [("no_object_orientation/base_cube_R.json", "no_object_orientation/base_cube_noise.json"),
                                          ("no_object_orientation/seed_1_base_cube_R.json", "no_object_orientation/seed_1_base_cube_noise.json")]
    + [(f"no_object_orientation/more_seeds/seed_{k}_base_cube_R.json", f"no_object_orientation/more_seeds/seed_{k}_base_cube_noise.json")
       for k in (2, 4, 5, 6)],
    "blind, the cube drawn twice (no primitives)": [("blind_cube2/base_cube_R.json", "blind_cube2/base_cube_noise.json")]
    + [(f"blind_cube2/seed_{k}_base_cube_R.json", f"blind_cube2/seed_{k}_base_cube_noise.json") for k in (1, 2, 3)],
    "revisiting failed starts": [(f"revisit_failures/seed_{k}_base_cube_R.json", f"revisit_failures/seed_{k}_base_cube_noise.json")
                                 for k in (2, 4, 5, 6)],
}


def outcomes(path: str) -> np.ndarray:
    """Per start (in seed order), 1 where the episode lifted."""
    record = json.loads((RESULTS / path).read_text())
    episodes = sorted(record["per_episode"], key=lambda e: e["seed"])
    assert len(episodes) == EPISODES and episodes[0]["seed"] == 424242, path
    return np.array([e["success"] for e in episodes], dtype=int)


def spread(counts: np.ndarray) -> tuple[float, float, float, float]:
    """Pooled rate, the runs' standard deviation, the binomial one at the pooled rate, the chi-square p of equal rates."""
    p = counts.sum() / (EPISODES * len(counts))
    binomial_sd = float(np.sqrt(EPISODES * p * (1 - p)))
    statistic = float(((counts - counts.mean()) ** 2).sum() / binomial_sd**2)
    return p, float(counts.std(ddof=1)), binomial_sd, float(chi2.sf(statistic, len(counts) - 1))


def main() -> None:
    print("| recipe | runs | row | lifts per run | pooled | runs' sd / binomial sd | equal rates, p | a pooled-policy run meets it | runs meeting it |")
    print("|---|---|---|---|---|---|---|---|---|")
    hard_rows = []
    for recipe, files in RUNS.items():
        rows = {"R": np.array([outcomes(r) for r, _ in files]), "noise": np.array([outcomes(n) for _, n in files])}
        both_expected, both_met = 1.0, np.ones(len(files), dtype=bool)
        for row, results in rows.items():
            counts = results.sum(axis=1)
            p, sd, binomial_sd, p_equal = spread(counts)
            expected = float(binom.sf(NEEDED[row] - 1, EPISODES, p))
            both_expected *= expected
            met = counts >= NEEDED[row]
            both_met &= met
            print(f"| {recipe} | {len(files)} | {row} | {' '.join(map(str, counts))} | {p:.2%} | {sd:.1f} / {binomial_sd:.1f} | "
                  f"{p_equal:.3f} | {expected:.0%} | {met.sum()} of {len(files)} |")
            misses = (1 - results).sum(axis=0)
            hard = misses > len(files) / 2
            hard_rows.append(f"| {recipe} | {row} | {int(misses.sum())} | {int((misses > 0).sum())} | {int(hard.sum())} | "
                             f"{misses[hard].sum() / max(misses.sum(), 1):.0%} |")
        print(f"| {recipe} | | both | | | | | {both_expected:.0%} (rows taken as independent) | {both_met.sum()} of {len(files)} |")
    print()
    print("| recipe | row | misses, all runs | distinct starts missed | starts missed by more than half the runs | their share of the misses |")
    print("|---|---|---|---|---|---|")
    print("\n".join(hard_rows))


if __name__ == "__main__":
    main()
