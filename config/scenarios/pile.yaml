# The paper's E1 (IV-B): 5 stones poured from an upturned box that is then lifted away.
# Every key is optional; left-out keys keep the defaults of sim/include/pushgrasp/sim/scenario.h.
name: pile
type: pile
seed: 1
settle_time_s: 1.5          # simulated after the box is lifted
max_settle_time_s: 4.0      # keep settling until every stone is slower than rest_speed_mps
rest_speed_mps: 0.005
stones:
  count: 5
  min_size_m: 0.03          # longest extent
  max_size_m: 0.08
  density_kg_m3: 2600
  num_scanned: 1            # stones with the scanned shape (augmented_stacking/stone_0.ply)
pile:
  box_inner_m: 0.12
  box_height_m: 0.3
  offset_m: [0.0, 0.0]      # box centre relative to the bed centre
  hold_s: 0.6
  lift_s: 0.5
  lift_height_m: 0.3
