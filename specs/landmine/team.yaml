# The thesis's example 4-3 as a team: mine detector R1 (landmine.yaml) sends mine clearer R2
# (clearer.yaml) its region when it finds a mine; R2 clears it and R1 no longer senses it.
name: demining
missions:
  - {spec: landmine.yaml, title: Landmine}
  - {spec: clearer.yaml, title: Clearer}
links:
  # a wake-up carrying a value: R2's find_landmine follows R1's find_landmine, with R1's region
  - {from: Landmine.find_landmine, to: Clearer.find_landmine, value: region}
  # when R2's trip (any_region) has finished, the mine is cleared: R1 no longer senses it
  - {from: Clearer.any_region, when: finished, to: Landmine.landmine, set: false}
