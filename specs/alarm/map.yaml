# Alarm, the thesis's example 4-2: patrol drone A patrols the four areas; alarm robot B always
# stays at the command post `post`. When A senses an enemy it stops where it is and wakes B,
# which sounds the alarm (B's sensor a_find_enemy). Both robots share this map. Metric, y up.
# No region overlaps another, so the decomposition is one convex piece per region.
description: Alarm patrol map (thesis example 4-2; B stays at post)
units: m
boundary: [[0, 0], [600, 0], [600, 450], [0, 450]]
regions:
  - name: left
    points: [[0, 150], [250, 150], [250, 300], [0, 300]]
    color: "#4c72b0"
  - name: up
    points: [[0, 300], [600, 300], [600, 450], [0, 450]]
    color: "#55a868"
  - name: down
    points: [[0, 0], [600, 0], [600, 150], [0, 150]]
    color: "#dd8452"
  - name: right
    points: [[350, 150], [600, 150], [600, 300], [350, 300]]
    color: "#8172b3"
  - name: post
    points: [[250, 150], [350, 150], [350, 300], [250, 300]]
    color: "#937860"
