"""visforce view's page in headless Chromium (WebDriver): it loads without a console error, the arm
and every plot draw, a slider moved with the keyboard re-runs the scenario and the plots then hold
what `visforce run` computes for that value, a bad value shows the validator's message beside its
field, and a saved scenario passes `visforce validate`. The latency from a change to its redrawn
plots is printed (measured, not asserted: speed is the benchmarks' to judge)."""
import csv
import os
import statistics
import subprocess
import tempfile
import time

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from view_server import CLI, ViewServer, scenario


def browser():
    o = webdriver.ChromeOptions()
    # SwiftShader's software WebGL for three.js (no GPU here); the rest keep Chromium off the network.
    for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader",
              "--enable-unsafe-swiftshader", "--disable-accelerated-2d-canvas", "--window-size=1500,1000", "--disable-background-networking",
              "--disable-component-update", "--disable-sync", "--no-first-run"):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def wait_for(driver, script, timeout=30):
    end = time.time() + timeout
    while time.time() < end:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError("timed out waiting for: " + script)


def settle(driver, runs_before):
    """Waits until a run newer than `runs_before` is drawn and no run request is in flight."""
    wait_for(driver, f"return visforceView.runs > {runs_before} && document.getElementById('busy').hidden")
    return driver.execute_script("return visforceView.runs")


def non_background_pixels(driver, element_script):
    """Pixels of a canvas (copied to a 2D canvas) that differ from its most common colour."""
    return driver.execute_script("""
        const src = """ + element_script + """;
        const c = document.createElement('canvas'); c.width = src.width; c.height = src.height;
        const ctx = c.getContext('2d'); ctx.drawImage(src, 0, 0);
        const d = ctx.getImageData(0, 0, c.width, c.height).data;
        const counts = new Map();
        for (let i = 0; i < d.length; i += 4) { const k = (d[i] << 16) | (d[i+1] << 8) | d[i+2]; counts.set(k, (counts.get(k) || 0) + 1); }
        let most = 0; for (const v of counts.values()) most = Math.max(most, v);
        return d.length / 4 - most;""")


def trajectory(folder):
    with open(os.path.join(folder, "trajectory.csv")) as f:
        rows = list(csv.reader(f))
    return {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(rows[0])}


def console_errors(driver):
    """The console's errors, but for the 400 answers to the bad values the tests send on purpose
    (Chromium logs every 4xx answer; the page shows their messages)."""
    return [e for e in driver.get_log("browser")
            if e["level"] == "SEVERE" and not (e["source"] == "network" and "status of 400" in e["message"])]


@pytest.fixture(scope="module")
def page():
    out = tempfile.mkdtemp(prefix="view-out-")
    with ViewServer(scenario("camera_30hz"), "--out", out) as server:
        d = browser()
        try:
            d.get(server.url)
            wait_for(d, "return window.visforceView && visforceView.ready")
            d.out = out
            yield d
        finally:
            d.quit()


def test_page_loads_and_every_canvas_draws(page):
    # The arm's WebGL canvas and each plot's canvas hold more than their background.
    assert non_background_pixels(page, "document.querySelector('#scene canvas')") > 1000
    plots = page.find_elements(By.CSS_SELECTOR, "#plots .plot")
    assert len(plots) == 7
    for i in range(len(plots)):
        drawn = non_background_pixels(page, f"document.querySelectorAll('#plots .plot')[{i}].querySelector('canvas')")
        assert drawn > 200, plots[i].get_attribute("id")
    assert non_background_pixels(page, "document.getElementById('camera-view')") > 50
    assert console_errors(page) == []


def test_a_moved_slider_shows_what_the_library_computes(page):
    before = page.execute_script("return Array.from(visforceView.run.columns.s2)")
    runs = page.execute_script("return visforceView.runs")
    slider = page.find_element(By.CSS_SELECTOR, "input[type=range][data-key='controller.K_p[0]']")
    for _ in range(40):
        slider.send_keys(Keys.ARROW_RIGHT)
    settle(page, runs)
    value = page.execute_script("return visforceView.overrides.get('controller.K_p[0]')")
    assert float(value) > 80  # moved right from the file's 80
    shown = page.execute_script("""const c = visforceView.run.columns;
        return {t: Array.from(c.t), s1: Array.from(c.s1), s2: Array.from(c.s2), tau1: Array.from(c.tau1), q2: Array.from(c.q2)}""")
    assert shown["s2"] != before
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([CLI, "run", scenario("camera_30hz"), "--set", f"controller.K_p[0]={value}", "--out", out],
                       check=True, capture_output=True)
        ref = trajectory(out)
    # Bit for bit: the payload's doubles are the values trajectory.csv reads back as (17 digits).
    for name in shown:
        assert shown[name] == ref[name], name
    # The plot draws those numbers: every row dygraphs holds is a sample of the run, and the rows
    # are those that draw every sample (per pixel column the first, last, least and largest).
    plotted = page.execute_script("""const p = visforceView.graph('s'); const n = p.graph.numRows();
        return {rows: p.rows, xy: Array.from({length: n}, (_, i) => [p.graph.getValue(i, 0), p.graph.getValue(i, 2)])}""")
    assert len(plotted["rows"]) == len(plotted["xy"]) < len(ref["t"])
    for k, (x, y) in zip(plotted["rows"], plotted["xy"]):
        assert (x, y) == (ref["t"][k], ref["s2"][k])
    s2 = ref["s2"]
    assert s2.index(max(s2)) in plotted["rows"] and s2.index(min(s2)) in plotted["rows"]
    assert 0 in plotted["rows"] and len(s2) - 1 in plotted["rows"]


def test_a_bad_value_shows_the_validators_message_beside_its_field(page):
    field = page.find_element(By.CSS_SELECTOR, ".control[data-key='controller.K_xi[1]'] input[type=number]")
    field.clear()
    field.send_keys("-3", Keys.ENTER)
    expected = subprocess.run([CLI, "validate", scenario("camera_30hz"), "--set", "controller.K_xi[1]=-3"],
                              capture_output=True, text=True)
    assert expected.returncode == 2
    line = expected.stderr.strip().removeprefix("error: ")
    problem = page.find_element(By.CSS_SELECTOR, ".control[data-key='controller.K_xi[1]'] .problem")
    end = time.time() + 30
    while problem.text != line and time.time() < end:
        time.sleep(0.05)
    assert problem.text == line
    assert "invalid" in page.find_element(By.ID, "status").text
    # Put right again, the message goes and the run is drawn.
    runs = page.execute_script("return visforceView.runs")
    field.clear()
    field.send_keys("5", Keys.ENTER)
    settle(page, runs)
    assert page.find_element(By.CSS_SELECTOR, ".control[data-key='controller.K_xi[1]'] .problem").text == ""


def test_any_key_with_a_bad_value_is_refused_with_the_validators_lines(page):
    box = page.find_element(By.ID, "set-input")
    box.send_keys("sensing.camera.rate=-30", Keys.ENTER)
    expected = subprocess.run([CLI, "validate", scenario("camera_30hz"), "--set", "sensing.camera.rate=-30"],
                              capture_output=True, text=True)
    lines = [l.removeprefix("error: ") for l in expected.stderr.strip().splitlines()]
    wait_for(page, "return visforceView.problems.length > 0")
    assert page.execute_script("return visforceView.problems") == lines
    page.find_element(By.CSS_SELECTOR, "#set-list a").click()
    wait_for(page, "return visforceView.problems.length == 0")


def test_a_saved_scenario_passes_validate_and_is_the_dumped_one(page):
    runs = page.execute_script("return visforceView.runs")
    slider = page.find_element(By.CSS_SELECTOR, "input[type=range][data-key='sensing.camera.latency']")
    slider.send_keys(Keys.ARROW_RIGHT)
    settle(page, runs)
    latency = page.execute_script("return visforceView.overrides.get('sensing.camera.latency')")
    page.find_element(By.ID, "save-server").click()
    text = wait_for(page, "const t = document.getElementById('save-result').textContent; return t.startsWith('written') && t")
    path = text.removeprefix("written: ")
    assert os.path.dirname(path) == page.out
    ok = subprocess.run([CLI, "validate", path], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    sets = page.execute_script("return Array.from(visforceView.overrides, ([k, v]) => k + '=' + v)")
    assert f"sensing.camera.latency={latency}" in sets
    args = [CLI, "run", scenario("camera_30hz"), "--dump-scenario"]
    for s in sets:
        args += ["--set", s]
    dumped = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    with open(path) as f:
        assert f.read() == dumped


def test_a_click_on_the_stability_map_moves_the_operating_point_there(page):
    wait_for(page, "return visforceView.map && visforceView.map.sampled")
    m = page.execute_script("return visforceView.map")
    nr, nl = len(m["rates"]), len(m["latencies"])
    i, j = 2, nl // 2  # a cell inside the map, not the operating point's
    canvas = page.find_element(By.ID, "map")
    width, height = canvas.size["width"], canvas.size["height"]
    left, right, top, bottom = 48, 70, 8, 30  # the page's MAP_MARGIN
    cw, ch = (width - left - right) / nl, (height - top - bottom) / nr
    x, y = left + (j + 0.5) * cw, top + (nr - 1 - i + 0.5) * ch
    runs = page.execute_script("return visforceView.runs")
    ActionChains(page).move_to_element_with_offset(canvas, x - width / 2, y - height / 2).click().perform()
    settle(page, runs)
    assert page.execute_script("return visforceView.overrides.get('sensing.camera.rate')") == str(m["rates"][i]).removesuffix(".0")
    # The map is drawn again around the new operating point, the cell clicked, whose ρ the margins
    # at that point are (the same monodromy).
    wait_for(page, f"return visforceView.map && visforceView.map.rate == {m['rates'][i]}"
                   f" && visforceView.map.latency == {m['latencies'][j]}")
    wait_for(page, "return visforceView.margins && visforceView.margins.sampled")
    rho = page.execute_script("return visforceView.margins.rho")
    assert rho == m["rho"][i][j]
    slider_value = page.find_element(By.CSS_SELECTOR, ".control[data-key='sensing.camera.latency'] input[type=number]")
    assert float(slider_value.get_attribute("value")) == m["latencies"][j]


def test_scrubbing_moves_the_arm_and_the_cursor(page):
    page.find_element(By.ID, "play").click() if page.execute_script("return visforceView.playing") else None
    page.execute_script("const s = document.getElementById('scrub'); s.value = 100; s.dispatchEvent(new Event('input'))")
    t = page.execute_script("return visforceView.time")
    T = page.execute_script("const t = visforceView.run.columns.t; return t[t.length - 1]")
    assert abs(t - 0.1 * T) < 1e-9 * T  # the scrub bar's 100 of 1000
    assert page.find_element(By.ID, "time").text == f"t = {t:.3f} s"
    assert console_errors(page) == []


@pytest.mark.parametrize("name", ["paper_stability", "camera_30hz"])
def test_latency_from_a_change_to_the_redrawn_plots(name):
    with ViewServer(scenario(name)) as server:
        d = browser()
        try:
            d.get(server.url)
            wait_for(d, "return window.visforceView && visforceView.ready")
            slider = d.find_element(By.CSS_SELECTOR, "input[type=range][data-key='controller.K_p[1]']")
            latencies = []
            for _ in range(10):
                runs = d.execute_script("return visforceView.runs")
                slider.send_keys(Keys.ARROW_RIGHT)
                settle(d, runs)
                latencies.append(d.execute_script("return visforceView.lastLatencyMs"))
            size = d.execute_script("return visforceView.lastPayloadBytes")
            rows = d.execute_script("return visforceView.run.header.rows")
            print(f"\n{name}: latency from a slider's change to the redrawn plots over 10 changes: median "
                  f"{statistics.median(latencies):.1f} ms, max {max(latencies):.1f} ms; payload {size} bytes "
                  f"({rows} samples)")
            assert all(l is not None and l > 0 for l in latencies)
            assert console_errors(d) == []
        finally:
            d.quit()


def test_a_rendered_camera_shows_the_frame_in_use_when_paused():
    with ViewServer(scenario("vision_30hz"), "--set", "simulation.duration=1") as server:
        d = browser()
        try:
            d.get(server.url)
            wait_for(d, "return window.visforceView && visforceView.ready", timeout=60)
            assert d.find_element(By.ID, "rendered").is_displayed()
            d.find_element(By.ID, "play").click()  # pause
            d.execute_script("const s = document.getElementById('scrub'); s.value = 500; s.dispatchEvent(new Event('input'))")
            # The frame in use at t = 0.5 s: the last captured at or before it.
            frames = d.execute_script("return visforceView.run.header.camera_frames")
            t = d.execute_script("return visforceView.time")
            expected = max(i for i, tj in enumerate(frames["t"]) if tj <= t)
            wait_for(d, f"return visforceView.frameShown === {expected}", timeout=60)
            assert non_background_pixels(d, "document.getElementById('camera-frame')") > 1000
            note = d.find_element(By.ID, "frame-note").text
            assert note.startswith(f"frame {frames['j'][expected]} captured at t = ")
            assert console_errors(d) == []
        finally:
            d.quit()
