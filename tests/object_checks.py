"""Checks shared by the scenes' object tests (test_novel_objects.py, test_primitives.py)."""

from __future__ import annotations

import numpy as np
import pytest


def assert_rests_where_it_starts(env, height: float) -> None:
    """The object's centre starts half its height above the table, and 100 steps of an open, still hand move it
    by less than 0.1 mm sideways (nothing rolls or slides off by itself) and 2 mm in height (it settles into the
    contact, as the Table 1 objects do)."""
    d, body = env._mj_data, env._object_body
    start = d.xpos[body].copy()
    assert start[2] - env.table_top_z == pytest.approx(height / 2, abs=1e-9)
    hold = np.zeros(8)
    hold[7] = -1.0
    for _ in range(100):
        env.step_vector(hold)
    moved = d.xpos[body] - start
    assert np.abs(moved[:2]).max() < 1e-4, moved
    assert abs(moved[2]) < 2e-3, moved
