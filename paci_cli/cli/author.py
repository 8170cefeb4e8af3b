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
    from paci_cli.authoring.wizard import dump_task, new_task
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.io import atomic_write_text

    if task.exists() and not force:
        raise UserError(
            "exists",
            [Diagnostic(str(task), 0, 0, "value", f"{task} exists", "use --force or paci edit")],
        )
    data = new_task(_asker(answers), task.parent.resolve(), plan)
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

    from paci_cli.authoring.wizard import derived, dump_task, edit_task, plain
    from paci_cli.errors import TaskFileError
    from paci_cli.io import atomic_write_text
    from paci_cli.spec.load import load_task_data
    from paci_cli.spec.yaml_loader import YamlLoadError, load_yaml_file

    merged, _ = load_task_data(task, str(task))
    original = plain(merged)
    asker = _asker(answers)
    name = description = None
    if save_as is not None:
        name = asker.text("name of the derived task", save_as.stem.replace("_", "-"))
        description = asker.text("its description (empty: the original's)") or None
    edited = edit_task(asker, original, task.parent.resolve(), plan)
    if edited is None:
        print("quit: nothing saved")
        return
    if save_as is None:
        try:
            own = load_yaml_file(task, str(task))
        except YamlLoadError as exc:
            raise TaskFileError(str(task), exc.diagnostics) from None
        if isinstance(own, dict) and own.get("extends"):
            # keep it a derived task: its differences from the parent, old and new
            parent_file = str(own["extends"])
            parent_data, _ = load_task_data(task.parent / parent_file, parent_file)
            edited = derived(plain(parent_data), edited, parent_file)
        atomic_write_text(task, dump_task(edited))
        print(f"saved {task}")
        return
    parent = os.path.relpath(task.resolve(), save_as.resolve().parent)
    atomic_write_text(save_as, dump_task(derived(original, edited, parent, name, description)))
    print(f"saved {save_as} (extends {parent})")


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
