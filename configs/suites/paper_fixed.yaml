# configs/suites/paper.yaml with the fixed baseline controller instead of kanazawa2025.
kind: suite
include: paper.yaml
name: paper_fixed
controller: fixed
