"""Who answers the authoring questions: a person at the terminal, or an answers file.

Both go through the same :class:`Asker` calls, so a scripted session follows exactly the code
path of an interactive one. Every answer is checked by the question's ``check`` before it is
used: at the terminal a bad answer is asked again, from an answers file it is an error located
at the answer's line and column.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

from paci_cli.errors import Diagnostic, UserError

Check = Callable[[str], str | None]
"""Returns an error message for a bad answer, or None."""

MAX_ANSWERS = 10_000
"""Most answers an answers file may hold."""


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
            problem = check(answer or default) if check is not None else None
            return True if problem is None else problem

        answer = str(questionary.text(prompt, default=default, validate=validate).unsafe_ask())
        return answer or default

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
    """Answers from a file (a YAML list of strings), in the order the questions come.

    Args:
        answers: the answers, as written.
        source: the file name put in diagnostics.
        lines: (line, column) of each answer in ``source`` (1-based).
    """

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
        """Read an answers file: a YAML list whose items are single answers (scalars).

        Raises:
            UserError: the file cannot be read, is not YAML, or is not a list of scalars.
        """
        import yaml

        from paci_cli.spec.yaml_loader import LocList, YamlLoadError, load_yaml_file

        display = str(path)
        try:
            data = load_yaml_file(path, display)
        except YamlLoadError as exc:
            raise UserError(f"{display}: invalid answers file", exc.diagnostics) from None
        if not isinstance(data, LocList):
            return _not_a_list(display, getattr(data, "mark", None))
        if len(data) > MAX_ANSWERS:
            raise UserError(
                "bad answers file",
                [
                    Diagnostic(
                        display, 1, 1, "value", f"more than {MAX_ANSWERS} answers in one file"
                    )
                ],
            )
        # The strict loader vouched for the file; the node graph gives each answer as written
        # (``yes`` stays ``yes``, ``0.10`` stays ``0.10``).
        node = yaml.compose(path.read_text(encoding="utf-8-sig"), Loader=yaml.SafeLoader)
        if not isinstance(node, yaml.SequenceNode):  # pragma: no cover - the loader said list
            return _not_a_list(display, data.mark)
        answers: list[str] = []
        marks: list[tuple[int, int]] = []
        for item, value, mark in zip(node.value, data, data.item_marks, strict=True):
            if not isinstance(item, yaml.ScalarNode):
                raise UserError(
                    "bad answers file",
                    [
                        Diagnostic(
                            display,
                            mark.line,
                            mark.col,
                            "type",
                            "an answer is one line of text, not a list or a mapping",
                            "quote it: '[1, 2]' or write the numbers separated by spaces",
                        )
                    ],
                )
            answers.append("" if value is None else str(item.value))
            marks.append((mark.line, mark.col))
        return cls(answers, display, marks)

    def _bad(self, message: str, code: str = "value", hint: str | None = None) -> UserError:
        line, col = self.lines[self.used - 1] if self.used else (1, 1)
        return UserError("bad answer", [Diagnostic(self.source, line, col, code, message, hint)])

    def _next(self, prompt: str) -> str:
        if self.used >= len(self.answers):
            line, col = self.lines[-1] if self.lines else (1, 1)
            raise UserError(
                "answers ran out",
                [
                    Diagnostic(
                        self.source,
                        line,
                        col,
                        "missing-field",
                        f"the answers end after answer {self.used}; no answer left for: {prompt}",
                        "add the missing answers at the end (an empty string takes the default)",
                    )
                ],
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
        from paci_cli.registry import did_you_mean

        answer = self._next(prompt) or (default or "")
        if answer not in choices:
            close = did_you_mean(answer, choices) if answer else None
            raise self._bad(
                f"answer {self.used} ({prompt}): {answer!r} is not one of {', '.join(choices)}",
                hint=f"did you mean '{close}'?" if close else None,
            )
        self.log.append(f"{prompt} {answer}")
        return answer

    def say(self, message: str) -> None:
        """Keep the message and show it on stderr (a script sees why a question came again)."""
        self.log.append(message)
        print(message, file=sys.stderr)


def _not_a_list(display: str, mark: object) -> AnswersAsker:
    line = getattr(mark, "line", 1)
    col = getattr(mark, "col", 1)
    raise UserError(
        "bad answers file",
        [
            Diagnostic(
                display,
                line,
                col,
                "type",
                "an answers file is a YAML list of answers",
                "write one answer per line: `- pick-and-place`",
            )
        ],
    )
