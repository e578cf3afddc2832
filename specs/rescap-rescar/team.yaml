# ResCap and ResCar, the thesis's example 5-1: when ResCap finds a casualty it takes a photo, stays,
# and wakes ResCar with its region; ResCar drives there, carries the casualty back to `left`, and
# tells ResCap the casualty is gone, so ResCap resumes its patrol.
name: rescue
missions:
  - {spec: ../rescap/rescap.yaml, title: ResCap}
  - {spec: ../rescar/rescar.yaml, title: ResCar}
links:
  # a wake-up that carries a value: ResCar's find_casualty follows ResCap's take_photo, with ResCap's region
  - {from: ResCap.take_photo, to: ResCar.find_casualty, value: region}
  # a plain wake-up: when ResCar's any_region has finished, ResCap no longer senses the casualty
  - {from: ResCar.any_region, when: finished, to: ResCap.ground_casualty, set: false}
