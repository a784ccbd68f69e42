#!/usr/bin/env bash
# Idempotent setup: a virtual environment in .venv with the CPU build of torch and this
# package (editable, with the test and sbx extras), plus a headless GL library for offscreen video.
set -euo pipefail
cd "$(dirname "$0")"
PY="${PYTHON:-python3}"
[ -x .venv/bin/python ] || "$PY" -m venv .venv
STAMP=.venv/.rs_panda_grasp-setup
HASH="$(cat setup.cfg pyproject.toml setup.sh | sha256sum | cut -d' ' -f1)"
if [ ! -f "$STAMP" ] || [ "$(cat "$STAMP")" != "$HASH" ]; then
  # torch first, from PyTorch's CPU index: PyPI's Linux wheel is the multi-GB CUDA build. Offline
  # (this kind of machine keeps 2.13.0 CPU on disk, found through pip's find-links) the configured
  # index serves it; an unreachable CPU index fails fast and falls back to that.
  if ! .venv/bin/python -c "import torch" 2>/dev/null; then
    .venv/bin/pip install -q --retries 0 --timeout 10 torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu 2>/dev/null \
      || .venv/bin/pip install -q torch==2.13.0
  fi
  .venv/bin/pip install -q -e ".[test,sbx]"   # sbx: SAC on JAX, which tests/test_sac_sbx.py covers
  echo "$HASH" > "$STAMP"
fi
# Headless rendering needs EGL (libegl1 libegl-mesa0) or OSMesa (libosmesa6).
if ! ldconfig -p 2>/dev/null | grep -qE "libEGL\.so|libOSMesa\.so"; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    apt-get install -y -q libosmesa6 >/dev/null || apt-get update -q >/dev/null && apt-get install -y -q libosmesa6 >/dev/null
  else
    echo "warning: no EGL or OSMesa library found; install libegl1 libegl-mesa0 or libosmesa6 for videos" >&2
  fi
fi
