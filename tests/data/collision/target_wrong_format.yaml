# Defect: unsupported format.
format: srw-target/2
pose: {position: [3.4, 0, 0]}
box: {size: [1, 1, 1]}
