"""Scratch copies of the repository for build experiments (bench/, .ci/, tests/).

A copy holds the sources that the Makefile builds from (mtimes kept) and
symlinks to a locked environment (the real ``.venv``, or another interpreter's)
and ``.tools``, so it builds without installing anything. A scratch build never
re-syncs that environment: should ``pyproject.toml`` / ``uv.lock`` be newer than
its ``.locked`` stamp (an edit not yet synced by ``make env``), the copies get
the stamp's mtime (the ``-o`` option of make would not reach the Makefile's
flock'd sub-make).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COPY_DIRS = ("book", "nav", "data", "bench", "mk", "tools")
COPY_FILES = ("_config.yml", "_toc.yml", "Makefile", "apt.txt", "pyproject.toml", "uv.lock")
IGNORE = shutil.ignore_patterns("__pycache__", "_build", ".ipynb_checkpoints", "*.pyc")
PDF_REL = Path("_build/pdf/em-3455-00-005.pdf")
HTML_REL = Path("_build/html")
SHOWN = re.compile(r"^==>|(?<!\w)(error|Error|ERROR|Traceback)(?!\w)|Output written")


def scratch_repo(dst: Path, root: Path = ROOT, venv: Path | None = None) -> Path:
    """Copy the sources of ``root`` into the new directory ``dst``; link ``venv``
    (default ``root/.venv``) as its .venv and share .tools."""
    dst.mkdir(parents=True)
    for name in COPY_DIRS:
        if (root / name).is_dir():
            shutil.copytree(root / name, dst / name, copy_function=shutil.copy2, ignore=IGNORE)
    for name in COPY_FILES:
        shutil.copy2(root / name, dst / name)
    venv = venv or root / ".venv"
    for name, target in ((".venv", venv), (".tools", root / ".tools")):
        if target.exists():
            os.symlink(target.resolve(), dst / name)
    stamp = venv / ".locked"
    if stamp.exists():
        t = stamp.stat().st_mtime
        for name in ("pyproject.toml", "uv.lock"):
            if (dst / name).stat().st_mtime > t:
                os.utime(dst / name, (t - 1, t - 1))
    return dst


def clean_env(**extra: str) -> dict[str, str]:
    """os.environ without an enclosing make's variables, plus ``extra``."""
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL", "MFLAGS")}
    env.update(extra)
    return env


def make(repo: Path, *targets: str, env: dict[str, str] | None = None,
         label: str = "") -> tuple[int, float, list[tuple[float, str]]]:
    """Run ``make TARGETS`` in ``repo``; with a ``label``, print its steps (``==>``),
    errors and LaTeX's "Output written" as they come.

    Returns (exit status, wall seconds, [(seconds since start, line)] of stdout+stderr).
    """
    t0 = time.perf_counter()
    lines: list[tuple[float, str]] = []
    with subprocess.Popen(["make", *targets], cwd=repo, env=env if env is not None else clean_env(),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1) as proc:
        assert proc.stdout is not None
        for line in proc.stdout:
            lines.append((time.perf_counter() - t0, line.rstrip("\n")))
            if label and SHOWN.search(line):
                print(f"  [{label} {lines[-1][0]:6.1f}s] {line.strip()}", flush=True)
    return proc.returncode, time.perf_counter() - t0, lines


def _out(*cmd: str, cwd: Path = ROOT) -> str:
    """The output of a command, "" if it fails or is missing."""
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def git_commit(root: Path = ROOT) -> str:
    """The commit the provenance stamp would show: short hash, '+modified' if dirty."""
    commit = _out("git", "rev-parse", "--short=12", "HEAD", cwd=root) or "unknown"
    if commit != "unknown" and _out("git", "status", "--porcelain", "--untracked-files=no", cwd=root):
        commit += "+modified"
    return commit


def git_epoch(root: Path = ROOT, default: int = 974160000) -> int:
    """Commit time of HEAD (s since the epoch), else the memo's date."""
    return int(_out("git", "log", "-1", "--format=%ct", cwd=root) or default)


# --------------------------------------------------------------------------
# another interpreter (check-cross, check-provenance)
# --------------------------------------------------------------------------
def version_of(python: str) -> str | None:
    """'X.Y' of an interpreter, None if it does not run."""
    try:
        out = subprocess.run([python, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def find_python(versions: list[str]) -> str | None:
    """An interpreter of the first of ``versions`` ('X.Y') found among pyenv's or on PATH."""
    pyenv = _out("pyenv", "root")
    roots = [Path(pyenv) / "versions"] if pyenv else []
    for xy in versions:
        found = [str(p) for r in roots for p in sorted(r.glob(f"{xy}.*/bin/python3"))]
        found += [w for w in (shutil.which(f"python{xy}"),) if w]
        for candidate in found:
            if version_of(candidate) == xy:
                return candidate
    return None


def venv_of(python: str) -> Path:
    """The locked environment of ``python`` (made now if missing: ``make env PYTHON=``)."""
    env = clean_env()
    subprocess.run(["make", "env", f"PYTHON={python}"], cwd=ROOT, env=env, check=True)
    out = subprocess.run(["make", "-s", "print-venv", f"PYTHON={python}"], cwd=ROOT, env=env,
                         check=True, capture_output=True, text=True).stdout.strip()
    return (ROOT / out).resolve()
