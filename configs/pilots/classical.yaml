# A pilot who prefers the classical washout everywhere (no schedule).
pilot: classical
params: ../washout/CW.yaml
