# Alarm, the thesis's example 4-2, robot B: the alarm robot always stays at the command post and
# sounds the alarm when patrol drone A wakes it (sensor a_find_enemy: "A found an enemy").
# Robot A is alarm/patrol.yaml.
name: alarm
sensors: [a_find_enemy]
actions:
  - alarm: async_interruptible
map: map.yaml
options:
  parser: structured
  semantics: robotics
specification: |
  Env starts with false
  Robot starts in post with false
  # B always stays at the command post
  Always post
  # thesis §4.2.2: □(○a_find_enemy ↔ ○alarm)
  Do alarm if and only if you are sensing a_find_enemy
