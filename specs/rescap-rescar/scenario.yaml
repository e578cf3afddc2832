# ResCap and ResCar in the built-in simulator (thesis §5.3): `fprimepy demo rescap-rescar`.
# ResCap patrols; when it senses a ground casualty it takes a photo, stays, and sends ResCar its
# region; ResCar drives there the shortest way (it may cross the no-fly zone: it is a car), picks
# the casualty up, drives back to left, and tells ResCap the casualty is gone; ResCap patrols on.
duration: 100
robots:
  ResCap:
    vehicle: quadrotor
    speed: 40
    altitude: 20
    avoid: [nofly]
    actions:
      attack: {do: descend, altitude: 5}
      attack_over: climb
      take_photo: photo
  ResCar:
    vehicle: ground           # turtlebot3 in the thesis
    speed: 30
    stay_time: 5              # waiting at home: one state a 5 s, as in the thesis's logs
    actions:
      any_region: {do: fetch, work_time: 3}
timeline:
  - {at: 40, set: {ground_casualty: true}}
