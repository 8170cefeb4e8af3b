"""What ``paci new``/``paci edit`` write: derived tasks and freshly dumped, commented YAML."""

from __future__ import annotations

from typing import Any

import yaml


def plain(value: Any) -> Any:
    """Plain dicts and lists of a loaded (merged) task, safe to change and dump."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def derived(
    original: dict[str, Any],
    edited: dict[str, Any],
    parent: str,
    name: str | None = None,
    description: str | None = None,
) -> dict[str, Any]:
    """A task that ``extends`` ``parent`` and holds only what ``edited`` changes in ``original``.

    ``name`` and ``description`` are the derived task's (default: the edited task's).

    Raises:
        UserError: a deleted or reordered segment (``extends`` cannot express it).
    """
    from paci_cli.errors import Diagnostic, UserError

    before = [s["id"] for s in original["segments"]]
    after = [s["id"] for s in edited["segments"]]
    if after[: len(before)] != before:
        raise UserError(
            "cannot derive",
            [
                Diagnostic(
                    "--as",
                    0,
                    0,
                    "value",
                    "a derived task can change and append segments, not delete or reorder them",
                    "save the edited task as a file of its own (without --as)",
                )
            ],
        )
    out: dict[str, Any] = {"version": 1, "name": name or edited["name"], "extends": parent}
    if description:
        out["description"] = description
    elif edited.get("description") != original.get("description") and edited.get("description"):
        out["description"] = edited["description"]
    for key in ("robot", "defaults"):
        if edited.get(key) != original.get(key) and key in edited:
            out[key] = edited[key]
    scene = {}
    old_locations = original.get("scene", {}).get("locations", {})
    new_locations = {
        k: v
        for k, v in edited.get("scene", {}).get("locations", {}).items()
        if old_locations.get(k) != v
    }
    if new_locations:
        scene["locations"] = new_locations
    if edited.get("scene", {}).get("obstacles") != original.get("scene", {}).get("obstacles"):
        scene["obstacles"] = edited["scene"]["obstacles"]
    if scene:
        out["scene"] = scene
    segments = []
    for entry in edited["segments"]:
        if entry["id"] not in before:
            segments.append(entry)
            continue
        old = original["segments"][before.index(entry["id"])]
        changed = {k: v for k, v in entry.items() if k != "id" and old.get(k) != v}
        if changed:
            segments.append({"id": entry["id"], **changed})
    if segments:
        out["segments"] = segments
    return out


def dump_task(data: dict[str, Any]) -> str:
    """Commented YAML of a task: one block per section, one comment per segment."""

    def flow(value: Any) -> str:
        text = yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=1000)
        return text.removesuffix("\n").removesuffix("\n...").strip()

    lines = [
        f"# {data.get('name', 'task')}: written by paci new/edit (fields: docs/task-file.md)",
        f"version: {data['version']}",
        f"name: {flow(data['name'])}",
    ]
    for key in ("description", "extends"):
        if data.get(key):
            lines.append(f"{key}: {flow(data[key])}")
    if "units" in data:
        lines.append(f"units: {flow(data['units'])}")
    if "robot" in data:
        lines.append(f"robot: {flow(data['robot'])}")
    if data.get("scene"):
        lines += ["", "scene:"]
        scene = data["scene"]
        if "obstacles" in scene:
            lines.append("  obstacles:" + (" []" if not scene["obstacles"] else ""))
            lines += [f"    - {flow(o)}" for o in scene["obstacles"]]
        if "locations" in scene:
            lines.append("  locations:" + (" {}" if not scene["locations"] else ""))
            lines += [f"    {name}: {flow(pose)}" for name, pose in scene["locations"].items()]
    if "defaults" in data:
        lines += ["", f"defaults: {flow(data['defaults'])}"]
    if data.get("segments"):
        lines += ["", "segments:"]
        for k, s in enumerate(data["segments"], start=1):
            behavior = s.get("behavior")
            kind = behavior if isinstance(behavior, str) else (behavior or {}).get("kind", "")
            technique = s.get("plan", {}).get("technique", "")
            what = ", ".join(p for p in (technique, kind) if p) or "changes"
            lines.append(f"  # {what}" if "extends" in data else f"  # {k}. {what}")
            lines.append(f"  - id: {flow(s['id'])}")
            for key in ("description", "plan", "behavior"):
                if key in s:
                    lines.append(f"    {key}: {flow(s[key])}")
    return "\n".join(lines) + "\n"
