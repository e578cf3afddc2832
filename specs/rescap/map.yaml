# ResCap, the thesis's example 4-1 (figure 4-4): a rescue combat air patrol drone patrols four
# areas; a no-fly zone lies between them and overlaps all four. Metric coordinates, y up.
# Decomposed, the map gives 12 convex pieces (the thesis's p2..p14): two for left and right,
# four for up and down (the no-fly zone cuts a notch into each, leaving three convex parts),
# and one piece in each area that is also in nofly.
description: ResCap patrol map (thesis example 4-1, figure 4-4)
units: m
boundary: [[0, 0], [600, 0], [600, 450], [0, 450]]
regions:
  - name: left
    points: [[0, 150], [300, 150], [300, 300], [0, 300]]
    color: "#4c72b0"
  - name: up
    points: [[0, 300], [600, 300], [600, 450], [0, 450]]
    color: "#55a868"
  - name: down
    points: [[0, 0], [600, 0], [600, 150], [0, 150]]
    color: "#dd8452"
  - name: right
    points: [[300, 150], [600, 150], [600, 300], [300, 300]]
    color: "#8172b3"
  - name: nofly
    points: [[200, 100], [400, 100], [400, 350], [200, 350]]
    color: "#c44e52"
