"""Starts `visforce view` on a free loopback port for a test, and stops it."""
import os
import re
import subprocess
import time
import urllib.request

CLI = os.environ.get("VISFORCE_CLI", "visforce")
SOURCE = os.environ.get("VISFORCE_SOURCE_DIR", ".")


def scenario(name):
    return os.path.join(SOURCE, "scenarios", name + ".yaml")


class ViewServer:
    def __init__(self, scenario_file, *args):
        self.proc = subprocess.Popen([CLI, "view", scenario_file, "--port", "0", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
        if not m:
            self.proc.kill()
            raise RuntimeError("visforce view printed no address: " + line + self.proc.stderr.read())
        self.url = m.group(1)
        for _ in range(100):  # 10 s: the port is bound before the address is printed; this is the serve loop
            try:
                urllib.request.urlopen(self.url + "api/scenario", timeout=5).read()
                break
            except OSError:
                time.sleep(0.1)

    def rss_kib(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            return {k: int(v.split()[0]) for k, v in (l.split(":", 1) for l in f) if k in ("VmRSS", "VmHWM")}

    def stop(self):
        self.proc.terminate()
        try:
            return self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
