# A small ROS map_server map (made for planfig's examples): 80 x 60 cells of 0.5 m, two
# rooms joined by a door, a table, a shelf and an unknown (grey) patch.
image: lab.pgm
resolution: 0.5
origin: [-2.0, -1.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
