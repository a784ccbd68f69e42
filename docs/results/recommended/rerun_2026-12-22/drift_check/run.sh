#!/usr/bin/env bash
# Train config.yaml (DAgger's first two rounds of seed 2's base) at two commits on this machine and
# compare: the rounds' actor losses and the cloned policy's weights.
#   bash docs/results/recommended/rerun_2026-12-22/drift_check/run.sh [OLD [NEW]]   (default 7bf1d2b HEAD)
# The training process is killed once the clone is saved (checkpoints/step_0): PPO's rollout adds nothing here.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
python="$repo/.venv/bin/python"
work=$(mktemp -d)
for rev in "${1:-7bf1d2b}" "${2:-HEAD}"; do
  commit=$(git -C "$repo" rev-parse --short "$rev")
  git -C "$repo" worktree add -f -q "$work/$commit" "$commit"
  PYTHONPATH="$work/$commit" OMP_NUM_THREADS=1 "$python" -m rs_panda_grasp.curriculum "$here/config.yaml" \
    --runs-dir "$work/runs_$commit" --seed 2 --stages base --no-progress > "$work/$commit.log" 2>&1 &
  pid=$!
  until [ -f "$work/runs_$commit/drift/seed_2/base/checkpoints/step_0/model.zip" ]; do
    kill -0 $pid 2>/dev/null || { cat "$work/$commit.log"; exit 1; }
    sleep 5
  done
  kill $pid; wait $pid 2>/dev/null || true
  cp "$work/runs_$commit/drift/seed_2/base/pretrain.json" "$here/${commit}_pretrain.json"
  git -C "$repo" worktree remove --force "$work/$commit"
  echo "$commit: $(grep -o '"actor_loss": [0-9][0-9.e-]*' "$here/${commit}_pretrain.json" | tr '\n' ' ')"
done
"$python" - "$work" <<'PY'
import sys
from pathlib import Path
from stable_baselines3.common.save_util import load_from_zip_file
a, b = sorted(Path(sys.argv[1]).glob("runs_*/drift/seed_2/base/checkpoints/step_0/model.zip"))
pa, pb = (load_from_zip_file(p)[1]["policy"] for p in (a, b))
print(f"cloned policy, {len(pa)} tensors: max abs difference {max(float((pa[k] - pb[k]).abs().max()) for k in pa)}")
PY
