# Default motion base: a six-degrees-of-freedom synergistic hexapod of the class of commercial
# electric bases (about 0.32 m actuator stroke, 0.5 m/s).
#
# How the coordinates were chosen: three pairs of base joints on a circle of radius 0.80 m at
# 0, 120 and 240 deg +- 8 deg, 0.70 m below the simulator reference point (SRP); three pairs of
# platform joints on a circle of radius 0.57 m at 60, 180 and 300 deg +- 10 deg, in the SRP's
# plane. Base joint at 120k + s*8 deg connects to platform joint at 120k + s*50 deg (s = +-1).
# The radii, angles and height were found by a search for the single-axis reach below, then
# rounded. The stroke is centred on the neutral length 0.8816 m. Single-axis reach
# (`motioncue-offline --geometry configs/platform/default.yaml --workspace`):
#   surge +0.249 / -0.274 m, sway +-0.237 m, heave +0.216 (down) / -0.194 (up) m,
#   roll +-20.2 deg, pitch +22.2 / -20.4 deg, yaw +-24.1 deg.
name: default-hexapod
base_joints_m:       # B_i: inertial axes, origin at the SRP's neutral position, z down
  - [0.792214, -0.111338, 0.700000]
  - [0.792214, 0.111338, 0.700000]
  - [-0.299685, 0.741747, 0.700000]
  - [-0.492529, 0.630409, 0.700000]
  - [-0.492529, -0.630409, 0.700000]
  - [-0.299685, -0.741747, 0.700000]
platform_joints_m:   # A_i: simulator axes, from the SRP
  - [0.366389, -0.436645, 0.000000]
  - [0.366389, 0.436645, 0.000000]
  - [0.194951, 0.535625, 0.000000]
  - [-0.561340, 0.098979, 0.000000]
  - [-0.561340, -0.098979, 0.000000]
  - [0.194951, -0.535625, 0.000000]
actuator:
  min_length_m: 0.722
  max_length_m: 1.042
  max_velocity_mps: 0.5        # commanded speed limit
  max_acceleration_mps2: 6.0   # commanded acceleration limit (about 0.6 g)
  soft_zone_fraction: 0.2      # soft limiting acts over the outer 20% of each side's stroke
  end_margin_m: 0.002          # engaged, the base's own reference keeps this clear of each end:
                               # room for the servo's tracking error (its overshoot measured
                               # 0.1 to 0.3 mm in the safety tests)
pilot_head_m: [0.0, 0.0, -1.0] # seated pilot's head 1 m above the SRP
servo:                         # simulated base: each actuator a second-order position servo
  bandwidth_hz: 12
  damping: 0.9
  max_velocity_mps: 0.6
  max_acceleration_mps2: 10.0
profile:                       # engage and settle motions
  max_velocity_mps: 0.1
  max_acceleration_mps2: 0.3
  max_jerk_mps3: 1.0
  brake_jerk_mps3: 100.0       # a moving base is first braked to rest (at the command
                               # acceleration limit, reached in 60 ms), then profiled
  park_margin_m: 0.005
  engage_fade_s: 1.0           # entering ENGAGED, the commands fade in from neutral over this
command_timeout_s: 0.05        # no fresh command for this long settles the base
first_command_timeout_s: 20    # engaged at neutral, the base waits this long for a first command
