class HbcError(Exception):
    """A user-facing error: bad input, named in one line."""


class ConfigError(HbcError):
    pass


class ProfileError(HbcError):
    pass


def no_gl_backend(error: BaseException) -> HbcError:
    import os

    return HbcError(f"no OpenGL backend for offscreen rendering (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')}): "
                    "install Debian's libegl1 and libgl1-mesa-dri and use MUJOCO_GL=egl, or libosmesa6 and "
                    f"MUJOCO_GL=osmesa ({type(error).__name__}: {error})")
