# cbostm template: the occupancy signature of one recorded frame (docs/templates.md)
format: cbostm-template/1
object: "office_door"
label: "closed"
grid: [7, 10, 5]
fingerprint: "ec027ec777f2d43e"
source: "../shared/data/external/pcl-test-kinect/office1.pcd"
recorded_at: "2026-12-12T17:06:15Z"
points: 39022
occupied: 136
# one line per z layer, bottom first; in each, rows y = 0.. separated by spaces, x from left to right
bits:
  - "0000000 0000000 0000000 0000000 0110000 0111000 0010000 0100000 0000000 0000000"
  - "0111110 1111111 1111111 1111111 1111111 1111111 0111110 1111111 0111111 1111111"
  - "0111111 1100011 1100011 1100011 1100011 1100011 1100011 1100011 1100011 1111111"
  - "0111111 0000001 0000001 0000001 0000001 0000001 0000001 0000000 0000000 0000001"
  - "0111111 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000 0000000"
