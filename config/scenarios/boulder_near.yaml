# The paper's E2 (Fig. 6): a stone beside a boulder too heavy to push (static).
# side: near (between boulder and robot), far (beyond the boulder), or line (beyond the boulder on
# the line from the workspace centre, so the boulder blocks a push toward the centre).
name: boulder_near
type: boulder
seed: 1
settle_time_s: 1.0
stones: {count: 1, num_scanned: 1}
boulder:
  side: near
  size_m: 0.2
  # boulder centre relative to the bed centre; the stone's push toward the centre clears the
  # boulder (at [0, 0.12] that line passed 9 cm from the centre of a boulder of 10 cm radius)
  offset_m: [0.12, 0.12]
  gap_m: 0.01
  sink_m: 0.03              # depth of the boulder in the gravel
