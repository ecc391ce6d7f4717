"""Which OpenGL backend MuJoCo renders offscreen with, chosen before ``mujoco`` is imported.

MuJoCo's Python package reads ``MUJOCO_GL`` once, when it is first imported, and binds its
``GLContext`` to that backend for the life of the process. A headless machine has no window
system, so the default (GLFW) cannot open a context there; EGL (Mesa's software device, or a
GPU's) and OSMesa can. :func:`select_backend` therefore runs before ``import mujoco`` (the
package ``delkit.mujoco`` calls it first): it keeps a ``MUJOCO_GL`` the user set, and otherwise
sets ``egl`` when libEGL offers a device and ``osmesa`` when libOSMesa loads. It probes with
ctypes only, so importing ``delkit.mujoco`` for a run without rendering costs no GL context.

:func:`require_gl` is what rendering calls: it opens and frees a tiny context, and turns any
failure into :class:`GLBackendError`, whose message names ``MUJOCO_GL`` and the packages that
provide each backend.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
from typing import Optional

__all__ = ["GLBackendError", "select_backend", "require_gl", "egl_available", "osmesa_available"]

#: What to install for each backend, in the words of the error message (Debian and Ubuntu).
INSTALL_HINT = (
    "EGL (Debian/Ubuntu: `apt-get install libegl1 libegl-mesa0`, then MUJOCO_GL=egl) or "
    "OSMesa (`apt-get install libosmesa6`, then MUJOCO_GL=osmesa); MUJOCO_GL must be set "
    "before `mujoco` is first imported. Runs without rendering need no OpenGL."
)

_HEADLESS_BACKENDS = ("egl", "osmesa")
_checked: Optional[str] = None


class GLBackendError(RuntimeError):
    """MuJoCo cannot open an offscreen OpenGL context with the backend ``MUJOCO_GL`` names.

    ``backend`` is the value of ``MUJOCO_GL`` that was tried (``None`` when no headless backend
    was found to try).
    """

    def __init__(self, message: str, backend: Optional[str]) -> None:
        super().__init__(message)
        self.backend = backend


def egl_available() -> bool:
    """Whether libEGL loads and lists at least one device (what MuJoCo's EGL context needs).

    MuJoCo opens its EGL display on a device (``eglQueryDevicesEXT``), not on a window system,
    so a libEGL without that extension, or with no device, cannot serve it.
    """
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        egl = ctypes.CDLL(name)
    except OSError:
        return False
    get_proc = egl.eglGetProcAddress
    get_proc.restype = ctypes.c_void_p
    get_proc.argtypes = [ctypes.c_char_p]
    address = get_proc(b"eglQueryDevicesEXT")
    if not address:
        return False
    query = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(address)
    devices = (ctypes.c_void_p * 8)()
    count = ctypes.c_int(0)
    return bool(query(8, devices, ctypes.byref(count))) and count.value > 0


def osmesa_available() -> bool:
    """Whether libOSMesa loads and has the entry point MuJoCo's OSMesa context calls."""
    name = ctypes.util.find_library("OSMesa")
    if name is None:
        return False
    try:
        lib = ctypes.CDLL(name)
    except OSError:
        return False
    return hasattr(lib, "OSMesaCreateContextExt")


def select_backend() -> Optional[str]:
    """Set ``MUJOCO_GL`` for headless rendering unless the user set it; return its value.

    Order: the user's ``MUJOCO_GL`` as given; else ``egl`` when :func:`egl_available`; else
    ``osmesa`` when :func:`osmesa_available`; else ``None`` and the environment is left alone
    (physics works without GL; :func:`require_gl` reports what is missing). Calling it after
    ``mujoco`` was imported changes nothing MuJoCo uses; :func:`require_gl` says so.
    """
    chosen = os.environ.get("MUJOCO_GL", "").strip()
    if chosen:
        return chosen
    for backend, available in (("egl", egl_available), ("osmesa", osmesa_available)):
        if available():
            os.environ["MUJOCO_GL"] = backend
            return backend
    return None


def require_gl() -> str:
    """Check that MuJoCo can render offscreen here; return the backend (``MUJOCO_GL``) it uses.

    Renders one 16 × 16 frame of an empty model through ``mujoco.Renderer``. The answer is remembered
    for the process, since MuJoCo's backend cannot change once it is imported.

    Raises:
        GLBackendError: no headless backend was found, or the one ``MUJOCO_GL`` names fails;
            the message names ``MUJOCO_GL`` and what to install.
    """
    global _checked
    if _checked is not None:
        return _checked
    imported_before = "mujoco" in sys.modules
    backend = select_backend()
    if backend is None:
        raise GLBackendError(
            "MuJoCo cannot render offscreen here: MUJOCO_GL is unset and neither an EGL device "
            f"nor libOSMesa was found. Install {INSTALL_HINT}",
            None,
        )
    try:
        import mujoco  # An unknown MUJOCO_GL fails here already.

        # A context alone proves little (GLFW hands one out without a display and fails later),
        # so this draws one frame of an empty model, which is what a recorder does.
        model = mujoco.MjModel.from_xml_string("<mujoco/>")
        renderer = mujoco.Renderer(model, 16, 16)
        try:
            renderer.update_scene(mujoco.MjData(model))
            renderer.render()
        finally:
            renderer.close()
    except Exception as error:  # MuJoCo raises ImportError, RuntimeError or its FatalError.
        late = (
            " (`mujoco` was imported before delkit chose a backend, so it may have bound "
            "another one: set MUJOCO_GL in the environment)"
            if imported_before
            else ""
        )
        raise GLBackendError(
            f"MuJoCo cannot open an offscreen OpenGL context with MUJOCO_GL={backend!r}{late}: "
            f"{type(error).__name__}: {str(error).rstrip('.')}. Headless rendering needs {INSTALL_HINT}",
            backend,
        ) from error
    _checked = backend
    return backend
