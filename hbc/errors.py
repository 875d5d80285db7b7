class HbcError(Exception):
    """A user-facing error: bad input, named in one line."""


class ConfigError(HbcError):
    pass


class ProfileError(HbcError):
    pass
