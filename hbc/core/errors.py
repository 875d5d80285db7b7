class HbcError(Exception):
    """A user-facing error: bad input, named in one line."""


class ConfigError(HbcError):
    pass


class ProfileError(HbcError):
    pass


def no_gl_backend(error: BaseException) -> HbcError:
    """One line: the backend tried, why it failed (the first line of its error), and what works."""
    import os

    backend = os.environ.get("MUJOCO_GL") or "glfw"
    why = (str(error).strip().splitlines() or [type(error).__name__])[0][:200]
    return HbcError(f"no OpenGL backend for offscreen rendering (MUJOCO_GL={backend}: {why}); headless, "
                    "it needs Debian's libegl1 and libgl1-mesa-dri (MUJOCO_GL=egl) or libosmesa6 (MUJOCO_GL=osmesa)")
