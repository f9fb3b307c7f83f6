"""Error types: bad input (exit code 2) and numerical trouble (detected, with a diagnostic)."""


class SceneError(Exception):
    """A scene file (or mesh file) is invalid: names the file, the key, the value and what was expected."""

    def __init__(self, file, key, value=None, expected="", message=None):
        self.file, self.key, self.value, self.expected = str(file), key, value, expected
        if message is None:
            message = f"{file}: key '{key}'"
            if value is not None:
                message += f" = {value!r}"
            if expected:
                message += f": expected {expected}"
        super().__init__(message)


class NumericalError(Exception):
    """The run went numerically wrong; the message names the step, the entity and the likely cause."""

    def __init__(self, message, step=None, entity=None, cause=None):
        self.step, self.entity, self.cause = step, entity, cause
        super().__init__(message)
