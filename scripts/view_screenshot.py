#!/usr/bin/env python3
"""The README's picture of visforce view: the page on a scenario, in headless Chromium, after its
first run and verdicts, as a PNG.

    view_screenshot.py VISFORCE SCENARIO OUT.png
"""
import re
import subprocess
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def main(cli, scenario, out):
    server = subprocess.Popen([cli, "view", scenario, "--port", "0"], stdout=subprocess.PIPE, text=True)
    try:
        url = re.search(r"http://\S+/", server.stdout.readline()).group(0)
        o = webdriver.ChromeOptions()
        for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--disable-accelerated-2d-canvas", "--window-size=1500,1000",
                  "--hide-scrollbars", "--disable-background-networking", "--no-first-run"):
            o.add_argument(a)
        o.binary_location = "/usr/bin/chromium"
        d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
        try:
            d.get(url)
            end = time.time() + 60
            while time.time() < end and not d.execute_script(
                    "return window.visforceView && visforceView.ready && visforceView.certificate !== null"):
                time.sleep(0.1)
            # Paused at a moment of the transient, so that the picture is the same each time.
            d.execute_script("visforceView.playing = false; document.getElementById('play').textContent = 'play';"
                             "setTime(1.2)")
            time.sleep(0.3)
            d.save_screenshot(out)
        finally:
            d.quit()
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main(*sys.argv[1:4])
