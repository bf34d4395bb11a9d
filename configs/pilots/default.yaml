# A pilot profile: the preferred set (and schedule) invoked at the start of a session
# (motioncue-supervisor --pilot default).
pilot: default
params: ../washout/AW4G.yaml
schedule: ../schedules/default.yaml
