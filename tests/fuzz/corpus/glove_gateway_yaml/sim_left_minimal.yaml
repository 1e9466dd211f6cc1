driver: sim
side: left
sim: {}
