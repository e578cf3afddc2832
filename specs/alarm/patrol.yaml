# Alarm, the thesis's example 4-2, robot A: the patrol drone patrols the four areas; when it senses
# an enemy it stops where it is and wakes B (action wake_alarm, wired to B's a_find_enemy).
name: patrol
sensors: [enemy]
actions:
  - wake_alarm: sync
map: map.yaml
options:
  parser: structured
  semantics: robotics
specification: |
  Env starts with false
  Robot starts in left with false
  Do wake_alarm if and only if you are sensing enemy
  If you are sensing enemy then stay there
  Group areas is left, up, down, right
  If you are not sensing enemy then visit all areas
