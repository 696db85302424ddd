"""Headless OpenGL for MuJoCo: choose a working ``MUJOCO_GL`` before mujoco is imported."""

from __future__ import annotations

import ctypes.util
import os
import sys

APT_HINT = ("no headless OpenGL found for MuJoCo: install Mesa with "
            "`apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0` (EGL) or "
            "`apt-get install libosmesa6` (OSMesa), or set MUJOCO_GL to a backend that works here")

# Library each backend loads, in the order tried: EGL is the faster of the two here.
_BACKENDS = (("egl", "EGL"), ("osmesa", "OSMesa"))


def choose_backend() -> str | None:
    """Set ``MUJOCO_GL`` to the first backend whose library is installed; the user's choice wins."""
    if "MUJOCO_GL" in os.environ or "mujoco" in sys.modules:
        return os.environ.get("MUJOCO_GL")
    for backend, library in _BACKENDS:
        if ctypes.util.find_library(library):
            os.environ["MUJOCO_GL"] = backend
            return backend
    return None


class RenderingUnavailable(RuntimeError):
    """MuJoCo could not open an offscreen OpenGL context."""
