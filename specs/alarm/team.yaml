# The thesis's example 4-2 as a team: patrol drone A (patrol.yaml) wakes alarm robot B (alarm.yaml).
name: alarm
missions:
  - {spec: patrol.yaml, title: Patrol}
  - {spec: alarm.yaml, title: Alarm}
links:
  # a plain wake-up: B senses a_find_enemy while A is activating wake_alarm
  - {from: Patrol.wake_alarm, to: Alarm.a_find_enemy}
