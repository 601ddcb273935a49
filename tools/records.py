"""Results records of other revisions: built in a scratch worktree, cached.

``record_of(rev)`` returns the results record of a git revision. Records are
cached in ``_build/records/<tree key>.json`` (``BOOK_RECORD_CACHE`` moves the
cache), keyed by the revision's sources (``record_reader.tree_key_of``), so a
commit is built at most once and a commit whose sources equal a build already
recorded is not built at all. A cache miss builds the revision's HTML in a
worktree ``_build/diff/wt-<commit>`` with ``make html``:

* with this checkout's ``.venv`` when its ``uv.lock`` is the same, else with
  its own environment, installed once per lock digest in
  ``_build/envs/<digest>`` (``uv sync --locked``);
* the revision's build writes its record (``_build/html/record.json``); a
  revision from before ``FIRST_RECORD`` writes none and is refused
  (``NoRevision``: one line, exit status 2).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "book" / "_ext"))
import record_reader  # noqa: E402

RELEASE_TAGS = "rev-*"
FIRST_RECORD = "ea4dfc7"
"""The first commit whose build writes ``record.json``."""
KEEP_ENV = {"HOME", "PATH", "LANG", "LC_ALL", "TMPDIR", "USER", "TERM", "UV_CACHE_DIR",
            "UV_OFFLINE", "UV_INDEX_URL", "UV_EXTRA_INDEX_URL", "UV_FIND_LINKS", "PIP_INDEX_URL",
            "PIP_FIND_LINKS", "XDG_CACHE_HOME", "SOURCE_DATE_EPOCH", "BOOK_JOBS"}


class NoRevision(Exception):
    """The revision is not in this clone (e.g. a shallow clone)."""


def git(*args: str, cwd: Path = ROOT, check: bool = True) -> str:
    out = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True)
    if check and out.returncode != 0:
        raise subprocess.CalledProcessError(out.returncode, ["git", *args], out.stdout, out.stderr)
    return out.stdout.strip() if out.returncode == 0 else ""


def resolve(rev: str) -> str:
    """The full commit id of ``rev``; NoRevision when this clone does not have it."""
    sha = git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}", check=False)
    if not sha:
        shallow = git("rev-parse", "--is-shallow-repository", check=False) == "true"
        why = " (this is a shallow clone: git fetch --unshallow --tags)" if shallow else ""
        raise NoRevision(f"revision {rev!r} is not in this clone{why}")
    return sha


def default_base() -> str:
    """The latest release tag before HEAD, else HEAD~1."""
    head = git("rev-parse", "HEAD", check=False)
    for start in ("HEAD", "HEAD^"):
        tag = git("describe", "--tags", "--abbrev=0", "--match", RELEASE_TAGS, start, check=False)
        if tag and git("rev-parse", f"{tag}^{{commit}}", check=False) != head:
            return tag
    return "HEAD~1"


def tree_key_of_commit(sha: str) -> str:
    listing = []
    for line in git("ls-tree", "-r", "--full-tree", sha).splitlines():
        meta, path = line.split("\t", 1)
        mode, kind, blob = meta.split()
        if kind == "blob":
            listing.append((path, blob))
    return record_reader.tree_key_of(listing)


def cache_dir() -> Path:
    return Path(os.environ.get("BOOK_RECORD_CACHE") or ROOT / "_build" / "records")


def cache_put(record: dict[str, Any]) -> None:
    key = record.get("tree_key")
    if key:
        path = cache_dir() / f"{key}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(record, sort_keys=True) + "\n", encoding="utf-8")
        tmp.replace(path)


def cache_get(key: str) -> dict[str, Any] | None:
    path = cache_dir() / f"{key}.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


def clean_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k in KEEP_ENV}
    env.update(extra)
    return env


def _lock_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16] if path.is_file() else "none"


def _environment(wt: Path) -> None:
    """Give the worktree a locked environment: ours if the lock is the same, else its own."""
    for name in (".venv", ".tools"):
        if (wt / name).is_symlink():
            (wt / name).unlink()
    (wt / ".tools").symlink_to((ROOT / ".tools").resolve())
    if _lock_digest(wt / "uv.lock") == _lock_digest(ROOT / "uv.lock"):
        venv = (ROOT / ".venv").resolve()
    else:
        venv = ROOT / "_build" / "envs" / _lock_digest(wt / "uv.lock") / ".venv"
        if not (venv / ".locked").is_file():
            print(f"==> installing the base revision's own locked environment into {venv}", flush=True)
            subprocess.run([str(ROOT / ".tools/bin/uv"), "sync", "--locked", "--quiet"], cwd=wt, check=True,
                           env=clean_env(UV_PROJECT_ENVIRONMENT=str(venv), UV_PYTHON_DOWNLOADS="never"))
            (venv / ".locked").touch()
    (wt / ".venv").symlink_to(venv)
    stamp = venv / ".locked"
    if stamp.is_file():  # make must not re-sync a shared environment
        t = stamp.stat().st_mtime - 1
        for name in ("pyproject.toml", "uv.lock"):
            if (wt / name).exists():
                os.utime(wt / name, (t, t))


def build_worktree(sha: str) -> Path:
    """``make html`` of commit ``sha`` in its worktree; the worktree's path."""
    wt = ROOT / "_build" / "diff" / f"wt-{sha[:12]}"
    if not (wt / ".git").exists():
        shutil.rmtree(wt, ignore_errors=True)
        git("worktree", "prune", check=False)
        git("worktree", "add", "--detach", "--force", str(wt), sha)
    _environment(wt)
    print(f"==> building the HTML of {sha[:12]} in {wt.relative_to(ROOT)} (once; cached)", flush=True)
    proc = subprocess.Popen(["make", "html"], cwd=wt, env=clean_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    assert proc.stdout is not None
    tail: list[str] = []
    for line in proc.stdout:
        tail = (tail + [line.rstrip()])[-40:]
        if line.startswith("==>") or "rror" in line:
            print(f"  [base {sha[:8]}] {line.rstrip()}", flush=True)
    if proc.wait() != 0:
        raise RuntimeError(f"the build of {sha[:12]} failed:\n" + "\n".join(tail))
    return wt


def record_of(rev: str) -> dict[str, Any]:
    """The results record of ``rev`` (cached; built when needed)."""
    sha = resolve(rev)
    key = tree_key_of_commit(sha)
    record = cache_get(key)
    if record is None:
        wt = build_worktree(sha)
        path = wt / "_build" / "html" / "record.json"
        if not path.is_file():
            raise NoRevision(f"revision {rev!r} ({sha[:12]}) writes no results record: make diff compares "
                             f"revisions from {FIRST_RECORD} on, the first that writes one")
        record = json.loads(path.read_text(encoding="utf-8"))
        record["tree_key"] = key
        cache_put(record)
    return {**record, "commit": sha[:12], "revision": rev}
