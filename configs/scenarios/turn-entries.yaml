# Boeing 747-like: three alternating coordinated turn entries at approach speed.
name: turn-entries
type: manoeuvre
manoeuvre: turn-entries
duration_s: 60
airspeed_mps: 80
bank_deg: 25
roll_rate_dps: 5
