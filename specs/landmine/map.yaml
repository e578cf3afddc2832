# Landmine, the thesis's example 4-3: mine-detecting drone R1 patrols the four fields; when it
# detects a landmine it stops and sends the mine-clearing vehicle R2 its current piece; R2 drives
# there (its `any_region` action) and clears the mine, starting from and returning to `depot`.
# A lake in the middle is an obstacle: it is cut out of the fields, so R2's shortest paths go
# around it. field_sw wraps around the depot (an L shape, split into convex pieces).
description: Landmine detection and clearing map (thesis example 4-3; R2's home is depot)
units: m
boundary: [[0, 0], [500, 0], [500, 400], [0, 400]]
regions:
  - name: depot
    points: [[0, 0], [100, 0], [100, 100], [0, 100]]
    color: "#937860"
  - name: field_sw
    points: [[100, 0], [250, 0], [250, 200], [0, 200], [0, 100], [100, 100]]
    color: "#dd8452"
  - name: field_se
    points: [[250, 0], [500, 0], [500, 200], [250, 200]]
    color: "#c44e52"
  - name: field_nw
    points: [[0, 200], [250, 200], [250, 400], [0, 400]]
    color: "#55a868"
  - name: field_ne
    points: [[250, 200], [500, 200], [500, 400], [250, 400]]
    color: "#4c72b0"
  - name: lake
    obstacle: true
    points: [[210, 160], [290, 160], [320, 200], [290, 240], [210, 240], [180, 200]]
    color: "#64b5cd"
