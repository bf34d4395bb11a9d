# The declaration of every washout parameter: the one place each is declared.
#
# The build turns this file into the schema's table (common/washout/schema_gen.cpp writes
# param_table.inc; a mistake here fails the build with this file's line and the field). YAML
# loading and storing, validation of each value, the console's listing, the supervisory rate
# limiter of eq. (5) and the adaptive P's return to their references all come from it. The
# relations between parameters (stability at the loop step, attitude ceilings) are checked by
# hand in param_schema.cpp: they are the valuable part and do not fit a table.
#
# Bounds and rate limits are the project's choices (the paper gives none): wide enough for every
# configuration of Tables 1 and 2, rates slow enough that a whole change of set takes a few
# seconds.
#
# Each parameter, once for every pair it applies to (in the order below, pair by pair):
#   key          the YAML key inside the pair's section ({n}: index + 1, {i}: index)
#   member       the ChannelParams member it is; with count, an array member, one entry a element
#   count        how many elements (keys, symbols and descriptions then take {n} and {i})
#   symbol       the paper's symbol ({s}: the pair's suffix x, y, z; {r}: its rotation)
#   unit         the unit in files and on the console
#   scale_to_si  SI value = file value * scale_to_si: a number, or deg (pi / 180)
#   min, max     bounds, file units
#   rate         the rate limit of a live change, file units per second, eq. (5)
#   pairs        the pairs it applies to (default: all three)
#   description  one line for the console and the docs
version: 1

pairs:
  - {name: surge_pitch, suffix: x, rotation: theta}
  - {name: sway_roll, suffix: y, rotation: phi}
  - {name: heave_yaw, suffix: z, rotation: psi}

parameters:
  - key: K_A_t
    member: K_t
    symbol: "K_A^{s}"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 2
    rate: 0.1
    description: scale of the specific-force increment
  - key: K_A_r
    member: K_r
    symbol: "K_A^{r}"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 2
    rate: 0.1
    description: scale of the angular rate
  - key: f_limit_mps2
    member: f_limit
    symbol: LIM_f
    unit: m/s^2
    scale_to_si: 1
    min: 0
    max: 20
    rate: 1
    description: limit of the scaled specific-force increment
  - key: w_limit_dps
    member: w_limit
    symbol: LIM_w
    unit: deg/s
    scale_to_si: deg
    min: 0
    max: 120
    rate: 10
    description: limit of the scaled angular rate

  # The references of the adaptive P1..P4. Their rate limit is also the rate at which a P whose
  # slope is zero returns to its reference (ALGORITHM.md).
  - key: P10
    member: P0[0]
    symbol: "P_{s}10"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 2
    rate: 0.1
    description: reference translational gain
  - key: P20
    member: P0[1]
    symbol: "P_{s}20"
    unit: 1/s^2
    scale_to_si: 1
    min: 0.01
    max: 400
    rate: 2
    description: reference translational w_n^2
  - key: P30
    member: P0[2]
    symbol: "P_{s}30"
    unit: 1/s
    scale_to_si: 1
    min: 0.01
    max: 100
    rate: 1
    description: reference translational 2 zeta w_n
  - key: P40
    member: P0[3]
    symbol: "P_{s}40"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 2
    rate: 0.1
    description: reference rotational gain

  - key: "G{n}"
    member: G
    count: 4
    symbol: "G_{s}{n}"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 1.0e+5
    rate: 100
    description: "steepest-descent slope of P{n}"
  - key: "W{i}"
    member: W
    count: 10
    symbol: "W_{s}{i}"
    unit: "-"
    scale_to_si: 1
    min: 0
    max: 1.0e+5
    rate: 50
    description: "cost weight of error e{i}"

  - key: K1
    member: K1
    symbol: "K_{s}1"
    unit: 1/s^2
    scale_to_si: 1
    min: 0.01
    max: 400
    rate: 5
    pairs: [surge_pitch, sway_roll]
    description: tilt low-pass w_n^2
  - key: K2
    member: K2
    symbol: "K_{s}2"
    unit: 1/s
    scale_to_si: 1
    min: 0.01
    max: 100
    rate: 2
    pairs: [surge_pitch, sway_roll]
    description: tilt low-pass 2 zeta w_n
  # Not zero: a zero limit freezes the tilt wherever it stands.
  - key: tilt_rate_limit_dps
    member: tilt_rate_limit
    symbol: LIM
    unit: deg/s
    scale_to_si: deg
    min: 0.1
    max: 10
    rate: 1
    pairs: [surge_pitch, sway_roll]
    description: tilt-rate limit
  # Not the paper's: 0 keeps its behaviour. Above 0, the tilt rate changes no faster than this,
  # so that the pilot's head does not feel the rate limit let go (omega_dot x r_p).
  - key: tilt_accel_limit_dps2
    member: tilt_accel_limit
    symbol: LIM_a
    unit: deg/s^2
    scale_to_si: deg
    min: 0
    max: 1000
    rate: 10
    pairs: [surge_pitch, sway_roll]
    description: "tilt angular-acceleration limit (0: none)"
  - key: K3
    member: K3
    symbol: "K_{s}3"
    unit: 1/s
    scale_to_si: 1
    min: 0.001
    max: 50
    rate: 0.2
    description: rotational high-pass break frequency
  - key: K4
    member: K4
    symbol: "K_{s}4"
    unit: 1/s^2
    scale_to_si: 1
    min: 0
    max: 100
    rate: 0.2
    pairs: [heave_yaw]
    description: yaw high-pass w_n^2 (second order)
  - key: Kzb
    member: Kzb
    symbol: "K_{s}b"
    unit: 1/s
    scale_to_si: 1
    min: 0.001
    max: 50
    rate: 0.2
    pairs: [heave_yaw]
    description: heave pre-filter break frequency
  - key: P23_band_lo
    member: band_lo
    symbol: "-"
    unit: "-"
    scale_to_si: 1
    min: 0.01
    max: 1
    rate: 0.5
    description: lowest P2, P3 as a fraction of reference
  - key: P23_band_hi
    member: band_hi
    symbol: "-"
    unit: "-"
    scale_to_si: 1
    min: 1
    max: 100
    rate: 0.5
    description: highest P2, P3 as a multiple of reference
