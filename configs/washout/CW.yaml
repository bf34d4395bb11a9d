# CW: the classical washout (Table 1), Table 2 column CW: every slope G zero, so P = P0 always.
# The paper gives roll/sway values only (Table 2); surge/pitch and heave/yaw use the same
# values, except heave K_zb = 1 rad/s and yaw K3 = 2, K4 = 1 (w_n = 1 rad/s, zeta = 1) as
# settled in ALGORITHM.md. Values marked 'not from the paper' are the project's choices.
configuration: CW
cost_order: 4  # not used while every G is zero
surge_pitch:
  K_A_t: 0.5
  K_A_r: 0.5
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 0  # Table 2 leaves CW blank: no adaptation
  G2: 0
  G3: 0
  G4: 0
  W0: 0  # Table 2 leaves CW blank: weights act only through G
  W1: 0
  W2: 0
  W3: 0
  W4: 0
  W5: 0
  W6: 0
  W7: 0
  W8: 0
  W9: 0
  K1: 25
  K2: 10
  tilt_rate_limit_dps: 3  # 3 deg/s pitch, 2 deg/s roll (paper)
  tilt_accel_limit_dps2: 0  # not from the paper: 0 keeps its tilt-rate limit alone
  K3: 1
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
sway_roll:
  K_A_t: 0.5
  K_A_r: 0.5
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 0  # Table 2 leaves CW blank: no adaptation
  G2: 0
  G3: 0
  G4: 0
  W0: 0  # Table 2 leaves CW blank: weights act only through G
  W1: 0
  W2: 0
  W3: 0
  W4: 0
  W5: 0
  W6: 0
  W7: 0
  W8: 0
  W9: 0
  K1: 25
  K2: 10
  tilt_rate_limit_dps: 2  # 3 deg/s pitch, 2 deg/s roll (paper)
  tilt_accel_limit_dps2: 0  # not from the paper: 0 keeps its tilt-rate limit alone
  K3: 1
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
heave_yaw:
  K_A_t: 0.5
  K_A_r: 0.5
  f_limit_mps2: 5  # not from the paper: the base's acceleration capability
  w_limit_dps: 30  # not from the paper: the base's angular-rate capability
  P10: 1
  P20: 16
  P30: 8
  P40: 1
  G1: 0  # Table 2 leaves CW blank: no adaptation
  G2: 0
  G3: 0
  G4: 0
  W0: 0  # Table 2 leaves CW blank: weights act only through G
  W1: 0
  W2: 0
  W3: 0
  W4: 0
  W5: 0
  W6: 0
  W7: 0
  W8: 0
  W9: 0
  K3: 2  # yaw: second order, from ALGORITHM.md
  K4: 1  # yaw: from ALGORITHM.md
  Kzb: 1  # heave pre-filter: from ALGORITHM.md
  P23_band_lo: 0.25  # not from the paper: P2, P3 kept within 1/4..4 of reference
  P23_band_hi: 4
