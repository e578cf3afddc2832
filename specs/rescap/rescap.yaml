# ResCap, the thesis's example 4-1: a rescue combat air patrol drone patrols four areas around a
# no-fly zone; it attacks enemy aircraft and photographs ground casualties (thesis §4.1.1, table 4-1).
name: rescap
sensors: [enemy, ground_casualty]
actions:
  - attack: async_uninterruptible       # once started it runs to the end (thesis table 3-1)
  - attack_over: sync
  - take_photo: sync
customs: [attack_mode]
map: map.yaml
specification: rescap.txt
options:
  parser: structured
  decompose: true
  convexify: true
  region_encoding: binary
  semantics: robotics                   # LTLMoP's (slugs --sysInitRoboticsSemantics)
