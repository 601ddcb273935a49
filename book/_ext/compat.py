"""Every use the build makes of another package's internals, each behind a version check.

Nothing else in ``book/_ext``, ``tools``, ``bench``, ``.ci`` or ``nav`` uses a
private name of myst-nb, jupyter-cache, jupyter-book, Sphinx, docutils (or of
the other packages named here), nor patches one of their classes or modules
(``tests/test_compat.py`` checks it with ``ast``). Each function below says
what it relies on; each first calls ``require`` for the packages whose
internals it touches, which stops the build with one line naming the package,
its installed version and the range the code was written for (``TESTED``:
the versions of ``uv.lock``, up to the next minor release).

The ranges are kept here and not as upper bounds in ``pyproject.toml``: a
changed requirement there makes ``uv sync --locked`` refuse the lock until
``uv lock`` re-resolves it, which needs the package index (``uv lock
--offline`` fails here for want of the index pages in the local cache), and
``uv.lock`` pins every one of these packages already.

The touchpoints (13; the 9 of myst-nb's glue, which the results record once
wrapped, went with issue 22: the record is written by the chapters' kernels):

* ``jupyter_book(argv)``, jupyter-book's command line with three changes
  (this was ``jb.py``): ``jupyter_book.sphinx.get_final_config`` wrapped to
  add the extensions ``cache_only`` and ``numref_cache``,
  ``jupyter_book.sphinx.build_sphinx`` wrapped to pass ``jobs`` (``BOOK_JOBS``,
  parallel reading: the CLI has no ``-j``), and the ``setup`` of
  sphinx-multitoc-numbering, sphinx-mathjax-offline and
  sphinx-jupyterbook-latex wrapped to declare them parallel-safe (5).
  jupyter-book's own configuration output (``jupyter-book config sphinx``)
  plus ``sphinx-build`` does not serve: it writes a second configuration
  (``conf.py`` beside ``_config.yml``, in the work tree) that must be kept in
  step with ``_config.yml``; ``build_sphinx`` also rewrites ``latex_documents``
  from the table of contents after Sphinx starts and runs ``make all-pdf`` for
  the PDF, both of which the build would have to copy; and the three
  extensions would still need their parallel-safety declared.
* ``cache_only``: myst-nb's ``NotebookClientCache.start_client`` wrapped (a
  chapter missing from the cache is an error), jupyter-cache's
  ``NbCacheRecord.touch`` made a no-op (a read writes no database) (2).
* ``numref_domain``: Sphinx's ``StandardDomain._resolve_numref_xref`` given
  another environment (1).
* ``notebook_hashkey``: jupyter-cache's ``create_hashed_notebook`` called
  without a cache (its hash does not use one) (1); ``pool_workers``: the
  ``_processes`` of a ``concurrent.futures`` pool (1).
* ``add_toc_page``: sphinx-external-toc's ``external_site_map`` (1);
  ``drop_thebe_scripts``: the ``filename``/``attributes`` of Sphinx's
  ``_JavaScript`` assets in the page context (1); ``set_pdf_button``:
  sphinx-book-theme's ``header_buttons`` context (1).
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata
import os
import sys
from typing import Any, Callable

TESTED = {
    "jupyter-book": ("1.0.4", "1.1"),
    "myst-nb": ("1.4", "1.5"),
    "jupyter-cache": ("1.0.1", "1.1"),
    "sphinx": ("7.4", "7.5"),
    "sphinx-external-toc": ("1.1", "1.2"),
    "sphinx-book-theme": ("1.3", "1.4"),
    "sphinx-multitoc-numbering": ("0.1.3", "0.2"),
    "sphinx-mathjax-offline": ("0.0.2", "0.1"),
    "sphinx-jupyterbook-latex": ("1.0", "1.1"),
    "python": ("3.11", "3.14"),
}
"""{distribution: (lowest version, first version not allowed)}"""


class IncompatibleVersion(RuntimeError):
    """A package whose internals the build uses is outside its tested range."""


def _version(dist: str) -> str:
    if dist == "python":
        return "%d.%d.%d" % sys.version_info[:3]
    return importlib.metadata.version(dist)


def _key(v: str) -> tuple[int, ...]:
    out = []
    for part in v.split("."):
        digits = "".join(c for c in part if c.isdigit()) if part[:1].isdigit() else ""
        if not digits:
            break
        out.append(int(digits))
    return tuple(out)


@functools.cache
def require(dist: str) -> None:
    """Raise ``IncompatibleVersion`` unless ``dist`` is within ``TESTED[dist]``."""
    low, high = TESTED[dist]
    got = _version(dist)
    if not _key(low) <= _key(got) < _key(high):
        raise IncompatibleVersion(
            f"{dist} {got} is installed, but book/_ext/compat.py uses its internals and is written for "
            f"{dist} >={low},<{high} (uv.lock): run `make env`, or adapt book/_ext/compat.py to {dist} {got}")


# --------------------------------------------------------------------------
# jupyter-book's command line (was jb.py)
# --------------------------------------------------------------------------
PARALLEL_SAFE = ("sphinx_multitoc_numbering", "sphinx-mathjax-offline", "sphinx_jupyterbook_latex")
# They are safe: sphinx-multitoc-numbering only replaces
# TocTreeCollector.assign_section_numbers, which runs in the main process after
# all chapters are read; sphinx-mathjax-offline only sets mathjax_path and
# copies the MathJax files at build-finished; sphinx-jupyterbook-latex only
# adds doctree transforms that read the environment (set up at
# builder-inited, before the worker processes fork).


def jupyter_book(argv: list[str], extensions: tuple[str, ...] = ("cache_only", "numref_cache")) -> int:
    """``jupyter-book ARGV`` with ``extensions`` added, ``BOOK_JOBS`` reading processes."""
    try:
        for dist in ("jupyter-book", "sphinx", "sphinx-multitoc-numbering", "sphinx-mathjax-offline",
                     "sphinx-jupyterbook-latex"):
            require(dist)
    except IncompatibleVersion as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    import jupyter_book.sphinx
    from jupyter_book.cli.main import main

    get_final_config, build_sphinx = jupyter_book.sphinx.get_final_config, jupyter_book.sphinx.build_sphinx

    def final_config(*args: Any, **kwargs: Any) -> Any:
        config, meta = get_final_config(*args, **kwargs)
        config["extensions"] = [*config.get("extensions", []), *extensions]
        return config, meta

    def parallel_build_sphinx(*args: Any, **kwargs: Any) -> Any:
        kwargs["jobs"] = int(os.environ.get("BOOK_JOBS") or os.cpu_count() or 1)
        return build_sphinx(*args, **kwargs)

    jupyter_book.sphinx.get_final_config = final_config
    jupyter_book.sphinx.build_sphinx = parallel_build_sphinx
    for name in PARALLEL_SAFE:
        module = importlib.import_module(name)
        module.setup = functools.partial(_parallel_safe_setup, module.setup)
    sys.argv = [sys.argv[0], *argv]
    return main()


def _parallel_safe_setup(setup: Callable[[Any], Any], app: Any) -> dict[str, Any]:
    return {**(setup(app) or {}), "parallel_read_safe": True, "parallel_write_safe": True}


# --------------------------------------------------------------------------
# the execution cache, read only (cache_only.py)
# --------------------------------------------------------------------------
def cache_only(not_cached: Callable[[str], Exception]) -> None:
    """Make myst-nb's cached execution raise ``not_cached(path)`` on a cache miss, and read without writing."""
    require("myst-nb")
    require("jupyter-cache")
    from jupyter_cache import get_cache
    from jupyter_cache.cache.db import NbCacheRecord
    from myst_nb.core.execute.cache import NotebookClientCache

    original = NotebookClientCache.start_client
    if getattr(original, "cache_only", False):
        return

    def start_client(self: Any) -> Any:
        cache = get_cache(self.nb_config.execution_cache_path or ".jupyter_cache")
        try:
            cache.match_cache_notebook(self.notebook)
        except KeyError:
            raise not_cached(str(self.path)) from None
        return original(self)

    start_client.cache_only = True  # type: ignore[attr-defined]
    NotebookClientCache.start_client = start_client
    NbCacheRecord.touch = staticmethod(lambda pk, db: None)


def notebook_hashkey(nb: Any) -> str:
    """jupyter-cache's key of notebook ``nb`` (the one myst-nb looks up), without a cache."""
    require("jupyter-cache")
    from jupyter_cache.cache.main import JupyterCacheBase

    return JupyterCacheBase.create_hashed_notebook(None, nb)[1]  # type: ignore[arg-type]


def pool_workers(pool: Any) -> list[Any]:
    """The worker processes of a ``concurrent.futures.ProcessPoolExecutor``."""
    require("python")
    return list((getattr(pool, "_processes", None) or {}).values())


# --------------------------------------------------------------------------
# Sphinx: numref resolution
# --------------------------------------------------------------------------
def numref_domain(app: Any, wrap_env: Callable[[Any], Any]) -> None:
    """Replace the std domain by one whose numref resolver sees ``wrap_env(env)``."""
    require("sphinx")
    from sphinx.domains.std import StandardDomain

    base = app.registry.domains.get("std", StandardDomain)

    class NumrefStandardDomain(base):  # type: ignore[valid-type, misc]
        def _resolve_numref_xref(self, env: Any, *args: Any) -> Any:
            return super()._resolve_numref_xref(wrap_env(env), *args)

    app.add_domain(NumrefStandardDomain, override=True)


# --------------------------------------------------------------------------
# the site: the table of contents, scripts and buttons of a page
# --------------------------------------------------------------------------
def add_toc_page(config: Any, docname: str, caption: str) -> None:
    """Append ``docname`` to sphinx-external-toc's table of contents, as its own part."""
    require("sphinx-external-toc")
    from sphinx_external_toc.api import Document, FileItem, TocTree

    site_map = config.external_site_map
    site_map[docname] = Document(docname)
    site_map.root.subtrees.append(TocTree([FileItem(docname)], caption=caption, numbered=False, titlesonly=True))


def drop_thebe_scripts(context: dict[str, Any]) -> None:
    """Remove sphinx-thebe's loader and its CDN address from a page's scripts."""
    require("sphinx")
    context["script_files"] = [
        js for js in context.get("script_files", [])
        if "THEBE_JS_URL" not in getattr(js, "attributes", {}).get("body", "")
        and not str(getattr(js, "filename", "") or "").endswith("sphinx-thebe.js")
    ]


def set_pdf_button(context: dict[str, Any], url: str | None, tooltip: str) -> None:
    """sphinx-book-theme's download menu: the PDF button links ``url`` (None: no PDF button)."""
    require("sphinx-book-theme")
    for group in context.get("header_buttons", []):
        if group.get("label") != "download-buttons":
            continue
        buttons = [b for b in group.get("buttons", []) if b.get("label") != "download-pdf-button"]
        if url is not None:
            buttons.append({"type": "link", "url": url, "text": ".pdf", "tooltip": tooltip,
                            "icon": "fas fa-file-pdf", "label": "download-pdf-button"})
        group["buttons"] = buttons


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    sys.exit(jupyter_book(sys.argv[1:]))
