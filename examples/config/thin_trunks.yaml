# Registration points every 0.15 m instead of 0.3 m, for forests of thin trunks
# (radius 5-25 cm): `penalty_mapper --config examples/config/thin_trunks.yaml ...`.
# Less lag along the track, at about 1.3x the time per scan and 42 instead of 28
# bytes per map point. Why, and the measurements: README, "Registration-point
# spacing: what is left of the lag".
map:
  target_leaf: 0.15
