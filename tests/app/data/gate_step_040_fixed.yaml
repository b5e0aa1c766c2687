# tests/app/data/gate_step_040.yaml with the fixed baseline controller (flippers held at 0):
# the same suite name, seed and scenarios, so the same trial seeds and draws, as when a
# controller repository runs its suite on a new build of its controller.
kind: suite
include: gate_step_040.yaml
controller: fixed
