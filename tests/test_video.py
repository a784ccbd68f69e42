"""Offscreen video export: frame count, non-blank frames, GIF, clear errors.

Tests that render take the ``offscreen_gl`` fixture (conftest.py): without a GL context they fail
with the render hint. The argument errors need no GL and always run.
"""

import imageio.v3 as iio
import numpy as np
import pytest
import robosuite.environments.base
from robosuite.utils import binding_utils

from rs_panda_grasp.policies import ScriptedPolicy, ZeroPolicy
from rs_panda_grasp.rendering import render_error_hint
from rs_panda_grasp.video import main, record


def test_mp4_has_expected_frames_and_content(offscreen_gl, tmp_path):
    out = tmp_path / "grasp.mp4"
    result = record("PandaGraspCube", ScriptedPolicy(), out, {"horizon": 120}, width=160, height=120, frame_skip=10)
    assert result["frames"] == 13  # steps 0, 10, ..., 110, and the last one (119)
    frames = iio.imread(out)
    assert frames.shape == (13, 120, 160, 3)
    assert frames.std() > 10  # not a blank image
    assert np.abs(frames[-1].astype(float) - frames[0].astype(float)).mean() > 0.5  # the robot moved
    assert not list(tmp_path.glob(".*tmp*")), "temporary file left behind"


def test_gif_and_caption(offscreen_gl, tmp_path):
    out = tmp_path / "still.gif"
    result = record("PandaGraspCube", ZeroPolicy(), out, {"horizon": 20}, width=96, height=72, frame_skip=5)
    frames = iio.imread(out)
    assert result["frames"] == frames.shape[0] == 5  # steps 0, 5, 10, 15 and the last (19)
    # the caption box is drawn black in the top-left corner
    assert frames[0][8:12, 6:30].mean() < 60


@pytest.fixture
def no_gl(monkeypatch):
    """This process as on a machine where no offscreen GL context can be made."""

    class NoContext:
        def __init__(self, *args, **kwargs):
            raise RuntimeError("gladLoadGL error")

    monkeypatch.setattr(binding_utils, "MjRenderContextOffscreen", NoContext)
    monkeypatch.setattr(robosuite.environments.base, "MjRenderContextOffscreen", NoContext)


def test_cli_errors_are_clear_and_need_no_gl(no_gl, tmp_path, capsys):
    assert main(["no/such/checkpoint", "-o", str(tmp_path / "x.mp4")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["zero", "--env", "PandaGraspCube", "-o", str(tmp_path / "x.avi")]) == 2
    assert "must end in .mp4 or .gif" in capsys.readouterr().err
    assert main(["zero", "--camera", "nope", "-o", str(tmp_path / "x.mp4")]) == 2
    assert "unknown camera 'nope'" in capsys.readouterr().err
    assert main(["zero", "--width", "8", "-o", str(tmp_path / "x.mp4")]) == 2  # the bad one named
    assert "width must be >= 16, got 8" in capsys.readouterr().err
    assert main(["zero", "--env-option", "horizon=0", "-o", str(tmp_path / "x.mp4")]) == 2  # not an empty file
    assert "horizon must be" in capsys.readouterr().err
    # good arguments, but no GL: the render hint, and nothing written
    assert main(["zero", "--env-option", "horizon=5", "-o", str(tmp_path / "x.mp4")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: offscreen rendering unavailable: ") and "gladLoadGL error" in err
    assert not list(tmp_path.iterdir())


def test_render_hint_names_packages():
    assert "libosmesa6" in render_error_hint(RuntimeError("x")) or "libegl1" in render_error_hint(RuntimeError("x"))
