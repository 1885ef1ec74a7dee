"""visforce.view: the viewer's server from Python, on a Scenario or a path; its runs are
visforce.run's, number for number, and it stops."""
import json
import struct
import urllib.error
import urllib.request

import numpy as np
import pytest

import visforce

needs_view = pytest.mark.skipif(not hasattr(visforce._visforce, "_Viewer"), reason="built without VISFORCE_WITH_VIEW")


def post(url, route, body):
    req = urllib.request.Request(url + "api/" + route, data=json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return r.read()


def columns(payload):
    """The run payload's columns (docs/viewer.md): {name: float64 array}."""
    assert payload[:8] == b"VFVIEW01"
    (length,) = struct.unpack("<I", payload[8:12])
    header = json.loads(payload[12:12 + length])
    data = np.frombuffer(payload, dtype="<f8", offset=12 + length).reshape(len(header["columns"]), header["rows"])
    return dict(zip(header["columns"], data))


@needs_view
def test_a_viewer_on_a_scenario_runs_what_visforce_run_runs(scenarios):
    sc = visforce.Scenario.load(scenarios / "camera_30hz.yaml").with_overrides({"simulation.duration": 1})
    with visforce.view(sc) as v:
        assert v.url.startswith("http://127.0.0.1:")
        assert v.running
        page = urllib.request.urlopen(v.url, timeout=10).read().decode()
        assert "visforce view" in page
        got = columns(post(v.url, "run", {"set": ["controller.K_p=[60,40]"]}))
        ref = visforce.run(sc.with_overrides({"controller.K_p": [60, 40]}))
        for name in ("t", "q1", "s1", "s2", "tau1", "frame_age"):
            # Bit for bit: both are the library's doubles.
            np.testing.assert_array_equal(got[name], getattr(ref, name), err_msg=name)
        assert "<iframe" in v._repr_html_()
    assert not v.running
    with pytest.raises(urllib.error.URLError):
        urllib.request.urlopen(v.url, timeout=5)


@needs_view
def test_a_viewer_takes_a_path_and_refuses_what_it_cannot_draw(scenarios):
    with visforce.view(scenarios / "paper_stability.yaml", port=0) as v:
        s = json.loads(urllib.request.urlopen(v.url + "api/scenario", timeout=10).read())
        assert s["name"] == "paper_stability"
    with pytest.raises(ValueError, match="visforce.view"):
        visforce.view(scenarios / "panda_wall.yaml")
