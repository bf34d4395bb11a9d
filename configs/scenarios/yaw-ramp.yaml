# The paper's idealised input, the offline runner's built-in formula yaw-ramp.
name: yaw-ramp
type: builtin
formula: yaw-ramp
