"""``jupyter-book build`` with Sphinx's parallel reading switched on, reading
chapter outputs only from the execution cache.

Jupyter Book 1's command line has no ``-j`` option, although its
``build_sphinx`` accepts ``jobs``. With parallel reading, myst-nb executes
the outdated chapters in separate processes, one per core, which roughly
halves a cold build on two cores. ``BOOK_JOBS`` sets the number of processes
(default: the number of cores; 1 = serial). Every other argument is passed to
the ``jupyter-book`` command line unchanged.

The extension ``cache_only`` (beside this file) is added to every build:
Sphinx never executes a chapter (``preexec.py`` has done it before), and a
chapter missing from the cache is an error. So is ``numref_cache``: a
``{numref}`` does not unpickle its target page again for every reference.

Usage: python book/_ext/jb.py build book --config ... [jupyter-book options]
"""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

import jupyter_book.sphinx
from jupyter_book.cli.main import main

sys.path.insert(0, str(Path(__file__).resolve().parent))
_build_sphinx = jupyter_book.sphinx.build_sphinx
_get_final_config = jupyter_book.sphinx.get_final_config


def _config_with_cache_only(*args, **kwargs):
    config, meta = _get_final_config(*args, **kwargs)
    config["extensions"] = [*config.get("extensions", []), "cache_only", "numref_cache"]
    return config, meta


jupyter_book.sphinx.get_final_config = _config_with_cache_only


def _parallel_build_sphinx(*args, **kwargs):
    kwargs["jobs"] = int(os.environ.get("BOOK_JOBS") or os.cpu_count() or 1)
    return _build_sphinx(*args, **kwargs)


jupyter_book.sphinx.build_sphinx = _parallel_build_sphinx

# Three extensions do not declare themselves parallel-safe, so Sphinx would
# fall back to a serial read. They are safe, and we say so:
# * sphinx-multitoc-numbering (loaded by Jupyter Book) only replaces
#   TocTreeCollector.assign_section_numbers, which runs in the main process
#   after all chapters are read;
# * sphinx-mathjax-offline only sets mathjax_path and copies the MathJax files
#   at build-finished;
# * sphinx-jupyterbook-latex only adds doctree transforms that read the
#   environment (set up at builder-inited, before the worker processes fork).
SAFE = {"parallel_read_safe": True, "parallel_write_safe": True}


def _declare_parallel_safe(module_name: str) -> None:
    module = importlib.import_module(module_name)
    original = module.setup

    def setup(app):
        metadata = original(app) or {}
        return {**metadata, **SAFE}

    module.setup = setup


for _name in ("sphinx_multitoc_numbering", "sphinx-mathjax-offline", "sphinx_jupyterbook_latex"):
    _declare_parallel_safe(_name)

if __name__ == "__main__":
    sys.exit(main())
