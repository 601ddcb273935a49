"""The files of a data directory: how many there are of each kind (chapter 10 counts them)."""

from __future__ import annotations

import os
from pathlib import Path


def file_count(data_dir: str | os.PathLike[str], pattern: str) -> int:
    """How many files of ``data_dir`` match the glob ``pattern`` (``"*.toml"``, ``"*.csv"``)."""
    return len(list(Path(data_dir).glob(pattern)))
