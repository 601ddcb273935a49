"""`make preview`: serve the site on localhost, rebuild on save, reload the page.

``preview.py ROOT [--port N] [--host H] [--interval S]`` (README, "Writing with
make preview"): what ``quarto preview`` and ``sphinx-autobuild`` do, through the
book's own pipeline (``make html``, whose publish step swaps a whole site in, so
a half-built site is never served) and the standard library only. The sources
polled are the Makefile's (``book_sources.files``). Each served HTML page
carries a script that polls ``/__preview_version`` and reloads when a build
succeeded, or shows a bar when one failed. SIGINT or SIGTERM stops the watcher,
the server and a build under way (exit status 0).
"""

from __future__ import annotations

import argparse
import functools
import http.server
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import book_sources  # beside this file (the sources: mk/sources.mk)

VERSION_PATH = "/__preview_version"
RELOAD_SCRIPT = """<script>/* make preview: reload on rebuild */
(function () {
  var seen = %d, bar = null;
  function show(text) {
    if (!bar) { bar = document.createElement("div"); bar.id = "preview-status";
      bar.style.cssText = "position:fixed;bottom:0;left:0;right:0;z-index:9999;padding:4px 8px;" +
        "font:13px sans-serif;background:#b00020;color:#fff"; document.body.appendChild(bar); }
    bar.textContent = text; bar.hidden = !text;
  }
  function poll() {
    fetch("%s", {cache: "no-store"}).then(function (r) { return r.json(); }).then(function (s) {
      if (s.version !== seen) { location.reload(); return; }
      show(s.state === "failed" ? "make preview: " + s.message : "");
      setTimeout(poll, 1000);
    }).catch(function () { setTimeout(poll, 2000); });
  }
  setTimeout(poll, 1000);
})();
</script>"""


class State:
    """The version the pages poll, and the outcome of the last build."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.version = 0
        self.state = "building"
        self.message = ""

    def set(self, state: str, message: str = "", bump: bool = False) -> None:
        with self.lock:
            self.state, self.message = state, message
            self.version += bump

    def as_json(self) -> bytes:
        with self.lock:
            return json.dumps({"version": self.version, "state": self.state,
                               "message": self.message}).encode()


def snapshot(root: Path) -> dict[str, tuple[int, int]]:
    """{relative path: (mtime_ns, size)} of every source (mk/sources.mk: what make rebuilds on)."""
    out = {}
    for path in book_sources.files(root):
        try:
            st = path.stat()
        except OSError:
            continue
        out[path.relative_to(root).as_posix()] = (st.st_mtime_ns, st.st_size)
    return out


def changed(old: dict, new: dict) -> list[str]:
    return sorted(k for k in old.keys() | new.keys() if old.get(k) != new.get(k))


class Handler(http.server.SimpleHTTPRequestHandler):
    """Files of the site, HTML pages with the reload script, the version."""

    state: State

    def do_GET(self) -> None:  # noqa: N802 (http.server's name)
        if self.path.split("?")[0] == VERSION_PATH:
            return self._send(self.state.as_json(), "application/json")
        path = Path(self.translate_path(self.path))
        if path.is_dir():
            if not self.path.split("?")[0].endswith("/"):
                return super().do_GET()  # the redirect to "dir/"
            path = path / "index.html"
        if path.suffix == ".html" and path.is_file():
            with self.state.lock:
                version = self.state.version
            page = path.read_bytes()
            script = (RELOAD_SCRIPT % (version, VERSION_PATH)).encode()
            at = page.rfind(b"</body>")
            page = page[:at] + script + page[at:] if at >= 0 else page + script
            return self._send(page, "text/html; charset=utf-8")
        return super().do_GET()

    def _send(self, body: bytes, kind: str) -> None:
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, format: str, *args) -> None:  # noqa: A002 (http.server's signature)
        pass  # the terminal shows the builds, not every request


class Builder:
    """Runs ``make html`` (one at a time) and records the outcome in ``state``."""

    def __init__(self, root: Path, state: State) -> None:
        self.root, self.state = root, state
        self.proc: subprocess.Popen | None = None
        self.stopping = False

    def build(self, why: str) -> bool:
        print(f"==> preview: {why}: make html", flush=True)
        self.state.set("building")
        env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL", "MFLAGS")}
        self.proc = subprocess.Popen(["make", "html"], cwd=self.root, env=env)
        code = self.proc.wait()
        self.proc = None
        if self.stopping:
            return False
        if code == 0:
            self.state.set("ok", bump=True)
            print("==> preview: site rebuilt; open pages reload", flush=True)
            return True
        self.state.set("failed", "the build failed (see the terminal); the page shows the last good site")
        print("==> preview: the build failed; the last good site is still served", flush=True)
        return False

    def stop(self) -> None:
        """Pass the interrupt on to a build under way and wait for it to stop."""
        self.stopping = True
        proc = self.proc
        if proc is not None and proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=120)
            except subprocess.TimeoutExpired:
                proc.terminate()
                proc.wait()


def watch(root: Path, builder: Builder, interval: float, stop: threading.Event) -> None:
    """Poll the sources; rebuild when they changed and stayed so for one more poll."""
    seen = snapshot(root)
    while not stop.wait(interval):
        now = snapshot(root)
        edits = changed(seen, now)
        if not edits:
            continue
        if stop.wait(min(interval, 0.3)) or changed(now, snapshot(root)):
            continue  # still being written: next round
        seen = now  # an edit during the build is seen at the next poll
        names = ", ".join(edits[:3]) + (f" and {len(edits) - 3} more" if len(edits) > 3 else "")
        builder.build(f"changed: {names}")


def serve(root: Path, host: str, port: int, state: State) -> http.server.ThreadingHTTPServer:
    site = root / "_build" / "html"
    handler = type("PreviewHandler", (Handler,), {"state": state})
    server = http.server.ThreadingHTTPServer((host, port), functools.partial(handler, directory=str(site)))
    server.daemon_threads = True
    threading.Thread(target=server.serve_forever, name="preview-server", daemon=True).start()
    return server


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # SIGTERM stops the preview as Ctrl-C does


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path, nargs="?", default=Path.cwd())
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--interval", type=float, default=1.0, help="seconds between polls of the sources")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, signal.default_int_handler)  # even if started with SIGINT ignored
    state, stop = State(), threading.Event()
    builder = Builder(root, state)
    try:
        builder.build("first build")
        server = serve(root, args.host, args.port, state)
        url = f"http://{args.host}:{server.server_address[1]}/"
        print(f"==> preview: serving _build/html at {url} (Ctrl-C stops)", flush=True)
        watch(root, builder, args.interval, stop)
    except KeyboardInterrupt:
        stop.set()
        builder.stop()
        print("\n==> preview: stopped", flush=True)
    except OSError as exc:  # the port is taken, the address is not local
        print(f"error: preview: cannot serve on {args.host}:{args.port}: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
