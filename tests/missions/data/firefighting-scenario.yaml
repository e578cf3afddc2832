# The tests' own scenario for LTLMoP's firefighting example: a person, then a hazardous item.
duration: 80
robots:
  Firefighting:
    vehicle: ground
    speed: 60
timeline:
  - {at: 15, set: {person: true}}
  - {at: 30, set: {person: false}}
  - {at: 45, set: {hazardous_item: true}}
  - {at: 60, set: {hazardous_item: false}}
