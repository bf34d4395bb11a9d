# The paper's idealised input, the offline runner's built-in formula uncoordinated-roll.
name: uncoordinated-roll
type: builtin
formula: uncoordinated-roll
