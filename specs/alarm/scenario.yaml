# Example 4-2 in the built-in simulator: `fprimepy demo alarm`. A patrols; an enemy appears, A stops
# where it is and wakes B, which sounds the alarm at the post until the enemy has gone.
duration: 70
robots:
  Patrol:
    vehicle: quadrotor
    speed: 40
    altitude: 20
    actions:
      wake_alarm: mark
  Alarm:
    vehicle: ground
    speed: 10
    stay_time: 5              # it never leaves the post: one state a 5 s
    actions:
      alarm: alarm
timeline:
  - {at: 30, set: {enemy: true}}
  - {at: 45, set: {enemy: false}}
