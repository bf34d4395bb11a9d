# The paper's idealised input, the offline runner's built-in formula long-double-pulse.
name: long-double-pulse
type: builtin
formula: long-double-pulse
