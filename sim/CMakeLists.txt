# The MuJoCo world and cameras land with the simulation issue.
