# ResCap in the built-in simulator (thesis §5.2): `fprimepy demo rescap`.
# The drone takes off (8 s), patrols the four areas around the no-fly zone, meets an enemy
# (attack: it descends; attack_mode; attack_over: it climbs back once the enemy is gone), then
# finds a ground casualty (take_photo, and it stays until the casualty is gone).
duration: 95
robots:
  ResCap:
    vehicle: quadrotor        # hector quadrotor in the thesis
    speed: 40                 # m/s: about 5 s from piece to piece, as in figure 5-9
    altitude: 20              # cruise altitude; take-off at 2.5 m/s takes 8 s
    climb_rate: 2.5
    avoid: [nofly]
    stay_time: 2
    actions:
      attack: {do: descend, altitude: 5}
      attack_over: climb
      take_photo: photo
timeline:
  - {at: 24, set: {enemy: true}}
  - {at: 40, set: {enemy: false}}
  - {at: 66, set: {ground_casualty: true}}
  - {at: 78, set: {ground_casualty: false}}
