"""Headless rendering: choose MUJOCO_GL before robosuite/MuJoCo are imported.

robosuite forces ``MUJOCO_GL=egl`` on Linux unless ``osmesa`` or ``glx`` is set. We keep an
explicit user setting; otherwise, with no display, we use EGL when its library is present
and fall back to OSMesa. When neither is installed, :func:`render_error_hint` names the
Debian packages to install.
"""

from __future__ import annotations

import ctypes.util
import os

EGL_PACKAGES = "libegl1 libegl-mesa0"
OSMESA_PACKAGES = "libosmesa6"


def available_backends() -> list[str]:
    """Headless GL backends whose libraries this machine has, best first."""
    found = []
    if ctypes.util.find_library("EGL"):
        found.append("egl")
    if ctypes.util.find_library("OSMesa"):
        found.append("osmesa")
    return found


def choose_gl_backend() -> str | None:
    """Set ``MUJOCO_GL`` if the user has not; returns the backend in effect (None: robosuite decides)."""
    if os.environ.get("MUJOCO_GL"):
        return os.environ["MUJOCO_GL"]
    backends = available_backends()
    if backends == ["osmesa"]:
        os.environ["MUJOCO_GL"] = "osmesa"
    elif backends:
        os.environ["MUJOCO_GL"] = backends[0]
    return os.environ.get("MUJOCO_GL")


def render_error_hint(error: BaseException) -> str:
    """A message for a failed offscreen render context, naming the missing system package."""
    backend = os.environ.get("MUJOCO_GL", "egl")
    have = available_backends()
    if not have:
        need = f"neither EGL nor OSMesa is installed: apt-get install {EGL_PACKAGES} (or {OSMESA_PACKAGES})"
    elif backend == "egl":
        need = f"EGL failed ({error}); try MUJOCO_GL=osmesa (apt-get install {OSMESA_PACKAGES})"
    else:
        need = f"{backend} failed ({error}); try MUJOCO_GL=egl (apt-get install {EGL_PACKAGES})"
    return f"offscreen rendering unavailable: {need}"
