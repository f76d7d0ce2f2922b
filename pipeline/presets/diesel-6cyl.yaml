# Firing pulses of a six-cylinder four-stroke diesel, as ratios of the mean engine torque
# (assumed; the paper gives none): only multiples of order 3 survive at the crank; order 3
# of the gas torque is about the mean torque at rated load, less about 20 % of
# reciprocating-inertia torque; higher orders fall about threefold each.
harmonics:
  - order: 3.0
    amplitude_ratio: 0.8
    phase_rad: 0.0
  - order: 6.0
    amplitude_ratio: 0.25
    phase_rad: 0.0
  - order: 9.0
    amplitude_ratio: 0.08
    phase_rad: 0.0
