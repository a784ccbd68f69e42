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
  # torch first: a bare requirement would pull a multi-GB CUDA build. 2.13.0 CPU lies on
  # this kind of machine's disk; elsewhere take PyTorch's CPU index.
  if ! .venv/bin/python -c "import torch" 2>/dev/null; then
    .venv/bin/pip install -q torch==2.13.0 2>/dev/null \
      || .venv/bin/pip install -q torch --index-url https://download.pytorch.org/whl/cpu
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
