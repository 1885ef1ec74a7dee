"""visforce view's server under load: 50 clients send runs at once for VISFORCE_VIEW_LOAD_SECONDS
(20 s by default, 5 s in make test, 60 for the figures of docs/viewer.md), each answer checked against the answer to
the same request made alone; every tenth request of a client is dropped mid-run, and some are bad
requests. The server must answer all of them, keep answering afterwards, and keep its memory
bounded (no growth with the number of requests: nothing of a finished or dropped request is kept)."""
import http.client
import json
import os
import random
import socket
import statistics
import struct
import threading
import time

from view_server import ViewServer, scenario

SECONDS = float(os.environ.get("VISFORCE_VIEW_LOAD_SECONDS", "20"))
CLIENTS = 50
GAINS = ["[80,40]", "[60,40]", "[100,40]", "[80,30]", "[80,50]"]


def request(conn, body):
    conn.request("POST", "/api/run", body=body, headers={"Content-Type": "application/json"})
    res = conn.getresponse()
    return res.status, res.read()


def split(payload):
    """(header without its wall time, the columns' bytes) of a run payload."""
    assert payload[:8] == b"VFVIEW01"
    (length,) = struct.unpack("<I", payload[8:12])
    header = json.loads(payload[12:12 + length])
    header.pop("wall_ms")
    return header, payload[12 + length:]


def drop_mid_run(port, body):
    """Sends a run request and closes the socket before the answer."""
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(b"POST /api/run HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
              str(len(body)).encode() + b"\r\n\r\n" + body.encode())
    time.sleep(0.002)
    s.close()


def test_fifty_clients_for_the_load_time():
    with ViewServer(scenario("camera_30hz")) as server:
        port = int(server.url.rsplit(":", 1)[1].strip("/"))
        bodies = {g: json.dumps({"set": [f"controller.K_p={g}"]}) for g in GAINS}
        reference = {}
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        for g, body in bodies.items():
            status, payload = request(conn, body)
            assert status == 200
            reference[g] = split(payload)
        bad_body = json.dumps({"set": ["controller.K_p=[-1,40]"]})
        status, bad_answer = request(conn, bad_body)
        assert status == 400
        conn.close()
        baseline = server.rss_kib()

        counts = {"ok": 0, "bad": 0, "dropped": 0}
        failures = []
        latencies = []
        lock = threading.Lock()
        end = time.time() + SECONDS

        def client(i):
            rng = random.Random(i)  # seeded: the same requests each run
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
            n = 0
            while time.time() < end:
                n += 1
                try:
                    if n % 10 == 0:
                        drop_mid_run(port, bodies[rng.choice(GAINS)])
                        with lock:
                            counts["dropped"] += 1
                        continue
                    if n % 7 == 0:
                        status, answer = request(c, bad_body)
                        ok = status == 400 and answer == bad_answer
                        with lock:
                            counts["bad"] += 1
                            if not ok:
                                failures.append(f"client {i}: bad request answered {status}")
                        continue
                    g = rng.choice(GAINS)
                    t0 = time.time()
                    status, payload = request(c, bodies[g])
                    dt = time.time() - t0
                    ok = status == 200 and split(payload) == reference[g]
                    with lock:
                        counts["ok"] += 1
                        latencies.append(dt)
                        if not ok:
                            failures.append(f"client {i}: {g} answered {status}, not the reference")
                except (OSError, http.client.HTTPException) as e:
                    with lock:
                        failures.append(f"client {i}: {e!r}")
                    c.close()
                    c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
            c.close()

        threads = [threading.Thread(target=client, args=(i,)) for i in range(CLIENTS)]
        start = time.time()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        elapsed = time.time() - start
        after = server.rss_kib()

        # Still answering, and the same answer.
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        status, payload = request(conn, bodies[GAINS[0]])
        conn.close()
        assert status == 200 and split(payload) == reference[GAINS[0]]
        assert server.proc.poll() is None

        latencies.sort()
        print(f"\n{CLIENTS} clients for {elapsed:.1f} s: {counts['ok']} runs answered and checked, {counts['bad']} bad "
              f"requests, {counts['dropped']} dropped mid-run; {counts['ok'] / elapsed:.1f} runs/s; latency median "
              f"{1000 * statistics.median(latencies):.0f} ms, 95 % {1000 * latencies[int(0.95 * len(latencies))]:.0f} ms; "
              f"server RSS {baseline['VmRSS'] / 1024:.1f} MB before, {after['VmRSS'] / 1024:.1f} MB after, "
              f"peak {after['VmHWM'] / 1024:.1f} MB")
        assert failures == []
        assert counts["ok"] > CLIENTS
        if "ASAN_OPTIONS" in os.environ:
            return  # AddressSanitizer's quarantine holds freed memory (256 MB): the bounds below are the plain build's
        # Memory: what is in flight at once (16 connections each with a 1.2 MB answer and its copy, two
        # runs' samples) is some 60 MB; 300 MB would mean answers are kept.
        assert after["VmHWM"] - baseline["VmRSS"] < 300 * 1024
        # No growth with the requests served: the resident size after the load is within 100 MB of before
        # (glibc keeps freed arenas of the sixteen threads).
        assert after["VmRSS"] - baseline["VmRSS"] < 100 * 1024
