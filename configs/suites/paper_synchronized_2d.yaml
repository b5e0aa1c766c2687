# configs/suites/paper.yaml with the synchronized_2d baseline controller instead of kanazawa2025.
kind: suite
include: paper.yaml
name: paper_synchronized_2d
controller: synchronized_2d
