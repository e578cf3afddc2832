# ResCar, the thesis's example 5-1: a rescue car on the ResCap world (example 4-1, figure 4-4).
# The car starts in `left`, its home; when ResCap finds a casualty it passes its current piece
# (for example p9) to ResCar, which drives there along the shortest chain of pieces and brings
# the casualty back to `left`. The geometry is ResCap's, vertex for vertex, so both robots'
# decompositions name the same pieces and a piece name means the same place to both. The no-fly
# zone only restricts aircraft: for the car it is an ordinary region it may cross.
description: ResCar rescue car map (thesis example 5-1, the ResCap world; home is left)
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
