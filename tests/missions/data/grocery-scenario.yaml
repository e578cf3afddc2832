# The tests' own scenario for LTLMoP's grocery example: a spill, a missing item, a tap on the head.
duration: 80
robots:
  Grocery:
    vehicle: ground
    speed: 60
timeline:
  - {at: 15, set: {see_spill: true}}
  - {at: 25, set: {see_spill: false}}
  - {at: 40, set: {see_missingitem: true}}
  - {at: 50, set: {see_missingitem: false}}
  - {at: 60, set: {head_tapped: true}}
  - {at: 65, set: {head_tapped: false}}
