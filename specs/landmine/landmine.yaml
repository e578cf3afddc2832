# Landmine, the thesis's example 4-3, robot R1: the mine-detecting drone patrols the fields; when it
# detects a landmine it stops and sends the clearer R2 (landmine/clearer.yaml) its position
# (action find_landmine, a port call with the current region as its parameter).
name: landmine
sensors: [landmine]
actions:
  - find_landmine: sync
map: map.yaml
options:
  parser: structured
  semantics: robotics
specification: |
  Env starts with false
  Robot starts in depot with false
  Do find_landmine if and only if you are sensing landmine
  If you are sensing landmine then stay there
  Group fields is field_sw, field_se, field_nw, field_ne
  If you are not sensing landmine then visit all fields
