# Defect: The file is a YAML list, not a map.
#
- format: srw-robot/1
- name: tiny
