# One stone within 0.1 m of the bed centre.
name: single
type: single
seed: 1
settle_time_s: 1.0
stones: {count: 1, num_scanned: 1}
