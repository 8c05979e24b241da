# Defect: the box has no size (missing geometry).
format: srw-target/1
pose: {position: [3.4, 0, 0]}
box: {center: [0, 0, 0]}
