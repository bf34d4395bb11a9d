# An approach through moderate Dryden turbulence (MIL-F-8785C low altitude); the seed makes it
# repeatable.
name: approach-turbulence
type: approach
duration_s: 60
start_altitude_m: 300
turbulence: {intensity_mps: 2.0, altitude_m: 150, airspeed_mps: 75, seed: 42}
