#!/usr/bin/env python3
"""Opens every page of the built manual in headless Chromium and fails on what a reader would meet:
a console error, an image that does not load, or a link (a page or an anchor in it) that leads
nowhere.

    check_site.py HTML_DIR [--chromedriver PATH]

Links out of the site (http, https, mailto) are listed, not followed: these machines are offline,
and the site must read without them. Exit 0 when every page is clean, 1 otherwise.
"""
import argparse
import html.parser
import pathlib
import sys
import urllib.parse

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

SKIP_DIRS = {"_static", "_sources", "_images", "_downloads"}


class _Ids(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("id", "name") and v:
                self.ids.add(v)


def ids_of(path, cache={}):
    if path not in cache:
        p = _Ids()
        p.feed(path.read_text(encoding="utf-8", errors="replace"))
        cache[path] = p.ids
    return cache[path]


def pages(root):
    return sorted(p for p in root.rglob("*.html") if not (set(p.relative_to(root).parts[:-1]) & SKIP_DIRS))


def browser(chromedriver):
    options = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--allow-file-access-from-files"):
        options.add_argument(a)
    options.binary_location = "/usr/bin/chromium"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(chromedriver), options=options)


def check_link(page, href, root):
    """None when the link's target exists, else why not."""
    url = urllib.parse.urlparse(href)
    if url.scheme in ("http", "https", "mailto", "data", "javascript"):
        return None
    if url.scheme != "file":
        return f"unexpected link scheme {url.scheme!r}"
    target = pathlib.Path(urllib.parse.unquote(url.path))
    if target.is_dir():
        target = target / "index.html"
    if not target.exists():
        return "no such file"
    try:
        target.resolve().relative_to(root.resolve())
    except ValueError:
        return "leaves the site"
    if url.fragment and target.suffix == ".html" and urllib.parse.unquote(url.fragment) not in ids_of(target):
        return f"no anchor #{url.fragment} in {target.relative_to(root)}"
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("html_dir", type=pathlib.Path)
    parser.add_argument("--chromedriver", default="/usr/bin/chromedriver")
    args = parser.parse_args()
    root = args.html_dir.resolve()
    found = pages(root)
    if not found or not (root / "index.html").exists():
        print(f"check_site: no site in {root} (index.html missing)", file=sys.stderr)
        return 1
    problems, external, images, links = [], set(), 0, 0
    driver = browser(args.chromedriver)
    try:
        for page in found:
            rel = page.relative_to(root)
            driver.get(page.as_uri())
            # Wait until the page and its images have loaded: document.readyState is complete then.
            driver.execute_async_script(
                "const done = arguments[arguments.length - 1];"
                "if (document.readyState === 'complete') done(); else window.addEventListener('load', () => done());")
            for entry in driver.get_log("browser"):
                if entry.get("level") == "SEVERE":
                    problems.append(f"{rel}: console error: {entry.get('message')}")
            broken = driver.execute_script(
                "return Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);")
            images += driver.execute_script("return document.images.length;")
            for src in broken:
                problems.append(f"{rel}: image does not load: {src}")
            hrefs = driver.execute_script("return Array.from(document.querySelectorAll('a[href]')).map(a => a.href);")
            for href in hrefs:
                links += 1
                if urllib.parse.urlparse(href).scheme in ("http", "https", "mailto"):
                    external.add(href)
                    continue
                why = check_link(page, href, root)
                if why:
                    problems.append(f"{rel}: broken link {href}: {why}")
    finally:
        driver.quit()
    for p in problems:
        print(p, file=sys.stderr)
    print(f"check_site: {len(found)} pages, {images} images, {links} links ({len(external)} external, not followed), "
          f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
