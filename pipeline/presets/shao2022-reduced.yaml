# The paper's Eq. (12) network on the shao2022 parameters: 8 DOF (engine, gears 2 and 4,
# load and the translations of gears 2 and 4), gears 4 and 5 merged into one body, no idle
# pair; the 1000 position only.
preset: shao2022
network: shao2022-reduced
