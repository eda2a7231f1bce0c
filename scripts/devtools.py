"""Headless Chromium driven through the DevTools protocol: open a page, wait for it, read it.

The book's browser checks (every built page, the animations, JupyterLab) and its PDF
(``scripts/build_pdf.py``) use this one driver. Chromium is started with
``--remote-debugging-pipe``: the protocol's JSON messages travel over two pipes (the browser
reads file descriptor 3 and writes 4), so no port, no websocket and no package beyond the
standard library is needed. A check waits for what the page itself reports (an element, a
promise), with a generous deadline in real time, never for a virtual-time budget: a loaded
machine makes a page slower, not its check wrong.

Usage::

    with Browser(find_chromium(), profile_dir) as browser:
        page = browser.new_page()
        page.navigate(Path("index.html").resolve().as_uri())
        report = page.wait_for("document.getElementById('report')?.textContent", 120)
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import shutil
import signal
import threading
import time
from pathlib import Path

#: Flags of every headless Chromium started here (a user-data dir and the pipe are added).
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-dev-shm-usage",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--no-first-run",
    "--no-default-browser-check",
    "--mute-audio",
    "--hide-scrollbars",
    # a page in a tab that is not in front, or a loaded machine, must not slow its timers down
    "--disable-background-timer-throttling",
    "--disable-backgrounding-occluded-windows",
    "--disable-renderer-backgrounding",
]

#: Name resolution disabled: a page opened from the file system loads nothing from the network.
OFFLINE = "--host-resolver-rules=MAP * ~NOTFOUND"

#: Seconds a protocol command may take before :class:`DevToolsError` (a page's own waiting has
#: its own deadline, given by the caller).
COMMAND_TIMEOUT = 120

#: Seconds Chromium may take to start and answer its first command.
START_TIMEOUT = 120


class DevToolsError(RuntimeError):
    """Chromium failed, answered a command with an error, or did not answer in time."""


def find_chromium():
    """The path of a Chromium (or Chrome) executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _high_fd(fd):
    """A close-on-exec duplicate of ``fd`` numbered 10 or more (never 3 or 4), and ``fd`` closed."""
    new = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
    os.close(fd)
    return new


def _group_left(pgid):
    """Whether a process of the group ``pgid`` still runs (a zombie does not count)."""
    for entry in os.listdir("/proc") if os.path.isdir("/proc") else ():
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as f:
                fields = f.read().rsplit(b")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != b"Z":
            return True
    return False


class Browser:
    """One headless Chromium, driven over ``--remote-debugging-pipe``.

    Parameters
    ----------
    chromium : str
        The executable (:func:`find_chromium`).
    profile : path-like
        A new, empty directory for the browser's user data.
    flags : sequence of str, optional
        Flags added to :data:`CHROMIUM_FLAGS` (``OFFLINE`` is not added by itself).
    env : dict, optional
        The browser's environment (default: this process's).
    log : path-like, optional
        Where the browser's own output goes (default: discarded).

    The browser is closed by :meth:`close` (also on leaving a ``with`` block), which ends
    whatever is left of its process group.
    """

    def __init__(self, chromium, profile, flags=(), env=None, log=None):
        profile = Path(profile)
        profile.mkdir(parents=True, exist_ok=True)
        args = [chromium, *CHROMIUM_FLAGS, *flags]
        args += [f"--user-data-dir={profile}", "--remote-debugging-pipe", "about:blank"]
        to_browser, from_browser = os.pipe(), os.pipe()
        child_in, self._out = _high_fd(to_browser[0]), _high_fd(to_browser[1])
        self._in, child_out = _high_fd(from_browser[0]), _high_fd(from_browser[1])
        output = os.devnull if log is None else str(log)
        actions = [
            (os.POSIX_SPAWN_OPEN, 0, os.devnull, os.O_RDONLY, 0),
            (os.POSIX_SPAWN_OPEN, 1, output, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644),
            (os.POSIX_SPAWN_DUP2, 1, 2),
            (os.POSIX_SPAWN_DUP2, child_in, 3),
            (os.POSIX_SPAWN_DUP2, child_out, 4),
        ]
        try:
            # a session of its own, so that close() ends the browser's helper processes too
            self.pid = os.posix_spawn(
                chromium, args, dict(os.environ if env is None else env),
                file_actions=actions, setsid=True,
            )  # fmt: skip
        finally:
            os.close(child_in)
            os.close(child_out)
        self._lock = threading.Lock()  # the table of commands waiting for their answers
        self._write_lock = threading.Lock()  # one message at a time into the pipe
        self._next_id = 0
        self._waiting = {}  # command id -> [threading.Event, message or None]
        self._sessions = {}  # session id -> Page
        self._dead = None  # why the connection ended, once it has
        self._status = None
        self._reader = threading.Thread(target=self._read, name="devtools-reader", daemon=True)
        self._reader.start()
        try:
            self.version = self.send("Browser.getVersion", timeout=START_TIMEOUT)["product"]
        except BaseException:
            self.close()
            raise

    # -- the connection ---------------------------------------------------------------------

    def _read(self):
        buffer = b""
        try:
            while True:
                chunk = os.read(self._in, 1 << 16)
                if not chunk:
                    break
                buffer += chunk
                *messages, buffer = buffer.split(b"\0")
                for raw in messages:
                    self._dispatch(json.loads(raw))
        except OSError:
            pass
        finally:
            with self._lock:
                self._dead = self._dead or "Chromium closed its DevTools pipe (it exited)"
                for slot in self._waiting.values():
                    slot[0].set()

    def _dispatch(self, message):
        if "id" in message:
            with self._lock:
                slot = self._waiting.get(message["id"])
            if slot is not None:
                slot[1] = message
                slot[0].set()
            return
        page = self._sessions.get(message.get("sessionId"))
        if page is not None:
            page._event(message["method"], message.get("params", {}))

    def send(self, method, params=None, session=None, timeout=COMMAND_TIMEOUT):
        """Send one command and wait (at most ``timeout`` seconds) for its result."""
        with self._lock:
            if self._dead:
                raise DevToolsError(f"{method}: {self._dead}")
            self._next_id += 1
            key = self._next_id
            slot = self._waiting[key] = [threading.Event(), None]
        message = {"id": key, "method": method, "params": params or {}}
        if session is not None:
            message["sessionId"] = session
        data = json.dumps(message).encode() + b"\0"
        try:
            with self._write_lock:
                while data:
                    data = data[os.write(self._out, data) :]
        except OSError as exc:
            with self._lock:
                self._waiting.pop(key, None)
            raise DevToolsError(
                f"{method}: Chromium closed its DevTools pipe ({exc}; exit status {self.poll()})"
            ) from exc
        answered = slot[0].wait(timeout)
        with self._lock:
            self._waiting.pop(key, None)
        reply = slot[1]
        if reply is None:
            why = self._dead if answered else f"no answer within {timeout} s"
            raise DevToolsError(f"{method}: {why}")
        if "error" in reply:
            raise DevToolsError(f"{method}: {reply['error'].get('message', reply['error'])}")
        return reply.get("result", {})

    # -- pages ------------------------------------------------------------------------------

    def new_page(self, url="about:blank"):
        """A new tab, attached, with its console and errors recorded (:class:`Page`)."""
        target = self.send("Target.createTarget", {"url": url})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})
        page = Page(self, target, session["sessionId"])
        self._sessions[page.session] = page
        for domain in ("Page", "Runtime", "Log", "Inspector"):
            page.call(f"{domain}.enable")
        return page

    # -- the end ----------------------------------------------------------------------------

    def poll(self):
        """The browser's exit status once it has ended, else None."""
        if self._status is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                self._status = os.waitstatus_to_exitcode(status)
        return self._status

    def close(self, timeout=20):
        """Ask the browser to close, wait a little, then end its process group."""
        if not self._dead:
            try:
                self.send("Browser.close", timeout=timeout)
            except DevToolsError:
                pass
        deadline = time.monotonic() + timeout
        while self.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        try:
            os.killpg(self.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        while self.poll() is None:
            time.sleep(0.02)
        # the helpers die of the signal in their own time: wait (a little) until they are gone
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and _group_left(self.pid):
            time.sleep(0.05)
        for fd in (self._out, self._in):
            try:
                os.close(fd)
            except OSError:
                pass
        self._reader.join(timeout=5)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


#: Words of the DevTools errors of an evaluation that met a navigation (its context destroyed,
#: or the target navigated away while it ran): the page is still there, poll it again.
_NAVIGATING = ("context", "navigated")


class Page:
    """One tab of a :class:`Browser`; ``errors`` lists its console errors and exceptions."""

    def __init__(self, browser, target, session):
        self.browser, self.target, self.session = browser, target, session
        self.errors = []
        self.crashed = False

    def _event(self, method, params):
        if method == "Runtime.consoleAPICalled" and params["type"] in ("error", "assert"):
            args = [a.get("value", a.get("description", "")) for a in params["args"]]
            self.errors.append(f"console.{params['type']}: {' '.join(map(str, args))}")
        elif method == "Runtime.exceptionThrown":
            details = params["exceptionDetails"]
            text = details.get("exception", {}).get("description", details.get("text"))
            self.errors.append(f"uncaught: {text}")
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            entry = params["entry"]
            self.errors.append(f"log: {entry['text']} {entry.get('url', '')}".strip())
        elif method == "Inspector.targetCrashed":
            self.crashed = True

    def call(self, method, timeout=COMMAND_TIMEOUT, **params):
        """A command of this tab (``Page.navigate``, ``Runtime.evaluate``, ...): its result."""
        return self.browser.send(method, params, session=self.session, timeout=timeout)

    def navigate(self, url, timeout=COMMAND_TIMEOUT):
        """Start loading ``url`` (returns once the navigation is under way, not loaded)."""
        result = self.call("Page.navigate", timeout=timeout, url=url)
        if result.get("errorText"):
            raise DevToolsError(f"cannot open {url}: {result['errorText']}")
        return result

    def evaluate(self, expression, timeout=COMMAND_TIMEOUT):
        """The value of a JavaScript expression in the page (a promise is awaited)."""
        result = self.call(
            "Runtime.evaluate",
            timeout=timeout,
            expression=expression,
            awaitPromise=True,
            returnByValue=True,
        )
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            text = details.get("exception", {}).get("description", details.get("text"))
            raise DevToolsError(f"{expression[:80]!r} threw: {text}")
        return result["result"].get("value")

    def wait_for(self, expression, seconds, interval=0.1):
        """Poll ``expression`` until it is truthy (returns its value) or ``seconds`` pass (None).

        A navigation under way (a page that redirects, as the book's root ``index.html`` does)
        can destroy the context an evaluation runs in, or answer it with "Inspected target
        navigated or closed"; that poll counts as falsy. A crash of the page's renderer or the
        end of the browser ends the wait with :class:`DevToolsError`.
        """
        deadline = time.monotonic() + seconds
        while True:
            if self.crashed:
                raise DevToolsError("the page's renderer crashed")
            try:
                value = self.evaluate(expression, timeout=max(1.0, deadline - time.monotonic()))
            except DevToolsError as exc:
                message = str(exc).lower()
                if not any(word in message for word in _NAVIGATING) or self.browser._dead:
                    raise
                value = None
            if value:
                return value
            if time.monotonic() >= deadline:
                return None
            time.sleep(interval)

    def print_pdf(self, path, timeout=COMMAND_TIMEOUT, **options):
        """Print the page to a PDF file at ``path`` (options of ``Page.printToPDF``)."""
        stream = self.call(
            "Page.printToPDF", timeout=timeout, transferMode="ReturnAsStream", **options
        )["stream"]
        with open(path, "wb") as out:
            while True:
                chunk = self.call("IO.read", handle=stream, size=1 << 20)
                data = chunk.get("data", "")
                out.write(base64.b64decode(data) if chunk.get("base64Encoded") else data.encode())
                if chunk.get("eof"):
                    break
        self.call("IO.close", handle=stream)
        return Path(path)

    def close(self):
        """Close the tab."""
        self.browser._sessions.pop(self.session, None)
        self.browser.send("Target.closeTarget", {"targetId": self.target})
