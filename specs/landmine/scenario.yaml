# Example 4-3 in the built-in simulator: `fprimepy demo landmine`. R1 patrols the fields around
# the lake; it detects a mine, stops, and sends R2 its region; R2 drives there around the lake,
# clears the mine and returns to the depot; R1 patrols on.
duration: 100
robots:
  Landmine:
    vehicle: quadrotor
    speed: 30
    altitude: 15
  Clearer:
    vehicle: ground
    speed: 20
    actions:
      any_region: {do: fetch, work_time: 4}
timeline:
  - {at: 35, set: {landmine: true}}
