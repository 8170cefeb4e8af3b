"""Task files: models (pydantic v2), the strict YAML loader, `extends`, and semantic checks."""
