# The MOOG 6DOF2000E electric motion base, driven over its Ethernet interface in DOF mode
# (motioncue-platform --driver moog6dof2000e, or the driver section below).
#
# Sources, and what is not sourced:
# - The protocol, the 60 Hz frame rate, the engage time (about 11 s) and the DOF envelope are from
#   public code that drives this base: ericloewe/MCIS (src/include/MOOG6DOF2000E.h,
#   src/MCIS_MB_interface.cpp; BSD-3). The envelope, about the base's neutral: surge and lateral
#   +-0.381 m, heave 0 (settled) to -0.4572 m (up, heave positive down) with neutral at -0.2286,
#   roll and yaw +-0.50605 rad (29.0 deg), pitch +-0.57585 rad (33.0 deg). None of it was checked
#   on a real base.
# - The base's joint coordinates are not in any public source at hand. In DOF mode the base does
#   its own kinematics, so the joints below are used only to turn the chain's actuator lengths
#   into the pose the base is sent (and its feedback pose back into lengths). They are the default
#   hexapod's (configs/platform/default.yaml), whose whole stroke-limited workspace lies inside
#   the envelope above with room to spare (single-axis reach: surge +0.249 / -0.274 m, sway
#   +-0.237 m, heave +0.216 / -0.194 m, roll +-20.2 deg, pitch +22.2 / -20.4 deg, yaw +-24.1 deg;
#   `motioncue-offline --geometry configs/platform/moog-6dof2000e.yaml --workspace`): the chain's
#   own limits act before the base's envelope, so a valid chain never draws ENVELOPE or CMD_RANGE.
#   The driver still keeps every frame 5 mm (or 5 mrad) inside the envelope, and counts it if it
#   ever has to.
# - servo: unused with this driver (the simulated base's model).
name: moog-6dof2000e
driver:
  kind: moog6dof2000e
  moog6dof2000e:
    base: 192.168.0.10:991     # an example: the base's address on your network, and port 991
    bind: 0.0.0.0:0            # sent from any local address, from a port the system picks
    rate_hz: 60
    silent_s: 0.25             # no valid response for this long faults the base
    engage_timeout_s: 30       # START to ENGAGED (the base takes about 11 s)
    park_timeout_s: 30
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
