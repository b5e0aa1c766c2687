# A NIST-like arena lane: a step, stairs up and down, a stepfield and rubble, one after another.
kind: terrain
description: "arena course: step, stairs up/down, stepfield, rubble"
type: composite
pieces:
  - type: step
    height_m: 0.20
    distance_m: 1.5
    length_m: 2.0
  - type: stairs
    riser_m: 0.20
    inclination_deg: 40
    count: 4
    distance_m: 1.5
    landing_m: 1.5
  - type: stairs
    riser_m: 0.20
    inclination_deg: 40
    count: 4
    distance_m: 0.5
    landing_m: 1.5
    direction: down
  - type: stepfield
    layout: hill
    columns: 10
    rows: 10
    max_units: 3
    distance_m: 1.0
  - type: rubble
    density: 0.25
    length_m: 3.0
    distance_m: 1.0
