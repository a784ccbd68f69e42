"""A demonstration rollout: the scripted grasp on a task, its reward terms printed, an MP4 written.

    python -m rs_panda_grasp.demo [--env PandaGraspCube] [--policy scripted|random|zero|limit_exit|CHECKPOINT]
                                  [--every 50] [-o runs/demo/PandaGraspCube.mp4] [--no-video]

Shows, step by step, what the reward pays for (every term of Eq. 1-7, unweighted, and the
weighted total), then renders the same rollout headless. The video's name (its suffix) and
``--every`` are checked before the rollout runs: a wrong one is one line and exit status 2.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

import rs_panda_grasp  # noqa: F401
from rs_panda_grasp.files import output_file, output_problem
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import count_argument, load, parse_env_options, seed_argument
from rs_panda_grasp.rewards import TERM_NAMES
from rs_panda_grasp.rollout import Step, run_episode

USAGE_EXIT = 2


def rollout_table(env_name: str, policy_spec: str, env_options: dict, every: int, seed: int) -> dict:
    """Run one episode, print the reward terms every ``every`` steps; return a summary."""
    env = make_task(env_name, {**env_options, "seed": seed})
    policy = load(policy_spec)
    short = {name: name.replace("reach_", "r.").replace("lift_", "l.").replace("gripper_", "g_") for name in TERM_NAMES}
    print(f"{'step':>4} {'phase':<5} {'dist':>6} {'height':>6} " + " ".join(f"{short[n]:>10}" for n in TERM_NAMES) + f" {'reward':>7}")
    terms_sum = dict.fromkeys(TERM_NAMES, 0.0)

    def show(step: Step) -> None:
        info = step.info
        for name, value in info["terms"].items():
            terms_sum[name] += value
        if step.t % every == 0 or step.done:
            row = " ".join(f"{info['terms'][n]:10.3f}" for n in TERM_NAMES)
            print(f"{step.t:4d} {info['phase']:<5} {info['distance']:6.3f} {info['object_height']:6.3f} {row} {step.reward:7.3f}")

    episode = run_episode(env, policy, on_step=show)
    env.close()
    total, success_steps = episode.ret, episode.success_steps
    print(f"episode return {total:.1f}, steps with success {success_steps}/{episode.steps}")
    return {"return": total, "success_steps": success_steps, "terms": terms_sum}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.demo", description=__doc__.split("\n")[0])
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("--env", default="PandaGraspCube", help="task name (default: PandaGraspCube)")
    parser.add_argument("--env-option", action="append", metavar="KEY=VALUE", help="task option, repeatable (YAML value)")
    parser.add_argument("--policy", default="scripted", help="scripted, random, zero, limit_exit or a checkpoint path")
    parser.add_argument("--every", type=count_argument, default=50, help="print the terms every N steps, N >= 1 (default 50)")
    parser.add_argument("--seed", type=seed_argument, default=0, help="the episode's seed (default 0; the nominal task draws nothing from it)")
    parser.add_argument("-o", "--output", type=output_file, help="video path, .mp4 or .gif (default runs/demo/<env>.mp4)")
    parser.add_argument("--no-video", action="store_true", help="only the table of reward terms, no video")
    args = parser.parse_args(argv)
    from rs_panda_grasp.video import VIDEO_SUFFIXES, record

    out = args.output or f"runs/demo/{args.env}.mp4"
    if args.no_video and args.output:
        print(f"error: -o {args.output} and --no-video together: give one", file=sys.stderr)
        return USAGE_EXIT
    if not args.no_video:
        bad_suffix = pathlib.Path(out).suffix.lower() not in VIDEO_SUFFIXES
        problem = f"a video name ends in one of {', '.join(VIDEO_SUFFIXES)}" if bad_suffix else output_problem(out)
        if problem:
            print(f"error: -o {out}: {problem}", file=sys.stderr)
            return USAGE_EXIT
    try:
        options = parse_env_options(args.env_option)
        summary = rollout_table(args.env, args.policy, options, args.every, args.seed)
        if not args.no_video:
            result = record(args.env, load(args.policy), out, options, seed=args.seed)
            print(f"wrote {result['path']} ({result['frames']} frames, {result['seconds']:.1f} s)")
    except (FileNotFoundError, ValueError, TypeError, RuntimeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return USAGE_EXIT
    return 0 if np.isfinite(summary["return"]) else 1


if __name__ == "__main__":
    sys.exit(main())
