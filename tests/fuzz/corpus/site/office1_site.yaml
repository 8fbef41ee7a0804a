# A site file for one real Kinect frame: pcl-test-kinect/office1.pcd (PCL's test data; an office
# with one closed wooden-framed door in the back wall). The frame's VIEWPOINT is
# "0 0 0 0 1 0 0": the sensor is turned 180 degrees about x in the world, so the world here has
# x right, y up and z pointing back towards the camera, metres; the door stands at z = -5.1.
objects:
  - id: office_door
    model: door
    # The door and its frame, plus 0.6 m in front of it (where the leaf swings when open) and
    # 0.4 m behind it (the corridor an open door shows).
    area: { center: [-0.12, -0.33, -4.9], size: [1.5, 2.3, 1.2] }
    grid: [7, 10, 5]
    labels: [closed, open]
    min_points: 3
