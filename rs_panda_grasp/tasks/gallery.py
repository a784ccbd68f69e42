"""Render one offscreen picture per task and refresh the task table in ``docs/tasks.md``.

    MUJOCO_GL=egl python -m rs_panda_grasp.tasks.gallery [--docs docs]

Each picture is the scene at reset (320x240 PNG under ``docs/img/``), seen from robosuite's
``frontview`` camera moved closer to the table, so the object and the hand fill the frame.
Only the text between the ``tasks:begin`` and ``tasks:end`` markers of ``tasks.md`` is rewritten.
The docs folder, ``tasks.md`` and its markers are checked before anything is rendered (30 s of
pictures): a wrong ``--docs`` is one line and exit status 2, nothing written.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import sys

import numpy as np

BEGIN, END = "<!-- tasks:begin -->", "<!-- tasks:end -->"
USAGE_EXIT = 2
#: Camera placement for the pictures: in front of the table, to the right of the robot.
CAMERA_POS = np.array([1.0, -0.55, 1.35])
CAMERA_TARGET = np.array([-0.2, -0.05, 0.92])


def _aim(model, cam_id: int, pos: np.ndarray, target: np.ndarray) -> None:
    """Point a MuJoCo camera (looking along its -z axis, y up) from ``pos`` at ``target``."""
    import mujoco

    forward = (target - pos) / np.linalg.norm(target - pos)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([right, up, -forward]).flatten())
    model.cam_pos[cam_id] = pos
    model.cam_quat[cam_id] = quat


def render_task(name: str, width: int = 320, height: int = 240) -> np.ndarray:
    """The task's scene at reset as an upright RGB array."""
    import robosuite

    env = robosuite.make(name, robots="Panda", has_offscreen_renderer=True)
    try:
        env.reset()
        _aim(env.sim.model._model, env.sim.model.camera_name2id("frontview"), CAMERA_POS, CAMERA_TARGET)
        env.sim.forward()
        return np.ascontiguousarray(env.sim.render(width=width, height=height, camera_name="frontview")[::-1])
    finally:
        env.close()


def task_table(tasks: dict) -> str:
    """Markdown table: task, gymnasium id, description, picture."""
    rows = ["| task | gymnasium id | what | picture |", "|---|---|---|---|"]
    for name, cls in tasks.items():
        rows.append(f"| `{name}` | `rs_panda_grasp/{name}-v0` | {cls.description} | ![{name}](img/{name}.png) |")
    return "\n".join(rows)


def docs_problem(docs: pathlib.Path) -> str | None:
    """Why the gallery could not finish in ``docs`` (no folder, no ``tasks.md``, no markers, not writable), or None:
    asked before rendering, so a wrong folder costs nothing and leaves no pictures behind."""
    md, img = docs / "tasks.md", docs / "img"
    if not docs.is_dir():
        return f"--docs {docs}: {'not a folder' if docs.exists() else 'no such folder'} (give the folder holding tasks.md)"
    if not md.is_file():
        return f"--docs {docs}: no tasks.md there (the task table is rewritten in it)"
    try:
        text = md.read_text()
    except (OSError, UnicodeDecodeError) as error:
        return f"{md}: cannot be read ({error})"
    begin, end = text.find(BEGIN), text.find(END)
    if begin < 0 or end < begin:
        return f"{md} lacks the {BEGIN} ... {END} markers (in that order) around the task table"
    if img.exists() and not img.is_dir():
        return f"{img} is a file, not a folder (the pictures go there)"
    for path in (md, img if img.exists() else docs):
        if not os.access(path, os.W_OK):
            return f"{path} is not writable"
    return None


def main(argv: list[str] | None = None) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    import imageio.v2 as imageio

    from rs_panda_grasp.tasks import TASKS

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.tasks.gallery", description=__doc__.split("\n")[0])

    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("--docs", default="docs", help="docs folder holding tasks.md and img/ (default: docs)")
    args = parser.parse_args(argv)
    docs = pathlib.Path(args.docs)
    problem = docs_problem(docs)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return USAGE_EXIT
    (docs / "img").mkdir(exist_ok=True)
    for name in TASKS:
        imageio.imwrite(docs / "img" / f"{name}.png", render_task(name))
        print(f"wrote {docs / 'img' / f'{name}.png'}")
    md = docs / "tasks.md"
    text = md.read_text()
    block = f"{BEGIN}\n{task_table(TASKS)}\n{END}"
    md.write_text(re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: block, text, flags=re.S))
    print(f"updated {md}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
