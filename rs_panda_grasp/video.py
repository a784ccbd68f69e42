"""Offscreen video of a policy: robosuite's renderer, imageio to write MP4 or GIF.

    python -m rs_panda_grasp.video CHECKPOINT --env PandaGraspCube -o out.mp4
        [--env-option key=value ...] [--episodes 1] [--camera frontview]
        [--width 640] [--height 480] [--fps 25] [--frame-skip 10] [--seed 424242] [--no-caption] [--viewer]

CHECKPOINT is a training checkpoint (stage dir, ``final/``, ``step_N/`` or model.zip) or one
of ``scripted``, ``random``, ``zero``. With ``--env`` omitted, a checkpoint's own training
env and options are used (its training warm start, a front-end option, is not: the video shows
the task from its own start). Headless by default (``MUJOCO_GL`` chosen on import, see
:mod:`rs_panda_grasp.rendering`); ``--viewer`` uses robosuite's on-screen renderer.
The policy runs at 250 Hz; ``--frame-skip 10`` keeps every 10th step, so 25 fps is real time.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import time
from typing import Any

import numpy as np

import rs_panda_grasp  # noqa: F401  (chooses MUJOCO_GL, registers tasks)
from rs_panda_grasp.files import atomic_file, output_file
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import HELD_OUT_SEED, Policy, load, parse_env_options, seed_argument
from rs_panda_grasp.rendering import render_error_hint
from rs_panda_grasp.rollout import Step, run_episode


def caption(frame: np.ndarray, text: str, ok: bool) -> np.ndarray:
    """Burn a one-line caption (step, phase, success) into the frame's top-left corner."""
    import cv2

    out = np.ascontiguousarray(frame)
    scale = max(0.4, frame.shape[0] / 800)
    thickness = max(1, int(round(scale * 2)))
    (w, h), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, thickness)
    cv2.rectangle(out, (4, 4), (12 + w, 14 + h), (0, 0, 0), -1)
    colour = (80, 230, 80) if ok else (240, 240, 240)
    cv2.putText(out, text, (8, 8 + h), cv2.FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv2.LINE_AA)
    return out


VIDEO_SUFFIXES = (".gif", ".mp4", ".m4v", ".mov", ".mkv")


def _writer(path: pathlib.Path, fps: int):
    import imageio.v2 as imageio

    if path.suffix.lower() == ".gif":
        return imageio.get_writer(path, mode="I", duration=1000.0 / fps, loop=0)
    if path.suffix.lower() in VIDEO_SUFFIXES:
        return imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8)
    raise ValueError(f"output {path} must end in .mp4 or .gif")


def record(
    env_name: str,
    policy: Policy,
    path: str | pathlib.Path,
    env_options: dict | None = None,
    episodes: int = 1,
    camera: str = "frontview",
    width: int = 640,
    height: int = 480,
    fps: int = 25,
    frame_skip: int = 10,
    seed: int = HELD_OUT_SEED,
    show_caption: bool = True,
    max_steps: int | None = None,
) -> dict:
    """Roll out ``policy`` and write every ``frame_skip``-th frame; returns frame count, successes, timing.

    Arguments (output name, sizes, camera) are checked before an offscreen GL context is made, so
    their errors need no GL; a context that cannot be made raises ``RuntimeError`` with
    :func:`~rs_panda_grasp.rendering.render_error_hint`.
    """
    from robosuite.utils import binding_utils

    path = pathlib.Path(path)
    for name, value, least in (("frame_skip", frame_skip, 1), ("fps", fps, 1), ("episodes", episodes, 1), ("width", width, 16), ("height", height, 16)):
        if value < least:
            raise ValueError(f"{name} must be >= {least}, got {value}")
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise ValueError(f"output {path} must end in .mp4 or .gif")
    options = dict(env_options or {})
    options.update(has_offscreen_renderer=False, seed=seed)
    env = make_task(env_name, options)
    try:
        if camera not in env.sim.model.camera_names:
            raise ValueError(f"unknown camera {camera!r}; cameras: {', '.join(env.sim.model.camera_names)}")
        try:  # registers itself with env.sim; every reset then sets it up as robosuite's own would be
            binding_utils.MjRenderContextOffscreen(env.sim, device_id=env.render_gpu_device_id)
        except Exception as error:  # no GL context: name the missing package
            raise RuntimeError(render_error_hint(error)) from error
        env.has_offscreen_renderer = True
    except BaseException:
        env.close()
        raise
    path.parent.mkdir(parents=True, exist_ok=True)
    frames, successes, t0 = 0, [], time.perf_counter()

    def write_frame(episode: int, step: Step, writer: Any) -> None:
        nonlocal frames
        if step.t % frame_skip == 0 or step.done:
            try:
                frame = env.sim.render(width=width, height=height, camera_name=camera)[::-1]
            except Exception as error:  # no GL context: name the missing package
                raise RuntimeError(render_error_hint(error)) from error
            if show_caption:
                info = step.info
                text = f"ep {episode + 1} step {step.t + 1:3d}  {info['phase']}" + ("  SUCCESS" if info["success"] else "")
                frame = caption(frame, text, info["success"])
            writer.append_data(frame)
            frames += 1

    def write_video(tmp: pathlib.Path) -> None:
        writer = _writer(tmp, fps)
        try:
            for episode in range(episodes):
                result = run_episode(env, policy, seed + episode, max_steps=max_steps,
                                     on_step=lambda step: write_frame(episode, step, writer))
                successes.append(result.success)
        finally:
            writer.close()

    try:
        atomic_file(path, write_video)
    finally:
        env.close()
    return {"path": str(path), "frames": frames, "successes": successes, "seconds": time.perf_counter() - t0}


def view(env_name: str, policy: Policy, env_options: dict | None, episodes: int, seed: int, camera: str) -> None:
    """On-screen playback with robosuite's own viewer (needs a display)."""
    if not os.environ.get("DISPLAY") and sys.platform.startswith("linux"):
        raise RuntimeError("--viewer needs a display (DISPLAY is not set); write a video with -o instead")
    options = dict(env_options or {})
    options.update(has_renderer=True, render_camera=camera, seed=seed)
    env = make_task(env_name, options)
    for _ in range(episodes):
        run_episode(env, policy, robosuite_step=True, on_step=lambda step: env.render())
    env.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.video", description="Offscreen video of a policy.")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("checkpoint", help="checkpoint path, or scripted / teacher[:key=value,...] / random / zero / limit_exit")
    parser.add_argument("--env", help="task name (default: the checkpoint's training env)")
    parser.add_argument("--env-option", action="append", metavar="KEY=VALUE", help="task option, repeatable")
    parser.add_argument("-o", "--output", default="runs/videos/policy.mp4", type=output_file, help=".mp4 or .gif (default: runs/videos/policy.mp4, under the current folder)")
    parser.add_argument("--episodes", type=int, default=1, help="episodes, one after another in the file (default 1)")
    parser.add_argument("--camera", default="frontview", help="a camera of the scene (default frontview; e.g. agentview, birdview, sideview)")
    parser.add_argument("--width", type=int, default=640, help="pixels (default 640)")
    parser.add_argument("--height", type=int, default=480, help="pixels (default 480)")
    parser.add_argument("--fps", type=int, default=25, help="frames a second of the file (default 25)")
    parser.add_argument("--frame-skip", type=int, default=10, help="keep every N-th policy step (250 Hz)")
    parser.add_argument("--seed", type=seed_argument, default=HELD_OUT_SEED, help=f"episode i has seed SEED + i (default {HELD_OUT_SEED}, held out of training)")
    parser.add_argument("--no-caption", action="store_true", help="leave out the caption (step, phase, success) drawn on each frame")
    parser.add_argument("--viewer", action="store_true", help="on-screen robosuite viewer instead of a file")
    args = parser.parse_args(argv)
    try:
        policy = load(args.checkpoint)
        env_name = args.env or getattr(policy, "env_name", None) or "PandaGraspCube"
        options = dict(getattr(policy, "env_options", {}) if not args.env else {})
        options.update(parse_env_options(args.env_option))
        if args.viewer:
            view(env_name, policy, options, args.episodes, args.seed, args.camera)
            return 0
        result = record(
            env_name, policy, args.output, options, args.episodes, args.camera, args.width, args.height,
            args.fps, args.frame_skip, args.seed, not args.no_caption,
        )
    except (FileNotFoundError, ValueError, TypeError, RuntimeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(
        f"wrote {result['path']}: {result['frames']} frames, {args.episodes} episode(s), "
        f"success {sum(result['successes'])}/{len(result['successes'])}, {result['seconds']:.1f} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
