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


def offscreen_problem() -> str | None:
    """Why this process cannot render offscreen (the :func:`render_error_hint`), or None if it can.

    Makes robosuite's offscreen context on a one-sphere scene and renders a 16 x 16 frame: the
    same path the tasks, video and the gym env's ``rgb_array`` mode take.
    """
    try:
        from robosuite.utils.binding_utils import MjRenderContextOffscreen, MjSim

        sim = MjSim.from_xml_string(
            "<mujoco><worldbody><light pos='0 0 1'/><geom type='sphere' size='0.1'/>"
            "<camera name='probe' pos='0 -1 0' xyaxes='1 0 0 0 0 1'/></worldbody></mujoco>"
        )
        MjRenderContextOffscreen(sim, device_id=-1)
        frame = sim.render(width=16, height=16, camera_name="probe")
        if frame.shape != (16, 16, 3):
            raise RuntimeError(f"a 16 x 16 render came back with shape {frame.shape}")
    except Exception as error:
        return render_error_hint(error)
    return None
