# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
radio, 1

CompileOptions:
convexify: True
parser: structured
fastslow: False
decompose: False
use_region_bit_encoding: True

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
demo.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
person, 1
fire, 0


======== SPECIFICATION ========

Spec: # Specification in structured English
Env starts with false
Robot starts in r1 with false
Infinitely often not person
Do radio if and only if you are sensing person
If you are sensing person then stay there
Visit r1
Visit r4

