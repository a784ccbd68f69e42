"""The scripted teacher computes what it computed when its actions were recorded.

``tests/data/teacher_actions.npz`` was recorded by ``tests/record_teacher_actions.py`` before the
teacher's per-step work was cut (2026-12-16): the same seeded episodes, the teacher acting, must
give the same actions, for every recorded teacher (the stateful script, the stateless teachers of
configs/recommended.yaml's stages, the limit-clamped and null-space variants): bit for bit on the
CPU they were recorded on, and within the tolerances below on another (OpenBLAS's kernels are per CPU).

Both recording and replay hold numpy's BLAS to one thread (``rs_panda_grasp.threads``, as training
and evaluation do): OpenBLAS's threaded kernels round the teacher's small solves differently (~1e-14
a step), which the closed loop amplifies to ~1e-5 within 400 steps. The last test shows that.
"""

from __future__ import annotations

import numpy as np
import pytest
from record_teacher_actions import PATH, TEACHERS, teacher_actions
from threadpoolctl import threadpool_info, threadpool_limits

from rs_panda_grasp.threads import single_blas_thread

RECORDED = np.load(PATH)
EPISODES = [(name, seed) for name, (_, seeds, _, _) in TEACHERS.items() for seed in seeds]


#: Steps over which a replay on another CPU must still agree to 1e-9 (before the closed loop amplifies).
EARLY_STEPS = 100
#: Across CPUs even one BLAS thread differs: OpenBLAS picks its kernels per CPU, and their ~1e-14
#: per-step rounding differences grow to at most 2.7e-5 over these 400-step episodes (measured on the
#: 2026-12-17 machine against a recording made on another). A changed gain or branch of the teacher
#: changes its actions by orders of magnitude more.
ACROSS_CPUS = 1e-4


@pytest.mark.parametrize(("name", "seed"), EPISODES)
def test_teacher_reproduces_recorded_actions(name, seed):
    """Bit for bit on the CPU the recording was made on; to 1e-9 early and 1e-4 over the episode on any other."""
    with single_blas_thread():
        now = teacher_actions(name, seed)
    recorded = RECORDED[f"{name}/{seed}"]
    assert now.shape == recorded.shape, f"{name} seed {seed}"
    if np.array_equal(now, recorded):
        return
    np.testing.assert_allclose(now[:EARLY_STEPS], recorded[:EARLY_STEPS], rtol=0, atol=1e-9, err_msg=f"{name} seed {seed}")
    np.testing.assert_allclose(now, recorded, rtol=0, atol=ACROSS_CPUS, err_msg=f"{name} seed {seed}")


def test_recorded_teachers_grasp_and_move_every_joint():
    """The reference is not trivial: every teacher closes the gripper and every arm joint moves."""
    for name, seed in EPISODES:
        actions = RECORDED[f"{name}/{seed}"]
        assert (actions[:, 7] == 1.0).any(), (name, seed)
        assert (np.ptp(actions[:, :7], axis=0) > 0.01).all(), (name, seed)


def test_blas_threads_are_why_the_limit_exists():
    """With two BLAS threads (where the machine has two cores) the same episode drifts off the recording."""
    blas = [pool for pool in threadpool_info() if pool["user_api"] == "blas"]
    if not blas or blas[0]["internal_api"] != "openblas":
        pytest.skip("the recorded drift is OpenBLAS's")
    with threadpool_limits(limits=2, user_api="blas"):
        if max(pool["num_threads"] for pool in threadpool_info() if pool["internal_api"] == "openblas") < 2:
            pytest.skip("one core: OpenBLAS runs one thread whatever the limit")
        drifted = [not np.array_equal(teacher_actions(name, seed), RECORDED[f"{name}/{seed}"]) for name, seed in EPISODES[:3]]
    assert any(drifted)
