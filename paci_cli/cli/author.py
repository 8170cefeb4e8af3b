"""``paci new``, ``paci edit``, ``paci segments``: guided authoring of task files."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from paci_cli.cli.boundary import boundary

if TYPE_CHECKING:
    from paci_cli.authoring.questions import Asker


def _asker(answers: Path | None) -> Asker:
    from paci_cli.authoring.questions import AnswersAsker, PromptAsker

    return AnswersAsker.from_file(answers) if answers is not None else PromptAsker()


@boundary
def new(
    task: Annotated[Path, typer.Argument(help="Task file to create.", show_default=False)],
    answers: Annotated[
        Path | None, typer.Option(help="Answer the questions from this file.")
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite an existing file.")] = False,
    plan: Annotated[bool, typer.Option(help="Also plan the task after each segment.")] = False,
) -> None:
    """Create a task file by answering questions; every answer is checked on the spot."""
    from paci_cli.authoring.files import dump_task
    from paci_cli.authoring.session import new_task
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.io import atomic_write_text

    if task.exists() and not force:
        raise UserError(
            "exists",
            [Diagnostic(str(task), 0, 0, "value", f"{task} exists", "use --force or paci edit")],
        )
    if not task.parent.resolve().is_dir():
        raise UserError(
            "no folder",
            [
                Diagnostic(
                    str(task), 0, 0, "file-not-found", f"no folder {task.parent} to write into"
                )
            ],
        )
    asker = _asker(answers)
    data = new_task(asker, task.parent.resolve(), plan)
    atomic_write_text(task, dump_task(data))
    print(f"wrote {task}: {len(data['segments'])} segment(s)")


@boundary
def edit(
    task: Annotated[Path, typer.Argument(help="Task file to edit.", show_default=False)],
    save_as: Annotated[
        Path | None, typer.Option("--as", help="Save a derived task that extends TASK.")
    ] = None,
    answers: Annotated[
        Path | None, typer.Option(help="Answer the questions from this file.")
    ] = None,
    plan: Annotated[
        bool, typer.Option(help="Also plan the task after each changed segment.")
    ] = False,
) -> None:
    """List, add, modify, delete and reorder segments; --as derives a new customization."""
    import os

    from paci_cli.authoring.files import derived, dump_task, plain
    from paci_cli.authoring.session import edit_task
    from paci_cli.io import atomic_write_text
    from paci_cli.spec.load import load_task, load_task_data

    load_task(task, str(task))  # a file of the right shape (its diagnostics otherwise)
    merged, _ = load_task_data(task, str(task))
    original = plain(merged)
    asker = _asker(answers)
    name = description = None
    if save_as is not None:
        from paci_cli.authoring.checks import nonempty, one_line
        from paci_cli.authoring.table import EDIT, question

        name = asker.text(
            question(EDIT, "derived_name").prompt,
            save_as.stem.replace("_", "-"),
            nonempty("a name"),
        )
        description = asker.text(question(EDIT, "derived_description").prompt, "", one_line)
        description = description or None
    edited = edit_task(asker, original, task.parent.resolve(), plan)
    if edited is None:
        print("quit: nothing saved")
        return
    if save_as is None:
        text, own = _own(task)
        if isinstance(own, dict) and own.get("extends"):
            # keep it a derived task: its differences from the parent, old and new
            parent_file = str(own["extends"])
            parent_data, _ = load_task_data(task.parent / parent_file, parent_file)
            edited = derived(plain(parent_data), edited, parent_file)
        atomic_write_text(task, _keep_layout(text, own, edited))
        print(f"saved {task}")
        return
    parent = os.path.relpath(task.resolve(), save_as.resolve().parent)
    result = derived(original, edited, parent, name, description)
    if save_as.is_file():  # an existing derived task: change only what differs
        text, own = _own(save_as)
        atomic_write_text(save_as, _keep_layout(text, own, result))
    else:
        atomic_write_text(save_as, dump_task(result))
    print(f"saved {save_as} (extends {parent})")


def _own(path: Path) -> tuple[str, object]:
    """The text of a task file and its own (unmerged) data."""
    from paci_cli.authoring.files import plain
    from paci_cli.errors import TaskFileError
    from paci_cli.formats.yaml_loader import YamlLoadError, parse_yaml_text, read_text_file

    try:
        text = read_text_file(path, str(path))
        return text, plain(parse_yaml_text(text, str(path)))
    except YamlLoadError as exc:
        raise TaskFileError(str(path), exc.diagnostics) from None


def _keep_layout(text: str, own: object, edited: dict[str, object]) -> str:
    """The edited task as ``text`` changed where it differs (comments, order, style kept)."""
    from paci_cli.authoring.files import dump_task
    from paci_cli.authoring.roundtrip import edited_text

    if not isinstance(own, dict):
        return dump_task(edited)
    from ruamel.yaml.error import YAMLError

    kept = {k: own[k] for k in ("units",) if k in own and k not in edited}  # derived() omits it
    try:
        return edited_text(text, own, {**edited, **kept})
    except (YAMLError, ValueError) as exc:  # a file ruamel cannot round-trip: write it anew
        import sys

        print(
            f"warning: the file's layout could not be kept ({exc}); it is written anew",
            file=sys.stderr,
        )
        return dump_task(edited)


@boundary
def segments(
    task: Annotated[Path, typer.Argument(help="A task file.", show_default=False)],
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """The resolved segment table of a task (after extends)."""
    from paci_cli.cli.render import print_segment_table
    from paci_cli.spec.load import load_task

    loaded = load_task(task, str(task))
    if as_json:
        import json

        rows = [s.model_dump(mode="json") for s in loaded.task.segments]
        print(json.dumps(rows, indent=2))
        return
    print_segment_table(loaded)
