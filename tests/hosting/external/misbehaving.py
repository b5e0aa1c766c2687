#!/usr/bin/env python3
"""A test controller that answers the protocol correctly (flippers at 0) until `after_s` of
simulated time, then misbehaves as its first argument says:
  exit     exits with status 3 without replying
  sleep    sleeps 30 s before replying (past any tick_timeout_s of the tests)
  garbage  prints a line that is not JSON
  shape    prints JSON without targets_rad
Used by tests/control/external_controller_test.cpp."""

import json
import sys
import time

how = sys.argv[1]
after_s = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


for line in sys.stdin:
    msg = json.loads(line)
    if msg["type"] == "hello":
        send({"type": "hello", "protocol": 1, "name": "misbehaving-" + how})
    elif msg["type"] == "reset":
        send({"type": "ready"})
    elif msg["time_s"] < after_s:
        send({"targets_rad": [0.0, 0.0, 0.0, 0.0], "mode": "fine"})
    elif how == "exit":
        sys.exit(3)
    elif how == "sleep":
        time.sleep(30)
    elif how == "garbage":
        sys.stdout.write("this is not json\n")
        sys.stdout.flush()
    elif how == "shape":
        send({"targets": [0, 0, 0, 0]})
