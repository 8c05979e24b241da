# Defect: The format is srw-state/2.
format: srw-state/2
