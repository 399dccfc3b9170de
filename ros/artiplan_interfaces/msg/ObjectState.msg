# The perceived (or true) state of an articulated object at one instant.
uint8 SOURCE_TAGS = 0       # tags read off the camera image (ArUco) or the simulated tag sensor
uint8 SOURCE_DEPTH = 1      # the depth camera's point cloud
uint8 SOURCE_TRUTH = 2      # the simulator's true state (never used for decisions)
uint8 SOURCE_EXPECTED = 3   # where a step in flight should leave the object (the executive's)

std_msgs/Header header      # stamp: when the frame was taken; frame_id: table
string object_id
uint64 sequence             # the frame's number, from the world's camera
float64 base_x              # metres, where joint j1 is (from the first link's tag)
float64 base_y
LinkState[] links           # one per link, l1 first
float64[] joint_angles_deg  # one per joint: l_i's orientation minus l_(i-1)'s (l_0: the table)
uint8 source
