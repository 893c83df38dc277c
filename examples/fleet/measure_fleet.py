#!/usr/bin/env python3
"""measure_fleet: what sharing costs per record on localhost, with a private broker (docs/fleet.md).

One robot ("author") meets --encounters objects; --listeners idle robots (no encounters of their own) merge what it
publishes, so their queue is drained as soon as a message arrives. Prints the author's bytes per message and the
listeners' learned -> merged latency (the author's journal sync, the broker hop, the listener's journal sync).
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fleet_three_robots as f3  # noqa: E402  (the broker and robot helpers)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", required=True)
    ap.add_argument("--work", default="/tmp/feeler_fleet_measure")
    ap.add_argument("--encounters", type=int, default=60)
    ap.add_argument("--listeners", type=int, default=2)
    a = ap.parse_args()
    broker = shutil.which("mosquitto") or "/usr/sbin/mosquitto"
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(os.path.join(a.work, "broker"))
    port = f3.free_port()
    conf = os.path.join(a.work, "mosquitto.conf")
    with open(conf, "w") as f:
        f.write("listener %d 127.0.0.1\nallow_anonymous true\npersistence true\npersistence_location %s/\n"
                "max_queued_messages 100000\n" % (port, os.path.join(a.work, "broker")))
    brk = subprocess.Popen([broker, "-c", conf], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    names = ["listener%d" % i for i in range(a.listeners)] + ["author"]
    procs, logs = {}, {}
    try:
        if not f3.wait_for_port(port, 10):
            sys.exit("the broker did not start")
        for i, n in enumerate(names):
            logs[n] = os.path.join(a.work, n + ".log")
            enc = a.encounters if n == "author" else 0
            with open(logs[n], "w") as log:
                procs[n] = subprocess.Popen([a.robot, "--name", n, "--journal", os.path.join(a.work, n + ".journal"),
                                             "--port", str(port), "--seed", str(100 + i), "--encounters", str(enc),
                                             "--interval-ms", "20"], stdout=log, stderr=subprocess.STDOUT)
            time.sleep(0.3 if n != "author" else 0)  # listeners subscribed before the author starts
        end = time.monotonic() + 300
        while "encounters done" not in open(logs["author"]).read() and time.monotonic() < end:
            time.sleep(0.2)
        time.sleep(1.0)
    finally:
        for p in procs.values():
            p.send_signal(signal.SIGTERM)
        for p in procs.values():
            p.wait(timeout=10)
        brk.terminate()
        brk.wait()
    for n in names:
        print([line for line in open(logs[n]).read().splitlines() if " stats " in line][-1])


if __name__ == "__main__":
    main()
