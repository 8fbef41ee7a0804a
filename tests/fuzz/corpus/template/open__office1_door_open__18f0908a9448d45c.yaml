# cbostm template: the occupancy signature of one recorded frame (docs/templates.md)
format: cbostm-template/1
object: "office_door"
label: "open"
grid: [7, 10, 5]
fingerprint: "ec027ec777f2d43e"
source: "office1.pcd with the door-leaf pixels (u 258-359, v 165-384) seeing 1.5 m further (tests/cli/test_office1.cpp, opened())"
recorded_at: "2026-12-12T17:06:16Z"
points: 16590
occupied: 104
# one line per z layer, bottom first; in each, rows y = 0.. separated by spaces, x from left to right
bits:
  - "0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000"
  - "0111010 1100011 1100011 1100011 1100011 1100011 0100010 1100011 0100011 1111111"
  - "0111111 1100011 1100011 1100011 1100011 1100011 1100011 1100011 1100011 1111111"
  - "0111111 0000001 0000001 0000001 0000001 0000001 0000001 0000000 0000000 0000001"
  - "0111111 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000"
