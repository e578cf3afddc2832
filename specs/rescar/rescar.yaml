# ResCar, the thesis's example 5-1: a rescue car on ResCap's map. When ResCap finds a casualty it
# wakes ResCar (sensor find_casualty) and passes its region; ResCar's any_region action drives
# there and brings the casualty back to left; then ResCar wakes ResCap again.
name: rescar
sensors: [find_casualty]
actions:
  - any_region: async_uninterruptible   # drive to the region ResCap passed (thesis §5.3.1)
map: map.yaml
specification: rescar.txt
options:
  parser: structured
  semantics: robotics
