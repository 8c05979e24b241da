# Defect: unknown key 'colour'.
format: srw-target/1
pose: {position: [3.4, 0, 0]}
box: {size: [1, 1, 1]}
colour: red
