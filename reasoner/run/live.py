"""The live view of a run: its page served on 127.0.0.1, the run streamed to it as server-sent events.

``tacnav run --view`` and ``tacnav shell --scenario ... --view`` start a
:class:`LiveServer`: a standard-library HTTP server in a thread of its own,
bound to the loopback address only, on a free port. It serves

``/``         the run's page (:func:`reasoner.run.viewer.run_html`) in live mode;
``/events``   the run's events (:mod:`reasoner.run.recording`) as server-sent
              events, from the first (or from the one after ``Last-Event-ID``,
              so that a reconnecting page misses nothing), until the run ends.

The events go through a :class:`Feed`, which only keeps them: a page that
connects late gets them all, a page that is closed (or never opened) changes
nothing in the run, and the run never waits for a page. A run made in another
process (``tacnav run`` makes its run in a child) writes its events to a file
(:func:`reasoner.run.recording.file_sink`) that :func:`follow_file` reads into
the feed. Requests naming another host than ``127.0.0.1`` or ``localhost`` (a
name rebound to this machine by a web page) are refused; the events carry no
CORS header, so that no page of another origin reads them.
:meth:`LiveServer.close` ends the feed (the pages get the last events
and their streams end), stops the server and joins its threads.
"""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from . import viewer

__all__ = ["HOST", "Feed", "LiveServer", "follow_file"]

#: The only address the live view listens on.
HOST = "127.0.0.1"


class Feed:
    """The events of a run, kept in order; readers wait for new ones (thread-safe)."""

    def __init__(self):
        self._events: list[str] = []
        self._cond = threading.Condition()
        self.closed = False

    def publish(self, event: dict) -> None:
        """Add an event (a JSON-able dict)."""
        text = json.dumps(event, separators=(",", ":"), allow_nan=False)
        with self._cond:
            self._events.append(text)
            self._cond.notify_all()

    def close(self) -> None:
        """No more events: readers get what is left, then the end."""
        with self._cond:
            self.closed = True
            self._cond.notify_all()

    def __len__(self):
        with self._cond:
            return len(self._events)

    def read(self, start: int, timeout: float) -> tuple[list[str], bool]:
        """The events from index ``start`` (waiting up to ``timeout`` s for one), and whether the feed is over."""
        with self._cond:
            if start >= len(self._events) and not self.closed:
                self._cond.wait(timeout)
            return self._events[start:], self.closed


class _Handler(BaseHTTPRequestHandler):
    server_version = "tacnav-live"
    timeout = 10  # a page that stops reading does not hold the server

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass

    def do_GET(self):  # noqa: N802 - the base class's name
        port = self.server.server_address[1]
        if self.headers.get("Host") not in (f"{HOST}:{port}", f"localhost:{port}"):
            self.send_error(403, "the live view answers requests for 127.0.0.1 only")  # a name rebound to 127.0.0.1
            return
        path = self.path.split("?", 1)[0]
        if path in ("/", "/index.html", "/run.html"):
            body = self.server.page().encode("utf-8")
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)
        elif path == "/events":
            self._events()
        elif path == "/favicon.ico":  # asked for by every browser: none, and no error
            self.send_response(204)
            self.end_headers()
        else:
            self.send_error(404, "not found")

    def _events(self):
        try:
            start = int(self.headers.get("Last-Event-ID", "-1")) + 1
        except ValueError:
            start = 0
        self.send_response(200)
        self.send_header("Content-Type", "text/event-stream")
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        feed: Feed = self.server.feed
        self.server.connected.set()
        try:
            self.wfile.write(b"retry: 500\n\n")
            self.wfile.flush()
            while not self.server.stopping:
                events, over = feed.read(start, 0.5)
                for i, text in enumerate(events, start):
                    self.wfile.write(f"id: {i}\ndata: {text}\n\n".encode("utf-8"))
                start += len(events)
                if events:
                    self.wfile.flush()
                elif over:
                    break
        except OSError:  # the page went away: nothing changes in the run
            pass


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    block_on_close = True
    allow_reuse_address = True


class LiveServer:
    """The live view's HTTP server on ``127.0.0.1:port`` (``port=0``: a free one), in a thread.

    >>> with LiveServer(Feed()) as server:
    ...     server.url.startswith("http://127.0.0.1:")
    True
    """

    def __init__(self, feed: Feed, *, title: str = "tacnav live", port: int = 0):
        self.feed = feed
        self._title = title
        self._httpd = _Server((HOST, port), _Handler)
        self._httpd.feed = feed
        self._httpd.stopping = False
        self._httpd.page = self.page
        self._httpd.connected = threading.Event()
        self._thread = threading.Thread(target=self._httpd.serve_forever, kwargs={"poll_interval": 0.2},
                                        name="tacnav-live", daemon=True)
        self._thread.start()

    @property
    def port(self) -> int:
        return self._httpd.server_address[1]

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}/"

    def wait_for_page(self, timeout: float | None = None) -> bool:
        """Wait until a page follows the events (at most ``timeout`` s); whether one does."""
        return self._httpd.connected.wait(timeout)

    def page(self) -> str:
        """The page: it gets everything, the map included, from ``/events``."""
        return viewer.run_html({"title": self._title}, live={"events": "/events"})

    def close(self, *, linger: float = 2.0) -> None:
        """End the feed, let the open pages read its last events (at most ``linger`` s), stop the server."""
        self.feed.close()
        self._httpd.shutdown()
        timer = threading.Timer(linger, setattr, (self._httpd, "stopping", True))
        timer.start()
        self._httpd.server_close()  # joins the handlers: their streams end with the feed, or at linger
        timer.cancel()
        self._thread.join(5)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def follow_file(path, feed: Feed, *, done: threading.Event, poll: float = 0.05) -> threading.Thread:
    """Read the events a run appends to ``path`` (one JSON per line) into ``feed``, in a thread.

    The thread ends once ``done`` is set and the file is read to its end; a line
    that is not JSON (a run killed while writing) is left out.
    """
    path = Path(path)

    def follow():
        pos = 0
        rest = b""
        while True:
            finished = done.is_set()
            try:
                with open(path, "rb") as f:
                    f.seek(pos)
                    chunk = f.read()
            except FileNotFoundError:
                chunk = b""
            pos += len(chunk)
            lines = (rest + chunk).split(b"\n")
            rest = lines.pop()
            for line in lines:
                try:
                    feed.publish(json.loads(line))
                except ValueError:
                    pass
            if finished and not chunk:
                return
            if not chunk:
                time.sleep(poll)

    thread = threading.Thread(target=follow, name="tacnav-live-file", daemon=True)
    thread.start()
    return thread
