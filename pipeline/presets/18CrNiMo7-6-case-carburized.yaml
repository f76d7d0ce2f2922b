# S-N curves of case-carburized gear steel, ISO 6336-5 quality MQ: bending
# sigmaFlim*YST = 430 MPa * 2 = 860 MPa from 3e6 cycles (YNT 2.5 static to 1e3), contact
# sigmaHlim = 1500 MPa from 5e7 cycles (ZNT 1.6 static to 1e5).
bending:
  points:
  - cycles: 1000.0
    stress_mpa: 2150.0
  - cycles: 3000000.0
    stress_mpa: 860.0
contact:
  points:
  - cycles: 100000.0
    stress_mpa: 2400.0
  - cycles: 50000000.0
    stress_mpa: 1500.0
