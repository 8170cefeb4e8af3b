"""Who answers the authoring questions: a person at the terminal, or an answers file.

Both go through the same :class:`Asker` calls, so a scripted session follows exactly the code
path of an interactive one.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Protocol

from paci_cli.errors import Diagnostic, UserError

Check = Callable[[str], str | None]
"""Returns an error message for a bad answer, or None."""


class Asker(Protocol):
    """Asks one question at a time."""

    def text(self, prompt: str, default: str = "", check: Check | None = None) -> str:
        """A free answer (checked by ``check``)."""
        ...

    def choice(self, prompt: str, choices: list[str], default: str | None = None) -> str:
        """One of ``choices``."""
        ...

    def say(self, message: str) -> None:
        """Tell the user something."""
        ...


class PromptAsker:
    """Questions at the terminal (questionary / prompt_toolkit); Ctrl-C raises."""

    def text(self, prompt: str, default: str = "", check: Check | None = None) -> str:
        """Ask, re-asking until ``check`` accepts."""
        import questionary

        def validate(answer: str) -> bool | str:
            problem = check(answer) if check is not None else None
            return True if problem is None else problem

        return str(questionary.text(prompt, default=default, validate=validate).unsafe_ask())

    def choice(self, prompt: str, choices: list[str], default: str | None = None) -> str:
        """Type one of the choices (tab completes)."""
        import questionary

        def validate(answer: str) -> bool | str:
            return True if answer in choices else "one of: " + ", ".join(choices)

        return str(
            questionary.autocomplete(
                f"{prompt} ({', '.join(choices)})",
                choices=choices,
                default=default or "",
                validate=validate,
            ).unsafe_ask()
        )

    def say(self, message: str) -> None:
        """Print."""
        print(message)


class AnswersAsker:
    """Answers from a file (a YAML list of strings), in the order the questions come."""

    def __init__(
        self,
        answers: list[str],
        source: str = "answers",
        lines: list[tuple[int, int]] | None = None,
    ) -> None:
        self.answers = list(answers)
        self.source = source
        self.lines = lines or [(k + 1, 1) for k in range(len(answers))]
        self.used = 0
        self.log: list[str] = []

    @classmethod
    def from_file(cls, path: Path) -> AnswersAsker:
        """Read an answers file."""
        from paci_cli.spec.yaml_loader import YamlLoadError, load_yaml_file

        try:
            data = load_yaml_file(path, str(path))
        except YamlLoadError as exc:
            raise UserError(f"{path}: invalid answers file", exc.diagnostics) from None
        if not isinstance(data, list):
            raise UserError(
                "bad answers file",
                [Diagnostic(str(path), 1, 1, "type", "an answers file is a YAML list of answers")],
            )
        from paci_cli.spec.yaml_loader import LocList

        marks = [(m.line, m.col) for m in data.item_marks] if isinstance(data, LocList) else None
        return cls(["" if a is None else str(a) for a in data], str(path), marks)

    def _bad(self, message: str) -> UserError:
        line, col = self.lines[self.used - 1]
        return UserError("bad answer", [Diagnostic(self.source, line, col, "value", message)])

    def _next(self, prompt: str) -> str:
        if self.used >= len(self.answers):
            raise UserError(
                "answers ran out",
                [Diagnostic(self.source, 0, 0, "value", f"no answer left for: {prompt}")],
            )
        answer = self.answers[self.used]
        self.used += 1
        return answer

    def text(self, prompt: str, default: str = "", check: Check | None = None) -> str:
        """The next answer (empty: the default); a bad one is an error."""
        answer = self._next(prompt) or default
        problem = check(answer) if check is not None else None
        if problem is not None:
            raise self._bad(f"answer {self.used} ({prompt}): {problem}")
        self.log.append(f"{prompt} {answer}")
        return answer

    def choice(self, prompt: str, choices: list[str], default: str | None = None) -> str:
        """The next answer, which must be one of the choices."""
        answer = self._next(prompt) or (default or "")
        if answer not in choices:
            raise self._bad(
                f"answer {self.used} ({prompt}): {answer!r} is not one of {', '.join(choices)}"
            )
        self.log.append(f"{prompt} {answer}")
        return answer

    def say(self, message: str) -> None:
        """Keep the message and show it on stderr (a script sees why a question came again)."""
        import sys

        self.log.append(message)
        print(message, file=sys.stderr)
