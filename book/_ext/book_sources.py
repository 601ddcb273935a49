"""The sources of the book, as ``mk/sources.mk`` defines them (the Makefile's inputs).

The one definition of which files a build reads, for every part that asks
(mk/sources.mk lists them); ``tests/test_sources.py`` checks that this reading
and the Makefile's agree. Standard library only (it runs before ``.venv``
exists and under any revision's environment).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Iterator

DEFINITION = Path(__file__).resolve().parents[2] / "mk" / "sources.mk"


def _definition(path: Path = DEFINITION) -> dict[str, list[str]]:
    """The ``NAME := words`` lines of ``mk/sources.mk`` naming sources."""
    out = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        m = re.fullmatch(r"(SOURCES_\w+|SOURCE_FILES|SOURCE_SKIP)\s*:=\s*(.*)", line.strip())
        if m:
            out[m.group(1)] = m.group(2).split()
    return out


_DEF = _definition()
TREES = {name[len("SOURCES_"):]: (None if words == ["*"] else tuple(words))
         for name, words in _DEF.items() if name.startswith("SOURCES_")}
"""{top folder: file endings read under it (None: every file)}"""
FILES = tuple(_DEF["SOURCE_FILES"])
SKIP = frozenset(_DEF["SOURCE_SKIP"])


def is_source(rel: str) -> bool:
    """Whether the file at repository path ``rel`` (posix) is a source of the book."""
    if rel in FILES:
        return True
    parts = rel.split("/")
    name = parts[-1]
    if len(parts) < 2 or parts[0] not in TREES or SKIP & set(parts[:-1]):
        return False
    if name.startswith(".") or name.endswith("~"):
        return False
    endings = TREES[parts[0]]
    return endings is None or name.endswith(endings)


def files(root: Path) -> Iterator[Path]:
    """The source files under ``root`` (a checkout or a copy of one), sorted."""
    found = [root / name for name in FILES if (root / name).is_file()]
    for top in TREES:
        for folder, dirs, names in os.walk(root / top):
            dirs[:] = sorted(d for d in dirs if d not in SKIP)
            found += [Path(folder) / n for n in names
                      if is_source((Path(folder) / n).relative_to(root).as_posix())]
    yield from sorted(found)

