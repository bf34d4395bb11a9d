# A six-actuator hobby base on an Arduino-class controller fed binary frames over USB serial
# (motioncue-platform --driver template, or the driver section below): the default hexapod's
# geometry (configs/platform/default.yaml) with the template driver.
#
# The frame is the SimTools / FlyPT Mover "interface output" style: two 0xFF sync bytes, then the
# six actuator positions as 16-bit big-endian numbers over the whole stroke, 100 frames a second.
# Source: the frame layouts those tools' users configure for Arduino, ODrive and AASD servo
# controllers, as issue 25 gives them (for example <255><255>F1<A1>2<A2>...6<A6>!); no
# controller's firmware was at hand to check it against, so match start, frame and stop to your
# controller's sketch before you connect it. Its start and stop strings are ours: many sketches
# take none (leave them empty).
name: arduino-binary-hexapod
driver:
  kind: template
  template:
    output: serial:/dev/ttyACM0   # the controller's USB serial device
    baud: 115200                  # 8N1
    rate_hz: 100
    values: lengths               # actuator lengths, m, mapped onto the field's range
    field: {bits: 16, signed: false, byte_order: big, text: false, lo: 0.722, hi: 1.042}
    start: "<255><254>S"          # on engage
    frame: "<255><255><A1><A2><A3><A4><A5><A6>"
    stop: "<255><254>E"           # once parked, after a fault's settle, at exit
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
