"""The README's Python example runs as printed and says what the README says it prints."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def python_blocks(markdown: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", markdown, flags=re.S)


def test_shipped_policy_example_runs_and_lifts() -> None:
    readme = (ROOT / "README.md").read_text()
    blocks = [b for b in python_blocks(readme) if "from rs_panda_grasp.policies import load" in b]
    assert len(blocks) == 1, "README should hold one example that loads a shipped policy"
    claimed = re.search(r"it prints\s+`([^`]+)`", readme)
    assert claimed, "README should say what the example prints"
    result = subprocess.run(
        [sys.executable, "-c", blocks[0]], cwd=ROOT, capture_output=True, text=True, timeout=600,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.strip().splitlines()[-1] == " ".join(claimed.group(1).split())
