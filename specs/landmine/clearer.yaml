# Landmine, the thesis's example 4-3, robot R2: the mine-clearing vehicle waits at the depot; when
# R1 finds a mine (sensor find_landmine) its any_region action drives to R1's region and clears
# the mine (thesis §4.2.2, "extending the action set": □(○find_landmine ↔ ○any_region)).
name: clearer
sensors: [find_landmine]
actions:
  - any_region: async_uninterruptible
map: map.yaml
options:
  parser: structured
  semantics: robotics
specification: |
  Env starts with false
  Robot starts in depot with false
  Do any_region if and only if you are sensing find_landmine
  If you are activating any_region or you were activating any_region then stay there
  If you are not sensing find_landmine then go to depot and stay there
