#!/usr/bin/env python3
"""fleet_three_robots: three feeler_fleet_robot processes share one experience through a private mosquitto broker.

Robot b is killed (SIGKILL, by itself: --crash-at) at each of the three points where a record can be lost and
restarted each time: after a local acknowledgement and before its publication, after a publication and before the
broker's acknowledgement was recorded, and while it merges a peer's message. When the fleet is quiet, the three
journals must hold the same memory (byte-identical canonical dumps) and every record any robot acknowledged.
Exit 0 pass, 1 fail, 77 skipped (no broker). Python 3 standard library only.
"""
import argparse
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

ROBOTS = {"a": 11, "b": 22, "c": 33}  # name -> seed of the objects it meets
CRASHES_OF_B = ["ack:3", "publish:3", "merge:4"]  # then a last run without a crash
ENCOUNTERS = 12
INTERVAL_MS = 60


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            return True
        except OSError:
            time.sleep(0.05)
    return False


class Fleet:
    def __init__(self, robot, work, port):
        self.robot, self.work, self.port = robot, work, port
        self.procs = {}

    def path(self, name, ext):
        return os.path.join(self.work, name + ext)

    def start(self, name, crash=None):
        args = [self.robot, "--name", name, "--journal", self.path(name, ".journal"), "--port", str(self.port),
                "--seed", str(ROBOTS[name]), "--encounters", str(ENCOUNTERS), "--interval-ms", str(INTERVAL_MS),
                "--ack-log", self.path(name, ".acks")]
        if crash:
            args += ["--crash-at", crash]
        log = open(self.path(name, ".log"), "a")
        log.write("---- start%s\n" % (" --crash-at " + crash if crash else ""))
        log.flush()
        self.procs[name] = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
        log.close()

    def log(self, name):
        with open(self.path(name, ".log")) as f:
            return f.read()

    def last_run(self, name):
        return self.log(name).rsplit("---- start", 1)[-1]

    def dump(self, name):
        return subprocess.run([self.robot, "--canonical-dump", self.path(name, ".journal")], check=True,
                              capture_output=True, text=True).stdout


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def wait_until(what, predicate, timeout_s, explain=None):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.1)
    fail("timed out waiting for " + what + (": " + explain() if explain else ""))


def parse_dump(text):
    """(origin, origin_id) -> label clock (wall, counter, origin)."""
    records = {}
    for line in text.splitlines():
        f = line.split(" ")
        wall, counter, origin = f[5].split(":")
        records[(f[0], int(f[1]))] = (int(wall), int(counter), origin)
    return records


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", required=True)
    ap.add_argument("--broker", default="")
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    broker = a.broker if a.broker and os.path.exists(a.broker) else shutil.which("mosquitto") or (
        "/usr/sbin/mosquitto" if os.path.exists("/usr/sbin/mosquitto") else None)
    if not broker:
        print("SKIP: no mosquitto broker (Debian: apt-get install mosquitto)")
        return 77
    t0 = time.monotonic()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(os.path.join(a.work, "broker"))
    port = free_port()
    conf = os.path.join(a.work, "mosquitto.conf")
    with open(conf, "w") as f:  # this test's own broker, never the system service
        f.write("listener %d 127.0.0.1\nallow_anonymous true\npersistence true\npersistence_location %s/\n"
                "autosave_interval 1\nmax_queued_messages 100000\nmax_inflight_messages 1000\n"
                "log_dest file %s\n" % (port, os.path.join(a.work, "broker"), os.path.join(a.work, "broker.log")))
    brk = subprocess.Popen([broker, "-c", conf], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    fleet = Fleet(os.path.abspath(a.robot), a.work, port)
    try:
        if not wait_for_port(port, 10):
            fail("the broker did not listen on port %d" % port)
        fleet.start("a")
        fleet.start("c")
        for crash in CRASHES_OF_B + [None]:
            fleet.start("b", crash)
            if crash is None:
                break
            try:
                rc = fleet.procs["b"].wait(timeout=40)
            except subprocess.TimeoutExpired:
                fail("b never reached --crash-at " + crash)
            if rc != -signal.SIGKILL:
                fail("b should have died by SIGKILL at %s, exit %s:\n%s" % (crash, rc, fleet.last_run("b")))
            print("b killed at %s after %.1f s" % (crash, time.monotonic() - t0))
        # Each restart published again what it had acknowledged without a recorded PUBACK.
        runs = fleet.log("b").split("---- start")[1:]
        for crash, run in zip(CRASHES_OF_B[:2], runs[1:3]):
            first = run.splitlines()[1]
            if " 0 own events to confirm" in first:
                fail("after the crash at %s b had nothing to publish again: %s" % (crash, first))
            print("after %s: %s" % (crash, first))
        for name in ROBOTS:
            wait_until(name + "'s encounters", lambda n=name: "encounters done" in fleet.last_run(n), 40)
        # Quiet: the three dumps agree and stay so.
        stable = {"last": None, "count": 0}

        def converged():
            dumps = [fleet.dump(n) for n in ROBOTS]
            same = dumps[0] if all(d == dumps[0] for d in dumps) and dumps[0] else None
            stable["count"] = stable["count"] + 1 if same is not None and same == stable["last"] else 0
            stable["last"] = same
            return stable["count"] >= 3

        def differences():
            dumps = {n: set(fleet.dump(n).splitlines()) for n in ROBOTS}
            every = set.union(*dumps.values())
            return "; ".join("%s lacks %d of the %d record states seen" % (n, len(every - d), len(every))
                             for n, d in dumps.items())

        wait_until("the three memories to agree", converged, 30, differences)
        for name, p in fleet.procs.items():
            p.send_signal(signal.SIGTERM)
        for name, p in fleet.procs.items():
            if p.wait(timeout=10) != 0:
                fail("%s exited with %s:\n%s" % (name, p.returncode, fleet.last_run(name)))
    finally:
        for p in fleet.procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
        brk.terminate()
        brk.wait()

    dumps = {n: fleet.dump(n) for n in ROBOTS}
    if not all(d == dumps["a"] for d in dumps.values()):
        fail("the memories differ after the fleet went quiet")
    records = parse_dump(dumps["a"])
    acked = 0
    for name in ROBOTS:
        with open(fleet.path(name, ".acks")) as f:
            for line in f:
                kind, origin, origin_id, wall, counter, clock_origin = line.split()
                key = (origin, int(origin_id))
                if key not in records:
                    fail("%s acknowledged %s %s, which the fleet lost" % (name, kind, key))
                if kind == "relabel" and records[key] < (int(wall), int(counter), clock_origin):
                    fail("%s acknowledged a relabel of %s that the fleet's label predates" % (name, key))
                acked += 1
    for name in ROBOTS:
        stats = [l for l in fleet.last_run(name).splitlines() if " stats " in l]
        if not stats:
            fail(name + " printed no statistics")
        print(stats[-1])
    # b's last start caught up from the broker's retained state, whatever its session had queued.
    if int(fleet.last_run("b").split(" retained ")[1].split()[0]) == 0:
        fail("b's last run received no retained message")
    print("PASS: %d records, identical in all three journals; all %d acknowledged events present; %.1f s"
          % (len(records), acked, time.monotonic() - t0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
