# Boeing 747-like: a pushover to 0.7 g, then a pull-up to 1.3 g.
name: pushover-pullup
type: manoeuvre
manoeuvre: pushover-pullup
duration_s: 24
airspeed_mps: 120
load_delta_g: 0.3
