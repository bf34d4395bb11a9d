# A six-actuator hobby base whose controller reads decimal text (motioncue-platform --driver
# template, or the driver section below): the default hexapod's geometry
# (configs/platform/default.yaml) with the template driver.
#
# The frame is the text form of the same "interface output" style: a letter before each
# actuator's position, written as a decimal number of 0 to 1023 (10 bits) over the whole stroke,
# and an X to end the frame, 60 frames a second; for example A512B512C512D512E512F512X at
# neutral. Source: the text layout issue 25 gives (A<A1>B<A2>...X, decimal text), as SimTools and
# FlyPT Mover users configure it for Arduino sketches that parse text; no firmware was at hand to
# check it against, so match it to your controller's sketch before you connect it.
name: arduino-text-hexapod
driver:
  kind: template
  template:
    output: serial:/dev/ttyUSB0
    baud: 115200
    rate_hz: 60
    values: lengths
    field: {bits: 10, signed: false, text: true, lo: 0.722, hi: 1.042}
    start: ""
    frame: "A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X"
    stop: ""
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
