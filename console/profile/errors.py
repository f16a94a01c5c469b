"""Profile errors: every problem names the file, the key and what was expected."""

from __future__ import annotations


class ProfileError(Exception):
    """One or more problems found while loading or saving a machine profile."""

    def __init__(self, path: str, problems: list[str]):
        self.path = path
        self.problems = list(problems)
        lines = "\n".join(f"  {p}" for p in self.problems)
        super().__init__(f"{path}: {len(self.problems)} problem(s) in machine profile\n{lines}")
