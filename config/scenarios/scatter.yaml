# Separated stones dropped onto the gravel.
name: scatter
type: scatter
seed: 1
settle_time_s: 1.0
stones: {count: 8, min_size_m: 0.03, max_size_m: 0.08, density_kg_m3: 2600, num_scanned: 1}
scatter:
  min_gap_m: 0.04           # between stone bounding circles
  margin_m: 0.06            # from the walls
