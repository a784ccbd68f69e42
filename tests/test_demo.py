"""The demonstration rollout's command line: bad arguments refused before the rollout, the table printed."""

from __future__ import annotations

import pytest

from rs_panda_grasp import demo


@pytest.fixture
def no_rollout(monkeypatch):
    monkeypatch.setattr(demo, "rollout_table", lambda *a, **k: pytest.fail("the rollout ran before refusing the arguments"))


@pytest.mark.parametrize("name", ["demo.avi", "demo", "demo.MP4.txt"])
def test_a_video_name_without_a_video_suffix_is_refused_before_the_rollout(tmp_path, capsys, no_rollout, name):
    out = tmp_path / name
    assert demo.main(["-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: -o {out}: a video name ends in one of .gif, .mp4, .m4v, .mov, .mkv"
    assert not out.exists()


def test_output_with_no_video_is_refused(tmp_path, capsys, no_rollout):
    assert demo.main(["-o", str(tmp_path / "d.mp4"), "--no-video"]) == 2
    assert "--no-video together" in capsys.readouterr().err


@pytest.mark.parametrize("every", ["0", "-3", "two"])
def test_every_below_one_is_refused(capsys, no_rollout, every):
    with pytest.raises(SystemExit) as exit_info:
        demo.main(["--every", every, "--no-video"])
    assert exit_info.value.code == 2
    assert "argument --every: a count is a whole number >= 1" in capsys.readouterr().err


def test_the_table_prints_every_nth_step_and_the_last(capsys):
    assert demo.main(["--no-video", "--every", "7", "--env-option", "horizon=20"]) == 0
    lines = capsys.readouterr().out.splitlines()
    steps = [int(line.split()[0]) for line in lines[1:] if line.split() and line.split()[0].isdigit()]
    assert steps[:3] == [0, 7, 14] and steps[-1] == 19 and lines[-1].startswith("episode return")
