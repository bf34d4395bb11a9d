# The paper's idealised input, the offline runner's built-in formula vert-double-pulse.
name: vert-double-pulse
type: builtin
formula: vert-double-pulse
