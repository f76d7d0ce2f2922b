# A constant engine torque: no firing pulses.
harmonics: []
