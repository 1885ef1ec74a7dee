"""visforce.view: the viewer of `visforce view` (docs/viewer.md) from a notebook or a script."""

import os
import webbrowser
from typing import Optional, Union

from . import _visforce
from ._scenario_arg import ScenarioLike, as_scenario


class Viewer:
    """A running viewer: its page at `url`, served from a thread of this process until `stop()` (or
    the end of a `with` block). In a notebook its cell shows the page."""

    def __init__(self, server: "_visforce._Viewer"):
        self._server = server

    @property
    def url(self) -> str:
        """The page's address, http://HOST:PORT/."""
        return self._server.url

    @property
    def running(self) -> bool:
        """Whether the server still serves (False after stop())."""
        return self._server.running

    def stop(self) -> None:
        """Stops the server and waits for its thread; the page's requests then fail."""
        self._server.stop()

    def __enter__(self) -> "Viewer":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def _repr_html_(self) -> str:
        return f'<iframe src="{self.url}" width="100%" height="900" style="border:0"></iframe>'

    def __repr__(self) -> str:
        return f"<visforce.Viewer {self.url}{'' if self.running else ' (stopped)'}>"


def view(scenario: ScenarioLike, *, host: str = "127.0.0.1", port: int = 0,
         out: Optional[Union[str, "os.PathLike[str]"]] = None, open_browser: bool = False,
         max_duration: float = 120.0) -> Viewer:
    """Starts the viewer on `scenario` (a Scenario or a scenario file's path) and returns it; the
    page is at `.url`. `host`, `port`, `out` and `max_duration` are `visforce view`'s options;
    `open_browser` opens the page with the webbrowser module. A planar two-link scenario only, as
    the command; ValueError for another."""
    if not hasattr(_visforce, "_Viewer"):
        raise RuntimeError("visforce.view needs visforce built with VISFORCE_WITH_VIEW=ON")
    sc = as_scenario(scenario, what="visforce.view")
    server = _visforce._Viewer(sc, host, port, "" if out is None else os.fspath(out), max_duration)
    viewer = Viewer(server)
    if open_browser:
        webbrowser.open(viewer.url)
    return viewer
