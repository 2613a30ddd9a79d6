# The paper read literally: a constant outward thrust F_P = 1450 N (Table 3) and hydrodynamic
# resistance on the ship-relative velocity, R = c v|v| with the same c = 23200 N s^2/m^2 as the
# towing reading. At rest the UUV pulls 1450 N outward; starting to reel in from x = 2.5 m then
# needs a drive force of about 1.6 kN, and holding it near the dock is impossible (see
# docs/model.md). Kept to show why the towing reading is the default.
defaults:
  - towing
  - _self_

hydro:
  mode: literal
  bias: 0.0                 # N, unused in literal mode
