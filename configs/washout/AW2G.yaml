# AW2G: cost order 2, adaptive gains on all filters (Table 1).
# Values: Table 2 column AW2G.
# The paper gives roll/sway values only (Table 2); surge/pitch and heave/yaw use the same
# values, except heave K_zb = 1 rad/s and yaw K3 = 2, K4 = 1 (w_n = 1 rad/s, zeta = 1) as
# settled in ALGORITHM.md. Values marked 'not from the paper' are the project's choices.
configuration: AW2G
cost_order: 2
surge_pitch:
  K_A_t: 1
  K_A_r: 1
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 5
  G2: 0
  G3: 0
  G4: 3
  W0: 0  # zero in every adaptive set: the paper found any value unstable
  W1: 0.5
  W2: 3
  W3: 10
  W4: 4
  W5: 3
  W6: 0.5
  W7: 0
  W8: 0
  W9: 1
  K1: 25
  K2: 10
  tilt_rate_limit_dps: 3  # 3 deg/s pitch, 2 deg/s roll (paper)
  tilt_accel_limit_dps2: 0  # not from the paper: 0 keeps its tilt-rate limit alone
  K3: 1
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
sway_roll:
  K_A_t: 1
  K_A_r: 1
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 5
  G2: 0
  G3: 0
  G4: 3
  W0: 0  # zero in every adaptive set: the paper found any value unstable
  W1: 0.5
  W2: 3
  W3: 10
  W4: 4
  W5: 3
  W6: 0.5
  W7: 0
  W8: 0
  W9: 1
  K1: 25
  K2: 10
  tilt_rate_limit_dps: 2  # 3 deg/s pitch, 2 deg/s roll (paper)
  tilt_accel_limit_dps2: 0  # not from the paper: 0 keeps its tilt-rate limit alone
  K3: 1
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
heave_yaw:
  K_A_t: 1
  K_A_r: 1
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 5
  G2: 0
  G3: 0
  G4: 3
  W0: 0  # zero in every adaptive set: the paper found any value unstable
  W1: 0.5
  W2: 3
  W3: 10
  W4: 4
  W5: 3
  W6: 0.5
  W7: 0
  W8: 0
  W9: 1
  K3: 2  # yaw: second order, from ALGORITHM.md
  K4: 1  # yaw: from ALGORITHM.md
  Kzb: 1  # heave pre-filter: from ALGORITHM.md
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
