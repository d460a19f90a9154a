# A VPG test case (data/real/vpg): objects outside the upstream workspace are dropped.
name: vpg_test_10_obj_00
type: vpg
seed: 1
settle_time_s: 1.0
vpg:
  file: ../../data/real/vpg/test-cases/test-10-obj-00.txt
