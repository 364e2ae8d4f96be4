"""The project's own exception types: every user-facing failure raises one of these."""


class OlsdError(Exception):
    """Base class: a message that says what was wrong and what to do."""


class DataFormatError(OlsdError, ValueError):
    """A file or message does not have the layout its format requires."""


class SpecError(OlsdError, ValueError):
    """An unknown preset, or arrays that do not match a scene spec."""


class OutputExistsError(OlsdError, FileExistsError):
    """An output path exists and would be overwritten without being asked to."""
