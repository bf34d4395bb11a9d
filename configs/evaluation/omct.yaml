# Input amplitudes of motioncue-omct's six runs (the project's choice: ICAO Doc 9625's own
# table is not available here). One amplitude per run, the same at every frequency: small
# enough that, for the shipped sets on the default base, no limit acts over most of the band,
# large enough to be measured well above the numerical noise. Where a limit does act, the point
# is flagged "limited" in omct.csv and drawn open in the plots.
# Tests 1, 2, 7, 8 are measured in the pitch and roll runs, 3 in the yaw run, 4, 5, 6, 9, 10 in
# the surge, sway and heave runs.
roll_rate_dps: 1.0      # deg/s (an attitude of 1/omega deg: 10 deg at 0.1 rad/s)
pitch_rate_dps: 1.0     # deg/s
yaw_rate_dps: 2.0       # deg/s
surge_mps2: 0.3         # m/s^2: specific force increment
sway_mps2: 0.3          # m/s^2
heave_mps2: 0.5         # m/s^2
