"""Offscreen video export: frame count, non-blank frames, GIF, clear errors."""

import imageio.v3 as iio
import numpy as np
import pytest

from rs_panda_grasp.policies import ScriptedPolicy, ZeroPolicy
from rs_panda_grasp.rendering import available_backends, render_error_hint
from rs_panda_grasp.video import main, record

pytestmark = pytest.mark.skipif(not available_backends(), reason="no EGL/OSMesa library for offscreen rendering")


def test_mp4_has_expected_frames_and_content(tmp_path):
    out = tmp_path / "grasp.mp4"
    result = record("PandaGraspCube", ScriptedPolicy(), out, {"horizon": 120}, width=160, height=120, frame_skip=10)
    assert result["frames"] == 13  # steps 0, 10, ..., 110, and the last one (119)
    frames = iio.imread(out)
    assert frames.shape == (13, 120, 160, 3)
    assert frames.std() > 10  # not a blank image
    assert np.abs(frames[-1].astype(float) - frames[0].astype(float)).mean() > 0.5  # the robot moved
    assert not list(tmp_path.glob(".*tmp*")), "temporary file left behind"


def test_gif_and_caption(tmp_path):
    out = tmp_path / "still.gif"
    result = record("PandaGraspCube", ZeroPolicy(), out, {"horizon": 20}, width=96, height=72, frame_skip=5)
    frames = iio.imread(out)
    assert result["frames"] == frames.shape[0] == 5  # steps 0, 5, 10, 15 and the last (19)
    # the caption box is drawn black in the top-left corner
    assert frames[0][8:12, 6:30].mean() < 60


def test_cli_errors_are_clear(tmp_path, capsys):
    assert main(["no/such/checkpoint", "-o", str(tmp_path / "x.mp4")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["zero", "--env", "PandaGraspCube", "-o", str(tmp_path / "x.avi")]) == 2
    assert "must end in .mp4 or .gif" in capsys.readouterr().err
    assert main(["zero", "--camera", "nope", "-o", str(tmp_path / "x.mp4")]) == 2
    assert "unknown camera 'nope'" in capsys.readouterr().err


def test_render_hint_names_packages():
    assert "libosmesa6" in render_error_hint(RuntimeError("x")) or "libegl1" in render_error_hint(RuntimeError("x"))
