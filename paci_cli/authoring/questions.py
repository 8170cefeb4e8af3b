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
from typing import Any, Protocol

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

        # checked on Enter only: some checks read files or load a robot model
        question = questionary.text(
            prompt, default=default, validate=validate, validate_while_typing=False
        )
        answer = str(question.unsafe_ask())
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
                validate_while_typing=False,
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

        The file is composed, not constructed: each answer is taken as written (``yes`` stays
        ``yes``, ``0.10`` stays ``0.10``) and no tag or alias can turn it into anything else.

        Raises:
            UserError: the file cannot be read, is not YAML, or is not a list of scalars.
        """
        import yaml

        from paci_cli.formats.yaml_loader import YamlLoadError, read_text_file

        display = str(path)
        try:
            text = read_text_file(path, display)
        except YamlLoadError as exc:
            raise UserError(f"{display}: invalid answers file", exc.diagnostics) from None
        node = _compose(text, display)
        if not isinstance(node, yaml.SequenceNode):
            raise _bad_file(
                display,
                node,
                "an answers file is a YAML list of answers",
                "write one answer per line: `- pick-and-place`",
            )
        if len(node.value) > MAX_ANSWERS:
            raise _bad_file(display, node, f"more than {MAX_ANSWERS} answers in one file")
        answers: list[str] = []
        marks: list[tuple[int, int]] = []
        for item in node.value:
            if not isinstance(item, yaml.ScalarNode):
                raise _bad_file(
                    display,
                    item,
                    "an answer is one line of text, not a list or a mapping",
                    "quote it: '[1, 2]' or write the numbers separated by spaces",
                )
            if item.tag not in _PLAIN_TAGS:
                raise _bad_file(
                    display,
                    item,
                    f"an answer with the tag {item.tag}",
                    "remove the tag",
                    "yaml-tag",
                )
            null = item.tag == "tag:yaml.org,2002:null" and item.style is None
            answers.append("" if null else str(item.value))
            marks.append((item.start_mark.line + 1, item.start_mark.column + 1))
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


_PLAIN_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
    "tag:yaml.org,2002:timestamp",
}
"""Tags a plain (untagged) scalar resolves to; an explicit other tag is refused."""


def _compose(text: str, display: str) -> Any:
    """The YAML node of ``text`` (nothing constructed), or a located error."""
    import yaml

    try:
        return yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        message = str(exc.problem or exc.context or "not YAML")
        raise UserError(
            "bad answers file", [Diagnostic(display, line, col, "yaml-syntax", message)]
        ) from None
    except yaml.reader.ReaderError as exc:
        line = text[: exc.position].count("\n") + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        message = f"character #x{exc.character:04x} is not allowed"
        raise UserError(
            "bad answers file", [Diagnostic(display, line, col, "encoding", message)]
        ) from None
    except yaml.YAMLError as exc:
        raise UserError(
            "bad answers file", [Diagnostic(display, 1, 1, "yaml-syntax", str(exc))]
        ) from None
    except RecursionError:
        message = "nesting too deep for an answers file"
        raise UserError(
            "bad answers file", [Diagnostic(display, 1, 1, "yaml-syntax", message)]
        ) from None


def _bad_file(
    display: str, node: Any, message: str, hint: str | None = None, code: str = "type"
) -> UserError:
    """A located error about the answers file's shape."""
    mark = getattr(node, "start_mark", None)
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
    return UserError("bad answers file", [Diagnostic(display, line, col, code, message, hint)])
