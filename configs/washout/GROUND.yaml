# GROUND: ground handling (the project's set, not from the paper): AW4G with the runway's
# cues favoured: full heave for the touchdown bump and rumble, less surge and tilt for braking
# and take-off acceleration, yaw for steering.
# The paper gives roll/sway values only (Table 2); surge/pitch and heave/yaw use the same
# values, except heave K_zb = 1 rad/s and yaw K3 = 2, K4 = 1 (w_n = 1 rad/s, zeta = 1) as
# settled in ALGORITHM.md. Values marked 'not from the paper' are the project's choices.
configuration: GROUND
cost_order: 4
surge_pitch:
  K_A_t: 0.6  # ground: braking and take-off acceleration scaled down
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
  W2: 20
  W3: 50
  W4: 4
  W5: 3
  W6: 3
  W7: 0
  W8: 0
  W9: 2
  K1: 25
  K2: 10
  tilt_rate_limit_dps: 2  # ground: slower pitch tilt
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
  W2: 20
  W3: 50
  W4: 4
  W5: 3
  W6: 3
  W7: 0
  W8: 0
  W9: 2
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
  P20: 9  # ground: lower heave break frequency (3 rad/s) for the bump
  P30: 6  # ground: heave damping 1
  P40: 1
  G1: 5
  G2: 0
  G3: 0
  G4: 3
  W0: 0  # zero in every adaptive set: the paper found any value unstable
  W1: 0.5
  W2: 20
  W3: 50
  W4: 4
  W5: 3
  W6: 3
  W7: 0
  W8: 0
  W9: 2
  K3: 2  # yaw: second order, from ALGORITHM.md
  K4: 1  # yaw: from ALGORITHM.md
  Kzb: 1  # heave pre-filter: from ALGORITHM.md
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
