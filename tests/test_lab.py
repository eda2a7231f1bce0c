"""JupyterLab as a student starts it (`make lab`): a real server, its REST API, kernels, a browser.

Every test starts the README's command, ``make lab``, with a free loopback port, a random token
and ``--no-browser``, waits (bounded) until the server answers, and stops it through
``/api/shutdown``, then checks that no process it started (server, kernels) is left and that
the server's log shows no exception its handlers did not catch. The server
tests open a notebook of ``notebooks/`` and every MyST chapter of ``book/`` through the contents
API (a chapter must come back as a notebook: jupytext), run their cells in a kernel that the
server started, talking to it over the kernel's websocket, and save a chapter back. The browser
test opens the lab page in headless Chromium, driven through the DevTools protocol
(``scripts/devtools.py``), checks that the application shell loads with no console error, opens
a chapter as a double click does, and runs a tiny ipywidgets notebook: the slider renders,
follows the kernel, and a value typed into it reaches the kernel. It skips, saying why, when
Chromium is missing. The lab runs with an empty home directory, which must stay empty.

One server error is excused, and only as often as the server's log shows it: jupyter_server's
race of listing a kernel in the instant it starts (a 500 of ``GET /api/kernels`` that the
lab's next poll repairs; see ``_RACE_MESSAGES``).
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
import uuid
from contextlib import contextmanager
from pathlib import Path

import nbformat
import psutil
import pytest
import websocket
import yaml
from devtools import Browser

ROOT = Path(__file__).resolve().parents[1]

#: The notebook whose cells the server-started kernel runs (stored outputs are compared).
NOTEBOOK = "notebooks/screws.ipynb"
#: Seconds allowed for the server to answer, a cell to run, the lab page to load.
SERVER_START, CELL, PAGE = 90, 120, 90
#: Characters of the server's log that a failure shows (its end).
LOG_TAIL = 4000

_ANSI = re.compile(r"\x1b\[[0-9;]*m")

#: The server's record of an exception no handler caught: its first line and indented block.
_UNCAUGHT = re.compile(r"^\[E [^\]]*\] Uncaught exception (\S+) (\S+).*\n((?:[ \t].*\n?)*)", re.M)

#: The one server error the lab may show. jupyter_server 2.x puts a kernel that has just
#: started into its list one event-loop turn before it stamps the kernel's activity, so a
#: ``GET /api/kernels`` in that turn reads ``last_activity`` unset in ``kernel_model`` and
#: answers 500; the lab's next poll lists the kernel. Known upstream (jupyter/notebook#5345 for
#: the same window in the culler, jupyter-server/enterprise_gateway#1395 for the listing) and
#: not fixed in jupyter_server 2.21.3.
_RACE_MESSAGES = (
    "'last_activity' trait of a ServerKernelManager instance expected a datetime",
    "object has no attribute 'last_activity'",
)


def _toc_chapters():
    """The MyST chapters of book/ in the order of ``_toc.yml`` (root first)."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    docs = [toc["root"]] + [ch["file"] for part in toc["parts"] for ch in part["chapters"]]
    return [f"{doc}.md" for doc in docs if (ROOT / f"{doc}.md").is_file()]


def _is_text_notebook(path):
    return (ROOT / path).read_text().startswith("---\nfile_format: mystnb\n")


# --------------------------------------------------------------------------------------
# The server.
# --------------------------------------------------------------------------------------


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Lab:
    """A running ``make lab``: its port, token, REST calls and the processes it started."""

    def __init__(self, port, token, process, log_path):
        self.port, self.token, self.process, self.log_path = port, token, process, log_path
        self.url = f"http://127.0.0.1:{port}"
        self.seen = {}  # pid -> psutil.Process of every descendant ever observed
        self.cmdlines = {}  # pid -> its command line, as first observed

    def api(self, method, path, body=None, timeout=60):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(
            self.url + path,
            data=data,
            method=method,
            headers={"Authorization": f"token {self.token}", "Content-Type": "application/json"},
        )
        with urllib.request.urlopen(request, timeout=timeout) as response:
            text = response.read().decode()
        return json.loads(text) if text else None

    def server_log(self):
        """Everything the server has printed so far."""
        return self.log_path.read_text()

    def log_tail(self):
        """The end of the server's log (:data:`LOG_TAIL` characters), as a failure shows it."""
        return self.server_log()[-LOG_TAIL:]

    def record_processes(self):
        try:
            children = psutil.Process(self.process.pid).children(recursive=True)
        except psutil.NoSuchProcess:
            return
        for p in children:
            try:
                self.cmdlines.setdefault(p.pid, " ".join(p.cmdline()))
                self.seen[p.pid] = p
            except psutil.NoSuchProcess:
                pass

    def alive(self):
        """The processes of this lab still running (make itself, the server, its kernels)."""
        procs = [psutil.Process(self.process.pid)] if self.process.poll() is None else []
        running = []
        for p in procs + list(self.seen.values()):
            try:
                if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                    running.append(p)
            except psutil.NoSuchProcess:
                pass
        return running


def _make_lab_command(port):
    args = ["--no-browser", f"--ServerApp.port={port}", "--ServerApp.port_retries=0"]
    args += ["--LabApp.expose_app_in_browser=True"]  # the browser test drives the app
    if os.geteuid() == 0:  # CI runs as root; Jupyter refuses root without this
        args.append("--allow-root")
    return ["make", "--no-print-directory", "lab", "LAB_ARGS=" + " ".join(args)]


@contextmanager
def running_lab(tmp_path):
    """Start ``make lab`` on a free port with a token; yield a :class:`Lab`; stop it cleanly."""
    port, token = _free_port(), secrets.token_hex(16)
    env = {**os.environ, "JUPYTER_TOKEN": token}
    # An empty home directory: the lab must write nothing there (make lab keeps it all in .venv).
    home = tmp_path / "home"
    home.mkdir()
    env["HOME"] = str(home)
    # The test's layout and settings stay out of the student's (the lab would reopen its tabs).
    env["JUPYTERLAB_WORKSPACES_DIR"] = str(tmp_path / "workspaces")
    env["JUPYTERLAB_SETTINGS_DIR"] = str(tmp_path / "user-settings")
    log = open(tmp_path / "lab.log", "w+")  # noqa: SIM115 (closed below)
    process = subprocess.Popen(
        _make_lab_command(port),
        cwd=ROOT,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    lab = Lab(port, token, process, tmp_path / "lab.log")

    try:
        deadline = time.monotonic() + SERVER_START
        while True:
            if process.poll() is not None:
                pytest.fail(
                    f"make lab exited ({process.returncode}) before answering:\n{lab.log_tail()}"
                )
            try:
                status = lab.api("GET", "/api/status", timeout=5)
                break
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                if time.monotonic() > deadline:
                    pytest.fail(f"the lab did not answer in {SERVER_START} s:\n{lab.log_tail()}")
                time.sleep(0.3)
        assert "started" in status
        lab.record_processes()
        yield lab
        lab.record_processes()
        lab.api("POST", "/api/shutdown")
        try:
            process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            pytest.fail(f"make lab still runs 60 s after /api/shutdown:\n{lab.log_tail()}")
        assert process.returncode == 0, lab.log_tail()
        uncaught = unexplained_server_errors(lab.server_log())
        assert not uncaught, "the server raised:\n" + "\n".join(uncaught)
        deadline = time.monotonic() + 10
        while lab.alive() and time.monotonic() < deadline:
            time.sleep(0.2)
        left = [f"{p.pid} {lab.cmdlines.get(p.pid, 'make lab')[:120]}" for p in lab.alive()]
        assert not left, f"processes left after the lab stopped: {left}"
        written = sorted(str(p.relative_to(home)) for p in home.rglob("*"))
        assert not written, f"the lab wrote into the home directory: {written}"
    finally:
        lab.record_processes()
        if process.poll() is None:  # the test failed: stop the server, by force if need be
            try:
                lab.api("POST", "/api/shutdown", timeout=10)
                process.wait(timeout=30)
            except (OSError, subprocess.TimeoutExpired):
                pass
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=30)
        for p in lab.seen.values():
            try:
                p.kill()
            except psutil.NoSuchProcess:
                pass
        log.close()


def _is_kernel_list_race(method, path, block):
    last_line = block.strip().splitlines()[-1] if block.strip() else ""
    return (
        (method, path.split("?")[0]) == ("GET", "/api/kernels")
        and "in kernel_model" in block
        and any(message in last_line for message in _RACE_MESSAGES)
    )


def kernel_list_races(log):
    """How many times the server's log shows the upstream kernel-listing race (a 500)."""
    return sum(_is_kernel_list_race(*record) for record in _UNCAUGHT.findall(log))


def unexplained_server_errors(log):
    """The uncaught exceptions of the server's log, but the upstream kernel-listing race."""
    return [
        f"{method} {path}:\n{block}"
        for method, path, block in _UNCAUGHT.findall(log)
        if not _is_kernel_list_race(method, path, block)
    ]


def console_errors(errors, lab):
    """The browser's console errors, but the 500s of the upstream kernel-listing race: as many
    failed ``GET /api/kernels`` as the server's log shows that race, and no more."""
    failed_list = re.compile(
        r"log: Failed to load resource: the server responded with a status of 500 "
        rf"\(Internal Server Error\) {re.escape(lab.url)}/api/kernels(\?\d+)?$"
    )
    allowed = kernel_list_races(lab.server_log())
    left = []
    for error in errors:
        if allowed and failed_list.match(error):
            allowed -= 1
        else:
            left.append(error)
    return left


class Kernel:
    """A kernel started by the server (through a session), driven over its websocket."""

    def __init__(self, lab, path):
        session = lab.api(
            "POST",
            "/api/sessions",
            {"path": path, "type": "notebook", "name": "", "kernel": {"name": "python3"}},
        )
        self.id = session["kernel"]["id"]
        self.session = uuid.uuid4().hex
        url = f"ws://127.0.0.1:{lab.port}/api/kernels/{self.id}/channels?session_id={self.session}"
        self.ws = websocket.create_connection(
            url, header=[f"Authorization: token {lab.token}"], timeout=CELL
        )

    def execute(self, code):
        """Run ``code``; return the execute_reply content and the outputs, nbformat style."""
        msg_id = uuid.uuid4().hex
        header = {
            "msg_id": msg_id,
            "msg_type": "execute_request",
            "session": self.session,
            "username": "test",
            "version": "5.3",
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        }
        content = {"code": code, "silent": False, "store_history": True}
        content |= {"user_expressions": {}, "allow_stdin": False, "stop_on_error": True}
        message = {"header": header, "parent_header": {}, "metadata": {}, "content": content}
        self.ws.send(json.dumps(message | {"channel": "shell", "buffers": []}))
        reply, idle, outputs = None, False, []
        deadline = time.monotonic() + CELL
        while reply is None or not idle:
            if time.monotonic() > deadline:
                raise TimeoutError(f"no reply in {CELL} s to {code[:60]!r}")
            raw = self.ws.recv()
            if isinstance(raw, bytes):  # a message with binary buffers: never a reply to ours
                continue
            msg = json.loads(raw)
            if msg.get("parent_header", {}).get("msg_id") != msg_id:
                continue
            kind = msg["header"]["msg_type"]
            if msg["channel"] == "shell" and kind == "execute_reply":
                reply = msg["content"]
            elif kind == "status" and msg["content"]["execution_state"] == "idle":
                idle = True
            elif kind in ("stream", "display_data", "execute_result", "error"):
                outputs.append({"output_type": kind, **msg["content"]})
        return reply, outputs

    def close(self):
        self.ws.close()


def _sanitize(text):
    """The replacements of .nbval_sanitize.cfg (memory addresses, kernel cell file names)."""
    config = (ROOT / ".nbval_sanitize.cfg").read_text()
    pairs = re.findall(r"^regex: (.*)\nreplace: (.*)$", config, re.M)
    for pattern, replacement in pairs:
        text = re.sub(pattern, replacement, text)
    return text


def _summary(outputs):
    """What must be reproduced: stream text by stream, and the MIME types of each display."""
    streams, displays = {}, []
    for out in outputs:
        if out["output_type"] == "stream":
            streams[out["name"]] = streams.get(out["name"], "") + "".join(out["text"])
        elif out["output_type"] in ("display_data", "execute_result"):
            displays.append(sorted(out["data"]))
    return {name: _sanitize(text) for name, text in streams.items()}, displays


@pytest.fixture(scope="module")
def lab_dirs():
    """A scratch folder under _build (git-ignored), inside the server's root, removed after."""
    base = ROOT / "_build"
    base.mkdir(exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="lab-test-", dir=base))
    yield scratch
    shutil.rmtree(scratch, ignore_errors=True)


# --------------------------------------------------------------------------------------
# The README and the book say how.
# --------------------------------------------------------------------------------------


def test_readme_gives_the_books_reading_order():
    """The README's first section lists every page of _toc.yml, in the book's order."""
    readme = (ROOT / "README.md").read_text()
    paragraph = readme[readme.index("Open the pages in the book's order") :].split("\n\n")[0]
    listed = re.findall(r"`((?:book|notebooks)/[\w/]+\.(?:md|ipynb))`", paragraph)
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    docs = [toc["root"]] + [ch["file"] for part in toc["parts"] for ch in part["chapters"]]
    expected = [
        next(f"{doc}{s}" for s in (".md", ".ipynb") if (ROOT / f"{doc}{s}").is_file())
        for doc in docs
    ]
    assert listed == expected
    assert "make lab" in readme.split("\n## ")[1], "the first section does not name make lab"


# --------------------------------------------------------------------------------------
# Extensions.
# --------------------------------------------------------------------------------------


def test_widget_and_jupytext_lab_extensions_are_enabled():
    """ipywidgets 8's manager and jupytext's lab extension are installed and enabled, as
    ``make lab`` configures JupyterLab (``make lab-extensions`` lists them with its settings)."""
    result = subprocess.run(
        ["make", "--no-print-directory", "-s", "lab-extensions"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    listing = _ANSI.sub("", result.stdout + result.stderr)
    for name in ("@jupyter-widgets/jupyterlab-manager", "jupyterlab-jupytext"):
        line = re.search(rf"^\s*{re.escape(name)} v\S+ (.*)$", listing, re.M)
        assert line is not None, f"{name} is not installed:\n{listing}"
        assert line.group(1).split()[:2] == ["enabled", "OK"], line.group(0)


# --------------------------------------------------------------------------------------
# The server's errors.
# --------------------------------------------------------------------------------------

#: The server's record of the upstream kernel-listing race, as jupyter_server 2.21 prints it
#: (paths shortened; the KeyError the TraitError was raised from left out).
_RACE_RECORD = """\
[E 2026-12-20 02:40:37.143 ServerApp] Uncaught exception GET /api/kernels?1797733855846 (127.0.0.1)
    HTTPServerRequest(protocol='http', host='127.0.0.1:59311', method='GET', uri='/api/kernels')
    Traceback (most recent call last):
      File "jupyter_server/services/kernels/handlers.py", line 41, in get
        kernels = await ensure_async(km.list_kernels())
      File "jupyter_server/services/kernels/kernelmanager.py", line 559, in list_kernels
        model = self.kernel_model(kernel_id)
      File "jupyter_server/services/kernels/kernelmanager.py", line 545, in kernel_model
        "last_activity": isoformat(kernel.last_activity),
      File "traitlets/traitlets.py", line 849, in error
        raise TraitError(e)
    traitlets.traitlets.TraitError: The 'last_activity' trait of a ServerKernelManager instance \
expected a datetime, not the NoneType None.
[W 2026-12-20 02:40:37.160 ServerApp] wrote error: 'Unhandled error'
[E 2026-12-20 02:40:37.160 ServerApp] 500 GET /api/kernels (127.0.0.1) 29.30ms referer=None
"""


def test_only_the_upstream_kernel_listing_race_is_excused():
    """The server-log and console checks excuse the kernel-listing race, as many times as the
    log shows it, and nothing else: another exception, another handler, another status."""
    other = _RACE_RECORD.replace("expected a datetime", "expected a bool")
    elsewhere = _RACE_RECORD.replace("GET /api/kernels?", "GET /api/sessions?")
    assert kernel_list_races(_RACE_RECORD) == 1
    assert unexplained_server_errors(_RACE_RECORD) == []
    assert kernel_list_races(_RACE_RECORD * 2) == 2
    for log in (other, elsewhere, _RACE_RECORD + other):
        assert len(unexplained_server_errors(log)) == 1, log

    class FakeLab:
        url = "http://127.0.0.1:51531"

        def __init__(self, log):
            self.log = log

        def server_log(self):
            return self.log

    failed = (
        "log: Failed to load resource: the server responded with a status of 500 "
        "(Internal Server Error) http://127.0.0.1:51531/api/kernels?1797733855846"
    )
    not_found = failed.replace("500", "404")
    widget = "console.error: a widget failed"
    assert console_errors([failed, widget], FakeLab(_RACE_RECORD)) == [widget]
    assert console_errors([failed, failed], FakeLab(_RACE_RECORD)) == [failed]
    assert console_errors([failed], FakeLab(other)) == [failed]
    assert console_errors([not_found], FakeLab(_RACE_RECORD)) == [not_found]


# --------------------------------------------------------------------------------------
# The server: contents API and a server-started kernel.
# --------------------------------------------------------------------------------------


def test_lab_opens_notebooks_and_chapters_and_runs_their_cells(tmp_path, lab_dirs):
    chapters = _toc_chapters()
    text_notebooks = [c for c in chapters if _is_text_notebook(c)]
    assert text_notebooks, "no MyST-NB chapter in _toc.yml"
    stored = nbformat.read(ROOT / NOTEBOOK, as_version=4)
    with running_lab(tmp_path) as lab:
        # A notebook of notebooks/, as JupyterLab opens it.
        model = lab.api("GET", f"/api/contents/{NOTEBOOK}?type=notebook&content=1")
        assert model["type"] == "notebook"
        served = nbformat.from_dict(model["content"])
        assert [c.source for c in served.cells] == [c.source for c in stored.cells]

        # Every chapter of book/ comes back as a notebook; the MyST-NB ones with code cells.
        opened = {}
        for chapter in chapters:
            model = lab.api("GET", f"/api/contents/{chapter}?content=1")
            assert model["type"] == "notebook", f"{chapter} opens as {model['type']}"
            opened[chapter] = model
        for chapter in text_notebooks:
            code = [c for c in opened[chapter]["content"]["cells"] if c["cell_type"] == "code"]
            assert code, f"{chapter} opened with no code cell"

        # The notebook's cells, run in a kernel the server started, reproduce the stored outputs.
        kernel = Kernel(lab, NOTEBOOK)
        lab.record_processes()
        try:
            for k, cell in enumerate(stored.cells):
                if cell.cell_type != "code":
                    continue
                reply, outputs = kernel.execute(cell.source)
                assert reply["status"] == "ok", f"{NOTEBOOK} cell {k}: {reply}"
                assert _summary(outputs) == _summary(cell.outputs), f"{NOTEBOOK} cell {k}"
        finally:
            kernel.close()

        kernels = [c for c in lab.cmdlines.values() if "ipykernel_launcher" in c]
        assert kernels, "the kernel is not a process of the server: the leak check sees nothing"

        # A chapter's cells run too, from the notebook the server made of it (cwd: book/).
        chapter = text_notebooks[0]
        kernel = Kernel(lab, chapter)
        lab.record_processes()
        try:
            cells = opened[chapter]["content"]["cells"]
            for k, cell in enumerate(cells):
                if cell["cell_type"] == "code":
                    reply, _ = kernel.execute(cell["source"])
                    assert reply["status"] == "ok", f"{chapter} cell {k}: {reply}"
        finally:
            kernel.close()

        # Saving a chapter from JupyterLab keeps its front matter (file_format: mystnb) and its
        # cells: jupytext.toml adds no header of its own.
        folder = lab_dirs.relative_to(ROOT).as_posix()
        for chapter in text_notebooks:
            target = f"{folder}/{Path(chapter).name}"
            model = opened[chapter]
            lab.api(
                "PUT",
                f"/api/contents/{target}",
                {"type": "notebook", "format": "json", "content": model["content"]},
            )
            original, saved = (ROOT / chapter).read_text(), (ROOT / target).read_text()
            assert saved.split("\n---\n", 1)[0] == original.split("\n---\n", 1)[0], chapter
            again = lab.api("GET", f"/api/contents/{target}?content=1")["content"]
            strip = [(c["cell_type"], c["source"], c["metadata"]) for c in again["cells"]]
            assert strip == [
                (c["cell_type"], c["source"], c["metadata"]) for c in model["content"]["cells"]
            ], chapter


# --------------------------------------------------------------------------------------
# The browser: the lab page in headless Chromium, driven through the DevTools protocol.
# --------------------------------------------------------------------------------------

#: Chromium flags added to those of scripts/devtools.py: offline but for the lab's own address.
LAB_CHROMIUM_FLAGS = [
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    "--window-size=1280,900",
]


#: True once JupyterLab's application shell is up: #main is the lab shell, the launcher shows.
_SHELL_READY = """(() => {
  const main = document.getElementById("main");
  return !!(window.jupyterapp && main && main.classList.contains("jp-LabShell")
            && document.querySelector("#main .jp-Launcher"));
})()"""

#: Which plugins of the widget manager and of jupytext the running app has activated.
_PLUGINS = """(() => {
  const ids = jupyterapp.listPlugins();
  const pick = (prefix) => ids.filter((id) => id.startsWith(prefix))
      .map((id) => [id, jupyterapp.isPluginActivated(id)]);
  return JSON.stringify({widgets: pick("@jupyter-widgets/jupyterlab-manager:"),
                         jupytext: pick("jupyterlab-jupytext:")});
})()"""

#: Open a file as a double click does (its default viewer); say what the viewer shows.
_OPEN_DEFAULT = """(async () => {
  const widget = await jupyterapp.commands.execute("docmanager:open", {path: %s});
  await widget.context.ready;
  const cells = widget.content.widgets ? widget.content.widgets : [];
  return JSON.stringify({factory: jupyterapp.docRegistry.defaultWidgetFactory(%s).name,
                         notebook: widget.hasClass("jp-NotebookPanel"),
                         code: cells.filter((c) => c.model.type === "code").length});
})()"""

_OPEN_AND_RUN = """(async () => {
  const panel = await jupyterapp.commands.execute(
      "docmanager:open", {path: %s, factory: "Notebook"});
  await panel.context.ready;
  await panel.sessionContext.ready;
  await jupyterapp.commands.execute("notebook:run-all-cells");
  return "ok";
})()"""

#: The text of the rendered slider's readout in the open notebook (null before it renders).
_READOUT = """(() => {
  const r = document.querySelector(
      ".jp-NotebookPanel .jupyter-widgets.widget-slider .widget-readout");
  return r ? r.textContent.trim() : null;
})()"""

#: What a student does: type a value into the readout and press Enter.
_TYPE_INTO_READOUT = """(() => {
  const r = document.querySelector(
      ".jp-NotebookPanel .jupyter-widgets.widget-slider .widget-readout");
  r.textContent = "%d";
  r.dispatchEvent(new KeyboardEvent("keydown", {key: "Enter", keyCode: 13, bubbles: true}));
  return true;
})()"""


def _slider_notebook(path):
    """A tiny notebook: an ipywidgets slider, then a cell that moves it from the kernel."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    nb.metadata["language_info"] = {"name": "python"}
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import ipywidgets\n"
            "slider = ipywidgets.IntSlider(value=3, min=0, max=10, description='jam')\n"
            "slider"
        ),
        nbformat.v4.new_code_cell("slider.value = 7"),
    ]
    nbformat.write(nb, path)


def _kernel_value(kernel):
    reply, outputs = kernel.execute("print(slider.value)")
    assert reply["status"] == "ok", reply
    return "".join(o["text"] for o in outputs if o["output_type"] == "stream").strip()


@pytest.mark.browser
def test_lab_page_loads_in_chromium_and_a_widget_renders_and_responds(chromium, tmp_path, lab_dirs):
    """The shell loads with the widget manager's and jupytext's plugins active; a slider
    renders, follows the kernel and sends what the student types back to it; no console error."""
    path = lab_dirs / "slider.ipynb"
    _slider_notebook(path)
    relative = path.relative_to(ROOT).as_posix()

    with running_lab(tmp_path) as lab:
        home = tmp_path / "chromium-home"
        browser = Browser(
            chromium,
            tmp_path / "profile",
            flags=LAB_CHROMIUM_FLAGS,
            env={**os.environ, "HOME": str(home)},
        )
        kernel = None
        try:
            page = browser.new_page()
            page.call("Page.navigate", url=f"{lab.url}/lab?token={lab.token}")
            assert page.wait_for(_SHELL_READY, PAGE), "the JupyterLab shell did not load"
            plugins = json.loads(page.evaluate(_PLUGINS))
            for name, found in plugins.items():
                assert found, f"no {name} plugin in the running lab"
                inactive = [pid for pid, active in found if not active]
                assert not inactive, f"{name} plugins not activated: {inactive}"

            # A chapter opens as a notebook with a double click (jupytext is its default viewer).
            chapter = next(c for c in _toc_chapters() if _is_text_notebook(c))
            name = json.dumps(chapter)
            shown = json.loads(page.evaluate(_OPEN_DEFAULT % (name, name)))
            assert shown["factory"] == "Jupytext Notebook", shown
            assert shown["notebook"] and shown["code"] > 0, f"{chapter} opened as {shown}"

            # Open the notebook and run all: the slider renders, and shows the kernel's 7.
            assert page.evaluate(_OPEN_AND_RUN % json.dumps(relative), timeout=CELL) == "ok"
            page.wait_for(f"{_READOUT} === '7'", CELL)
            assert page.evaluate(_READOUT) == "7", "the slider did not render the kernel's value"

            # The same kernel, reached through the server: a value set there shows in the page,
            # a value typed into the page reaches the kernel.
            (session,) = [s for s in lab.api("GET", "/api/sessions") if s["path"] == relative]
            kernel = Kernel(lab, relative)
            assert kernel.id == session["kernel"]["id"]
            lab.record_processes()
            assert _kernel_value(kernel) == "7"
            reply, _ = kernel.execute("slider.value = 9")
            assert reply["status"] == "ok", reply
            page.wait_for(f"{_READOUT} === '9'", CELL)
            assert page.evaluate(_READOUT) == "9", "the slider did not follow the kernel"
            assert page.evaluate(_TYPE_INTO_READOUT % 5)
            deadline = time.monotonic() + CELL
            while _kernel_value(kernel) != "5" and time.monotonic() < deadline:
                time.sleep(0.25)
            assert _kernel_value(kernel) == "5", (
                "the value typed in the page did not reach the kernel"
            )

            time.sleep(1)  # let late console messages arrive
            page.evaluate("1")
            errors = console_errors(page.errors, lab)
            assert not errors, (
                "console errors:\n" + "\n".join(errors) + "\nserver log:\n" + lab.log_tail()
            )
        finally:
            if kernel is not None:
                kernel.close()
            browser.close()
