# A site larger than one view (issue 19): a 2.4 m x 1.2 m gravel bed beside which the robot
# drives, starting at its right end. 12 stones: two small poured piles of 3, one stone beside a
# boulder (of two), the rest scattered; all within stone_depth_m of the near wall, the part of the
# bed the arm reaches from the strip the base drives on. Keys left out keep the defaults of
# sim/include/pushgrasp/sim/scenario.h.
name: field
type: field
seed: 1
settle_time_s: 1.5
stones: {count: 12, min_size_m: 0.03, max_size_m: 0.08, density_kg_m3: 2600, num_scanned: 1}
scatter:
  min_gap_m: 0.04           # between stones, piles and boulders
  margin_m: 0.06            # from the walls
field:
  length_m: 2.4             # along the drive (y)
  depth_m: 1.2              # away from the robot (x)
  start_offset_m: 0.3       # how far the bed reaches to the robot's right of its start
  stone_depth_m: 0.55       # stones and boulders lie within this of the near wall
  piles: 2
  pile_stones: 3
  pile_radius_m: 0.06       # a pile is poured within this of its centre
  boulders: 2
  beside_boulder: 1         # stones laid beside a boulder, one each
  boulder_size_m: 0.2
  boulder_gap_m: 0.01
  boulder_sink_m: 0.03
