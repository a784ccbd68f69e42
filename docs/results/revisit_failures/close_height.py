"""How a base holds the nominal cube (2% joint noise) when it lifts it: at the first step the gripper command turns
positive, the grip site's height above the cube's centre and whether both pads touch the cube 20 steps later; at the
step the cube first rises 2 cm, the grip site's distance to its centre and whether both pads touch it.

    python docs/results/revisit_failures/close_height.py STAGE_DIR [EPISODES]

200 episodes from q0, seeds 424242+ (the nominal-cube row's), the deterministic policy.
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode

SETTLE = 20  # steps after the close starts at which the grasp is read
RISE = 0.02  # m above its rest: the lift has begun


def main(stage_dir: str, episodes: int) -> None:
    env = make_task("PandaGraspCube", {"joint_noise": 0.02})
    policy = policies.load(stage_dir)
    rows = []
    for seed in range(424242, 424242 + episodes):
        gripper, seen, heights, distance = [], [], [], []

        class Acting:
            def reset(self, e):
                policy.reset(e)

            def __call__(self, obs):
                a = policy(obs)
                gripper.append(a[7])
                return a

        def record(step):
            d = env._mj_data
            seen.append((d.site_xpos[env._grip_site][2] - d.xpos[env._object_body][2], step.info["grasped"]))
            heights.append(step.info["object_height"])
            distance.append(step.info["distance"])

        episode = run_episode(env, Acting(), seed, on_step=record)
        close = next((t for t, g in enumerate(gripper) if g > 0), None)
        if close is None:
            rows.append((seed, episode.success, np.nan, False, np.nan, False))
            continue
        later = seen[min(close + SETTLE, len(seen) - 1)]
        rise = next((t for t, h in enumerate(heights) if h > RISE), None)
        at_rise = (np.nan, False) if rise is None else (distance[rise], seen[rise][1])
        rows.append((seed, episode.success, seen[close][0], later[1], *at_rise))
    ok = np.array([r[1] for r in rows])
    height = np.array([r[2] for r in rows])
    pads = np.array([r[3] for r in rows])
    rise_d = np.array([r[4] for r in rows], dtype=float)
    rise_pads = np.array([r[5] for r in rows])
    for name, mask in (("lifted", ok), ("missed", ~ok)):
        h = height[mask]
        print(f"{name}: {mask.sum()} episodes, grip site above the cube's centre at the close {np.nanmean(h) * 100:.2f} cm "
              f"(median {np.nanmedian(h) * 100:.2f}, 90th percentile {np.nanpercentile(h, 90) * 100:.2f}), "
              f"both pads on it {SETTLE} steps later in {pads[mask].mean():.0%}; at a {RISE * 100:.0f} cm rise "
              f"({np.isfinite(rise_d[mask]).sum()} episodes) grip site {np.nanmean(rise_d[mask]) * 100:.2f} cm from the centre "
              f"(90th percentile {np.nanpercentile(rise_d[mask], 90) * 100:.2f}), both pads on it in {rise_pads[mask & np.isfinite(rise_d)].mean():.0%}")
    high = height > 0.02
    print(f"closes more than 2 cm above the centre: {high.sum()} episodes, {ok[high].sum()} of them lifted")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 200)
