"""Execute the book's chapters into jupyter-cache before Sphinx starts.

jupyter-cache is not safe with concurrent writers, and Sphinx's parallel
workers would each execute and cache a chapter. So the Makefile runs this
script first: it reads every notebook of the table of contents exactly as
myst-nb reads it (myst-nb's own reader and the book's myst/myst-nb
configuration from ``_config.yml``), hashes it with jupyter-cache's own hash,
and executes the chapters missing from the cache in parallel worker processes
(nbclient, through jupyter-cache's ``single_nb_execution``, in the chapter's
folder, as myst-nb does). Only this process writes the cache, one chapter at a
time, with SIGINT/SIGTERM held off while it writes. Sphinx then only reads
cached outputs (``cache_only.py`` makes a cache miss an error).

Invalidation. jupyter-cache keys a notebook on its code cells only; it sees
neither the imported modules nor ``data/``. After a chapter's cells, one more
snippet runs in the same kernel and records what the chapter actually used:
the modules of ``sys.modules`` whose file lies in the repository (``nav/``...)
and the data files whose records it read a field of
(``nav.data.lineage.files_read()``: every record of ``nav.data`` knows its
file; a chapter that never imported ``nav.data`` read none), and writes the
chapter record (``nav.book.record_schema``: every value, figure and table the
chapter glued) to ``STAGE/.chapter_records/<hashkey>.json``, whose
``index.json`` names each chapter's current one for Sphinx. The snippet's cell is removed before the
notebook is cached, so the cache key is unchanged. The record, with a SHA-256
of every file in it (and of ``uv.lock`` and the Python version), is kept in
``STAGE/.exec_deps/<hashkey>.json``; a cached chapter whose record is missing
or out of date is dropped from the cache and executed again. So an edit to one
``nav`` module re-executes only the chapters that imported it (directly or
through other modules), and an edit under ``data/`` only those that read it.

Before anything else the cache is repaired: records whose notebook file is
missing (an interrupted write) are removed.

``--check`` executes nothing: it exits 1 when a chapter is not in the cache
with an up-to-date record (run after Sphinx: "nav/ or data/ changed while the
book was building").

Usage: python book/_ext/preexec.py ROOT [--jobs N] [--check] [--list]
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import hashlib
import json
import multiprocessing
import os
import shutil
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compat  # noqa: E402  (beside this file: the internals of jupyter-cache and concurrent.futures)
import record_reader  # noqa: E402  (beside this file: the digests the record uses too)
from nav.book.record_schema import INDEX, RECORDS_DIR  # noqa: E402  (the chapter records)

MARK = "\x1enav-exec-deps\x1e"
DEPS_DIR = ".exec_deps"
PROBE = r'''
def __nav_exec_deps(root=%(root)r, mark=%(mark)r, record=%(record)r):
    import json, os, sys
    root = os.path.realpath(root)
    skip = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    modules = set()
    for module in list(sys.modules.values()):
        f = getattr(module, "__file__", None)
        if not isinstance(f, str):
            continue
        p = os.path.realpath(f)
        if not p.startswith(root + os.sep) or "site-packages" in p.split(os.sep):
            continue
        if any(p.startswith(s + os.sep) for s in skip):
            continue
        modules.add(os.path.relpath(p, root).replace(os.sep, "/"))
    files = None
    lineage = sys.modules.get("nav.data.lineage")
    if lineage is not None and hasattr(lineage, "files_read"):
        try:
            files = [str(x) for x in lineage.files_read()]
        except Exception:
            files = None
    chapter = sys.modules.get("nav.book.chapter")
    with open(record, "w", encoding="utf-8") as f:
        json.dump(chapter.chapter_record() if hasattr(chapter, "chapter_record") else {}, f, allow_nan=False,
                  sort_keys=True, ensure_ascii=False)
    print(mark + json.dumps({"modules": sorted(modules), "files_read": files}))
__nav_exec_deps()
del __nav_exec_deps
'''


# --------------------------------------------------------------------------
# configuration and reading, as myst-nb does it
# --------------------------------------------------------------------------
@dataclass
class Book:
    root: Path
    srcdir: Path
    cache_dir: Path
    deps_dir: Path
    records_dir: Path
    md_config: Any
    nb_config: Any
    docnames: list[str]

    def rel(self, path: Path | str) -> str:
        """``path`` relative to the repository (as printed: ``book/ch5_verification.md``)."""
        try:
            return Path(path).resolve().relative_to(self.root.resolve()).as_posix()
        except ValueError:
            return str(path)


def load_book(root: Path, config: Path, toc: Path) -> Book:
    """The myst / myst-nb configuration Sphinx will use, and the toc's documents."""
    from jupyter_book.config import get_final_config
    from myst_nb.core.config import NbParserConfig
    from myst_parser.config.main import MdParserConfig
    from sphinx_external_toc.parsing import parse_toc_yaml

    srcdir = root / "book"
    conf, _ = get_final_config(
        user_yaml=config,
        cli_config={"latex_individualpages": False, "external_toc_path": toc.as_posix()},
        sourcedir=srcdir,
        use_external_toc=True,
    )
    md = {name: conf[f"myst_{name}"] for name, _, f in MdParserConfig().as_triple()
          if "sphinx" not in f.metadata.get("omit", []) and f"myst_{name}" in conf}
    nb = {name: conf[f"nb_{name}"] for name, _, f in NbParserConfig().as_triple()
          if not f.metadata.get("sphinx_exclude") and f"nb_{name}" in conf}
    nb_config = NbParserConfig(**nb)
    cache_dir = Path(nb_config.execution_cache_path or "_build/.jupyter_cache")
    if not cache_dir.is_absolute():
        cache_dir = root / cache_dir  # Sphinx runs in the repository root
    return Book(root, srcdir, cache_dir.resolve(), cache_dir.resolve().parent / DEPS_DIR,
                cache_dir.resolve().parent / RECORDS_DIR, MdParserConfig(**md), nb_config,
                list(parse_toc_yaml(toc)))


def cached_book(root: Path, config: Path, toc: Path, key: str) -> Book:
    """``load_book``, kept in ``_build/.preexec-book.pickle`` under the memo's
    key (the configuration, the toc, the environment and this script): the
    Jupyter Book configuration machinery is imported only when one of them
    changed (0.3-0.4 s of every build that reads a chapter)."""
    import pickle

    file = root / "_build" / ".preexec-book.pickle"
    try:
        kept_key, book = pickle.loads(file.read_bytes())
        if kept_key == key and isinstance(book, Book) and book.root == root:
            return book
    except Exception:  # missing, unreadable or from another version: build it again
        pass
    book = load_book(root, config, toc)
    _write_whole(file, pickle.dumps((key, book)))
    return book


def _write_whole(path: Path, data: bytes) -> None:
    """``path`` gets ``data`` through a temporary file beside it: a reader (or an
    interrupted build) never finds half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


@dataclass
class Chapter:
    path: Path
    nb: Any
    hashkey: str
    timeout: int
    allow_errors: bool
    cwd: str | None


def toc_files(book: Book) -> list[Path]:
    suffixes = (".md", ".ipynb", ".myst")
    return [p for p in (next((book.srcdir / (d + s) for s in suffixes
                              if (book.srcdir / (d + s)).is_file()), None)
                        for d in book.docnames) if p is not None]


def read_chapter(book: Book, path: Path, text: str) -> Chapter | None:
    """One notebook, read and hashed as myst-nb reads and hashes it (None: nothing to run)."""
    import re

    from myst_nb.core.read import create_nb_reader

    reader = create_nb_reader(str(path), book.md_config, book.nb_config, text)
    if reader is None:
        return None  # plain Markdown: nothing to execute
    nb = reader.read(text)
    cfg = book.nb_config
    kernel = nb.metadata.get("kernelspec", {}).get("name")
    if kernel is not None and cfg.kernel_rgx_aliases:
        for rgx, alias in cfg.kernel_rgx_aliases.items():
            if re.fullmatch(rgx, kernel):
                nb.metadata["kernelspec"]["name"] = alias
                break
    if cfg.metadata_key in nb.metadata:
        with contextlib.suppress(Exception):
            cfg = cfg.copy(**{k: v for k, v in dict(nb.metadata[cfg.metadata_key]).items()
                              if k != "output_folder"})
    if cfg.execution_mode != "cache" or not any(c.cell_type == "code" for c in nb.cells):
        return None
    hashkey = compat.notebook_hashkey(nb)
    return Chapter(path, nb, hashkey, cfg.execution_timeout, cfg.execution_allow_errors,
                   None if cfg.execution_in_temp else str(path.parent))


class Memo:
    """Hash keys of the chapters as last read, by the SHA-256 of the chapter file.

    With an unchanged configuration, toc, environment and this script, a
    chapter whose file is unchanged has the same cache key: a build after a
    prose-only edit parses one chapter, not all of them. ``fresh`` holds what
    this run saw, for the next run.
    """

    def __init__(self, root: Path, key: str) -> None:
        self.file = root / "_build" / ".preexec-memo.json"
        self.key = key
        try:
            data = json.loads(self.file.read_text())
        except (OSError, ValueError):
            data = {}
        self.old: dict = data if data.get("key") == key else {}
        self.fresh: dict = {"key": key, "book": self.old.get("book"), "files": {}}

    def lookup(self, path: Path, sha: str) -> dict | None:
        hit = self.old.get("files", {}).get(str(path))
        return hit if hit and hit.get("sha") == sha else None

    def note(self, path: Path, sha: str, ch: Chapter | None) -> None:
        self.fresh["files"][str(path)] = {"sha": sha, "hashkey": ch.hashkey if ch else None}

    def save(self) -> None:
        _write_whole(self.file, (json.dumps(self.fresh, indent=1, sort_keys=True) + "\n").encode())


@dataclass
class Known:
    """A chapter whose cache key is known from the memo (not parsed in this run)."""
    path: Path
    hashkey: str


def read_chapters(book: Book, memo: Memo, parse_all: bool = False) -> list:
    """Chapter (parsed) or Known (from the memo) for every notebook of the toc."""
    out = []
    for path in toc_files(book):
        data = path.read_bytes()
        sha = hashlib.sha256(data).hexdigest()
        hit = None if parse_all else memo.lookup(path, sha)
        if hit is not None:
            memo.fresh["files"][str(path)] = hit
            if hit["hashkey"]:
                out.append(Known(path, hit["hashkey"]))
            continue
        ch = read_chapter(book, path, data.decode("utf-8"))
        memo.note(path, sha, ch)
        if ch is not None:
            out.append(ch)
    return out


# --------------------------------------------------------------------------
# the dependency record
# --------------------------------------------------------------------------
class Digests:
    """SHA-256 of files under the root, computed once per run."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self._memo: dict[str, str] = {}

    def __call__(self, rel: str) -> str:
        if rel not in self._memo:
            p = self.root / rel
            self._memo[rel] = hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "missing"
        return self._memo[rel]

    def environment(self) -> str:
        return record_reader.environment_digest(self.root)


def dependency_record(probe: dict, digests: Digests) -> dict:
    """What the record of one executed chapter holds: files used and their digests."""
    files = sorted({f for f in (probe.get("files_read") or []) if (digests.root / f).is_file()})
    return {
        "modules": {m: digests(m) for m in probe.get("modules", [])},
        "data": {f: digests(f) for f in files},
        "environment": digests.environment(),
    }


def is_current(record: dict, digests: Digests) -> str | None:
    """None when every file of ``record`` is unchanged; else what changed."""
    if record.get("environment") != digests.environment():
        return "uv.lock or Python"
    for group in ("modules", "data"):
        for rel, digest in record.get(group, {}).items():
            if digests(rel) != digest:
                return rel
    return None


# --------------------------------------------------------------------------
# cache maintenance (this process is the only writer)
# --------------------------------------------------------------------------
@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold SIGINT/SIGTERM while a cache entry and its record are written."""
    sigs = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def drop(cache, record, deps_dir: Path) -> None:
    from jupyter_cache.cache.db import NbCacheRecord

    with signals_held():
        shutil.rmtree(cache.path / "executed" / record.hashkey, ignore_errors=True)
        NbCacheRecord.remove_records([record.pk], cache.db)
        (deps_dir / f"{record.hashkey}.json").unlink(missing_ok=True)
        (deps_dir.parent / RECORDS_DIR / f"{record.hashkey}.json").unlink(missing_ok=True)


def read_record(deps_dir: Path, hashkey: str) -> dict | None:
    try:
        return json.loads((deps_dir / f"{hashkey}.json").read_text())
    except (OSError, ValueError):
        return None


def repair(book: Book, cache, digests: Digests) -> list[str]:
    """Drop cache entries that are incomplete or whose record is out of date."""
    dropped = []
    known = set()
    for record in cache.list_cache_records():
        nb_file = cache.path / "executed" / record.hashkey / "base.ipynb"
        deps = read_record(book.deps_dir, record.hashkey)
        why = ("incomplete cache entry" if not nb_file.is_file()
               else "no dependency record" if deps is None
               else "no chapter record" if not (book.records_dir / f"{record.hashkey}.json").is_file()
               else is_current(deps, digests))
        if why is None:
            known.add(record.hashkey)
            continue
        drop(cache, record, book.deps_dir)
        dropped.append(f"{book.rel(Path(record.uri))} ({why})")
    for folder in (book.deps_dir, book.records_dir):
        for f in folder.glob("*.json") if folder.is_dir() else ():
            if f.stem not in known and f.name != INDEX:
                f.unlink(missing_ok=True)
    return dropped


def store(book: Book, cache, chapter: Chapter, nb, seconds: float, probe: dict,
          digests: Digests) -> None:
    """Cache one executed chapter and write its dependency record (single writer)."""
    from jupyter_cache.base import CacheBundleIn

    record = dependency_record(probe, digests)
    record.update(uri=str(chapter.path), hashkey=chapter.hashkey,
                  executed_us=time.time_ns() // 1000, seconds=round(seconds, 3))
    book.deps_dir.mkdir(parents=True, exist_ok=True)
    tmp = book.deps_dir / f".{chapter.hashkey}.tmp"
    tmp.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    with signals_held():
        cached = cache.cache_notebook_bundle(
            CacheBundleIn(nb, str(chapter.path), data={"execution_seconds": seconds}),
            check_validity=False, overwrite=True)
        if probe.get("record"):  # the chapter record its kernel wrote
            os.replace(probe["record"], book.records_dir / f"{chapter.hashkey}.json")
        os.replace(tmp, book.deps_dir / f"{chapter.hashkey}.json")
    if cached.hashkey != chapter.hashkey:
        raise RuntimeError(f"{chapter.path}: the executed notebook hashes as {cached.hashkey}, "
                           f"not {chapter.hashkey}: Sphinx would execute it again")


# --------------------------------------------------------------------------
# execution (worker processes; they never touch the cache)
# --------------------------------------------------------------------------
def execute(nb, cwd: str | None, timeout: int, allow_errors: bool, root: str, record: str) -> dict:
    """Run the chapter's cells and the dependency probe in one kernel (the
    probe writes the chapter record to ``record``)."""
    import tempfile

    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    Path(record).unlink(missing_ok=True)
    nb.cells.append(nbformat.v4.new_code_cell(PROBE % {"root": root, "mark": MARK, "record": record}))
    with (tempfile.TemporaryDirectory() if cwd is None else contextlib.nullcontext(cwd)) as wd:
        result = single_nb_execution(nb, cwd=os.path.abspath(wd), timeout=timeout,
                                     allow_errors=allow_errors, meta_override=True)
    probe_cell = nb.cells.pop()
    if result.err is not None:
        return {"error": result.exc_string or repr(result.err), "seconds": result.time}
    text = "".join(o.get("text", "") for o in probe_cell.get("outputs", [])
                   if o.get("output_type") == "stream")
    if MARK not in text:
        return {"error": "the dependency probe printed nothing:\n" + text, "seconds": result.time}
    probe = json.loads(text.split(MARK, 1)[1].splitlines()[0])
    probe["record"] = record if Path(record).is_file() else None
    return {"nb": nb, "seconds": result.time, "probe": probe}


@dataclass
class Run:
    executed: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)


WORK_CALLS = ("C.figure(", "C.table(", "C.run(")
"""What a chapter's cost is guessed from before it has ever run: its calls of
the chapter helper that compute or render (a cold build has no timings)."""


def _guess(chapter: Chapter) -> int:
    code = "".join(c.source for c in chapter.nb.cells if c.cell_type == "code")
    return sum(code.count(w) for w in WORK_CALLS)


def order(todo: list[Chapter], timings: dict[str, float]) -> list[Chapter]:
    """Longest first, so two workers finish together: by the last recorded
    execution time; chapters never timed (a cold build) first, by ``_guess``."""
    return sorted(todo, key=lambda c: (str(c.path) in timings, -timings.get(str(c.path), 0.0),
                                       -_guess(c)))


def run(book: Book, cache, todo: list[Chapter], jobs: int, digests: Digests) -> Run:
    timings_file = book.deps_dir.parent / "exec_times.json"
    try:
        timings = json.loads(timings_file.read_text())
    except (OSError, ValueError):
        timings = {}
    outcome = Run()
    kernels_log = book.deps_dir.parent / "kernels.log"
    kernels_log.write_text("")  # this run's kernels only
    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods()
                                      else "spawn")
    book.records_dir.mkdir(parents=True, exist_ok=True)
    with cf.ProcessPoolExecutor(max_workers=max(1, min(jobs, len(todo))), mp_context=ctx,
                                initializer=_worker_signals,
                                initargs=(str(kernels_log),)) as pool:
        futures = {}
        for ch in order(todo, timings):
            futures[pool.submit(execute, ch.nb, ch.cwd, ch.timeout, ch.allow_errors, str(book.root),
                                str(book.records_dir / f".{ch.hashkey}.tmp"))] = ch
        try:
            for fut in cf.as_completed(futures):
                ch = futures[fut]
                res = fut.result()
                if "error" in res:
                    outcome.failed.append(book.rel(ch.path))
                    print(f"    {book.rel(ch.path)}: Executing notebook failed\n{res['error']}", flush=True)
                    continue
                store(book, cache, ch, res["nb"], res["seconds"], res["probe"], digests)
                timings[str(ch.path)] = res["seconds"]
                outcome.executed.append(ch.path.name)
                print(f"    {book.rel(ch.path)}: Executed notebook in {res['seconds']:.1f} s", flush=True)
        except BaseException as exc:
            _abandon(pool, exc)
    timings_file.write_text(json.dumps(timings, indent=1, sort_keys=True) + "\n")
    return outcome


def _abandon(pool: cf.ProcessPoolExecutor, exc: BaseException) -> None:
    """Interrupted (SIGINT/SIGTERM) or failed while chapters run: kill the
    workers (SIGKILL: they hold nothing of the cache, which only this process
    writes, between whole entries) and exit at once. A worker that had caught
    the signal itself could hang in its exit handlers, and the interpreter's
    exit would wait for it (joining the pool) while this process holds the
    build lock: the next ``make`` waited for ever. Their kernels exit when
    their parent is gone (ipykernel's parent poller)."""
    workers = compat.pool_workers(pool)
    for proc in workers:
        with contextlib.suppress(Exception):
            proc.kill()
    pool.shutdown(wait=False, cancel_futures=True)
    if not isinstance(exc, (KeyboardInterrupt, SystemExit)):
        raise exc
    code = 130 if isinstance(exc, KeyboardInterrupt) else exc.code if isinstance(exc.code, int) else 1
    print(f"==> interrupted: {len(workers)} chapter workers stopped", flush=True)
    sys.stderr.flush()
    os._exit(code)


def _sigterm(signum, frame):
    raise SystemExit(128 + signum)


def _worker_signals(log: str | None = None) -> None:
    """A worker dies at once on SIGTERM (the default action). With the main
    process's handler inherited through fork, SystemExit raised while the
    worker waited on its queue left it hanging in its exit handlers, holding
    the build lock: the next `make` waited for ever.

    The output of a worker and of its kernels (log noise; a cell's error comes
    back in the result) goes to ``log``, so that the terminal has the lines of
    this process only, whole: one per chapter executed."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if log:
        with contextlib.suppress(OSError):
            fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.close(fd)


def memo_key(config: Path, toc: Path, digests: Digests) -> str:
    h = hashlib.sha256(config.read_bytes() + b"\0" + toc.read_bytes() + b"\0")
    h.update(digests.environment().encode() + Path(__file__).read_bytes())
    return h.hexdigest()


def all_current(memo: Memo, digests: Digests) -> bool:
    """Every toc notebook unchanged since the memo, cached, with an up-to-date record.

    Needs neither Sphinx's configuration nor jupyter-cache (fast no-op path).
    """
    book = memo.old.get("book")
    if not book:
        return False
    deps_dir, executed = Path(book["deps_dir"]), Path(book["cache_dir"]) / "executed"
    records = Path(book.get("records_dir", "-"))
    for path, hit in memo.old.get("files", {}).items():
        p = Path(path)
        if not p.is_file() or hashlib.sha256(p.read_bytes()).hexdigest() != hit["sha"]:
            return False
        if hit["hashkey"] is None:
            continue
        record = read_record(deps_dir, hit["hashkey"])
        if (record is None or not (executed / hit["hashkey"] / "base.ipynb").is_file()
                or not (records / f"{hit['hashkey']}.json").is_file()
                or is_current(record, digests) is not None):
            return False
    return len(memo.old.get("files", {})) == book.get("n_files", -1)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path)
    parser.add_argument("--config", type=Path)
    parser.add_argument("--toc", type=Path)
    parser.add_argument("--jobs", type=int,
                        default=int(os.environ.get("BOOK_JOBS") or os.cpu_count() or 1))
    parser.add_argument("--check", action="store_true", help="execute nothing; exit 1 if stale")
    args = parser.parse_args(argv)
    signal.signal(signal.SIGTERM, _sigterm)
    root = args.root.resolve()
    config, toc = args.config or root / "_config.yml", args.toc or root / "_toc.yml"
    digests = Digests(root)
    memo = Memo(root, memo_key(config, toc, digests))
    if all_current(memo, digests):
        return 0
    book = cached_book(root, config, toc, memo.key)
    from jupyter_cache import get_cache

    cache = get_cache(book.cache_dir)
    if args.check:
        return check(book, cache, digests, memo)
    dropped = repair(book, cache, digests)
    if dropped:
        print("==> dropped from the cache, to be executed again:\n"
              + "".join(f"    {d}\n" for d in dropped), end="", flush=True)
    chapters = read_chapters(book, memo)
    cached = {r.hashkey for r in cache.list_cache_records()}
    todo = [c for c in chapters if c.hashkey not in cached]
    if any(isinstance(c, Known) for c in todo):  # the memo was wrong: read everything
        chapters = read_chapters(book, memo, parse_all=True)
        todo = [c for c in chapters if c.hashkey not in cached]
    outcome = Run()
    if todo:
        jobs = max(1, min(args.jobs, len(todo)))
        print(f"==> executing {len(todo)} of {len(chapters)} chapters ({jobs} at a time; a line "
              "for each as it ends)", flush=True)
        outcome = run(book, cache, todo, jobs, digests)
    if outcome.failed:
        print(f"error: executing {', '.join(outcome.failed)} failed (the cell and the error "
              "are shown above)", file=sys.stderr)
        return 1
    save_memo(memo, book)
    return 0


def save_memo(memo: Memo, book: Book) -> None:
    """Keep the memo, and write the index of the chapter records: docname -> hashkey."""
    memo.fresh["book"] = {"cache_dir": str(book.cache_dir), "deps_dir": str(book.deps_dir),
                          "records_dir": str(book.records_dir), "n_files": len(memo.fresh["files"])}
    index = {Path(p).relative_to(book.srcdir).with_suffix("").as_posix(): hit["hashkey"]
             for p, hit in memo.fresh["files"].items() if hit["hashkey"]}
    _write_whole(book.records_dir / INDEX, (json.dumps(index, indent=1, sort_keys=True) + "\n").encode())
    memo.save()


def check(book: Book, cache, digests: Digests, memo: Memo) -> int:
    """Exit 1 when a chapter has no up-to-date cache entry (sources changed during the build)."""
    cached = {r.hashkey for r in cache.list_cache_records()}
    stale = []
    for ch in read_chapters(book, memo):
        record = read_record(book.deps_dir, ch.hashkey)
        why = ("not executed" if ch.hashkey not in cached or record is None
               else is_current(record, digests))
        if why:
            stale.append(f"{book.rel(ch.path)} ({why})")
    if stale:
        print("error: sources changed while the book was building: " + ", ".join(stale)
              + "; nothing was published, run make again", file=sys.stderr)
        return 1
    save_memo(memo, book)
    return 0


if __name__ == "__main__":
    sys.exit(main())
