#!/usr/bin/env bash
# The README's "Real-robot check": each shipped stage exported, then run at 1 kHz physics with raw and
# rate-limited references, 10 episodes on its own training distribution (seeds 424242-424251).
# Usage: bash docs/results/recommended/deploy/run.sh   (from the repository root; ~10 min on one core)
set -euo pipefail
out=docs/results/recommended/deploy
tmp=$(mktemp -d)
for stage in base redundancy smoothing obstacles; do
  .venv/bin/python -m rs_panda_grasp.export "runs/recommended/$stage" -o "$tmp/$stage.onnx"
  .venv/bin/python -m rs_panda_grasp.deploy_check "$tmp/$stage.onnx" --episodes 10 --json "$out/$stage.json" > "$out/$stage.txt" || true
  .venv/bin/python -m rs_panda_grasp.deploy_check "$tmp/$stage.onnx" --episodes 10 --rate-limit --json "$out/${stage}_limited.json" > "$out/${stage}_limited.txt" || true
done
