#!/usr/bin/env python3
"""An example external crawlbench controller (standard library only).

crawlbench starts this program once per worker and talks to it in JSON lines on
stdin/stdout (protocol: src/control/README.md, "External controller protocol"):
  <- {"type": "hello", "protocol": 1, ...}      -> {"type": "hello", "protocol": 1, "name": ...}
  <- {"type": "reset", "params": {...}}         -> {"type": "ready"}       (each trial)
  <- {"type": "tick", "time_s": ..., ...}       -> {"targets_rad": [LF, LB, RF, RB], ...}
It ends when stdin closes. Logs go to stderr: stdout carries the protocol only.

The rule is the built-in `imu_leveling` baseline's, in the same floating-point operations, so
its trials reproduce the built-in's records:
  dθ_f/dt = gain·(−σ_f·pitch' + λ_f·roll') − leak·(θ_f − nominal)
with σ_f = +1 front / −1 rear, λ_f = +1 left / −1 right, a deadband on the IMU angles and
targets clamped to the joint limits. Params (YAML `params:`): gain_per_s, leak_per_s,
deadband_deg, nominal_deg, joint_limit_deg, and label_modes (true: report "leveling" while a
tilt beyond the deadband is being corrected, "level" otherwise, for metrics.time_in_mode_s).
With the argument --cloud it asks for the point cloud too, with --elevation-map for the
elevation grid (it uses neither: the control bench measures what receiving them costs).
"""

import json
import math
import sys

PROTOCOL = 1
KNOWN = {"gain_per_s", "leak_per_s", "deadband_deg", "nominal_deg", "joint_limit_deg",
         "label_modes"}


class Leveling:
    def __init__(self, params):
        unknown = set(params) - KNOWN
        if unknown:
            raise ValueError("unknown parameter(s): " + ", ".join(sorted(unknown)))
        self.gain = float(params.get("gain_per_s", 1.5))
        self.leak = float(params.get("leak_per_s", 0.2))
        self.deadband = float(params.get("deadband_deg", 2.0)) * math.pi / 180.0
        self.nominal = float(params.get("nominal_deg", 0.0)) * math.pi / 180.0
        self.limit = (float(params["joint_limit_deg"]) * math.pi / 180.0
                      if "joint_limit_deg" in params else 1.2217304763960306)
        self.label_modes = bool(params.get("label_modes", False))
        self.started = False
        self.last_time = 0.0
        self.targets = [self.nominal] * 4

    def band(self, x):
        if abs(x) <= self.deadband:
            return 0.0
        return x - self.deadband if x > 0 else x + self.deadband

    def tick(self, msg):
        t = msg["time_s"]
        dt = max(0.0, t - self.last_time) if self.started else 0.0
        self.started = True
        self.last_time = t
        pitch = self.band(msg["pitch_rad"])
        roll = self.band(msg["roll_rad"])
        for i in range(4):  # LF, LB, RF, RB
            sigma = 1.0 if i in (0, 2) else -1.0
            side = 1.0 if i in (0, 1) else -1.0
            rate = self.gain * (-sigma * pitch + side * roll) - \
                self.leak * (self.targets[i] - self.nominal)
            self.targets[i] = min(max(self.targets[i] + rate * dt, -self.limit), self.limit)
        reply = {"targets_rad": self.targets}
        if self.label_modes:
            reply["mode"] = "leveling" if (pitch != 0.0 or roll != 0.0) else "level"
        return reply


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def main():
    controller = None
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg.get("type")
        if kind == "hello":
            hello = {"type": "hello", "protocol": PROTOCOL, "name": "leveling_controller.py"}
            inputs = {"--cloud": "cloud", "--elevation-map": "elevation_map"}
            hello["inputs"] = [inputs[a] for a in sys.argv[1:] if a in inputs]
            send(hello)
        elif kind == "reset":
            try:
                controller = Leveling(msg.get("params", {}))
            except ValueError as e:
                send({"error": str(e)})
                continue
            send({"type": "ready"})
        elif kind == "tick":
            send(controller.tick(msg))
        else:
            send({"error": "unknown message type %r" % kind})


if __name__ == "__main__":
    main()
