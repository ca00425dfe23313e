"""One error hierarchy for the whole library.

Every module raises a subclass of :class:`TampError`; the CLI catches exactly that base
class and prints a one-line message, so bad input never shows a traceback.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path


class TampError(Exception):
    """Base class of every error raised on purpose by tamp_mj."""


class PositionedError(TampError):
    """An error tied to a place in an input file (file, line, optional column/element)."""

    def __init__(
        self,
        message: str,
        *,
        path: str | Path | None = None,
        line: int | None = None,
        column: int | None = None,
        element: str | None = None,
    ) -> None:
        self.message = message
        self.path = str(path) if path is not None else None
        self.line = line
        self.column = column
        self.element = element
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = self.path or "<input>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        if self.element:
            where += f": <{self.element}>"
        return f"{where}: {self.message}"


class PddlError(PositionedError):
    """Syntax or semantic error in a PDDL domain or problem (file, line, column)."""


class ConfigError(PositionedError):
    """Error in a TAMP configuration, control file or task file (file, line, element)."""


class ModelError(TampError):
    """A MuJoCo scene failed to load, or a name is not in the model."""


class UnknownNameError(ModelError):
    """A name (robot, object, joint, planner...) that does not exist; lists the valid ones."""

    def __init__(self, kind: str, name: str, valid: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.valid = sorted(valid)
        super().__init__(f"unknown {kind} {name!r}; valid: {', '.join(self.valid) or '(none)'}")


class RenderError(TampError):
    """No off-screen OpenGL backend works; the message says what to install."""


class OutputExistsError(TampError):
    """Refusing to overwrite a user's existing output."""
