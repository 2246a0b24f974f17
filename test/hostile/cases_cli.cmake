# Hostile flags, configs and output folders.
