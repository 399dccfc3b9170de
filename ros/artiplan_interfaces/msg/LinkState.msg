# One link of an articulated object as perceived: its tag's planar pose on the table.
string name                 # l1 ... ln
float64 x                   # metres, the tag's centre (the link's midpoint), table frame
float64 y
float64 orientation_deg     # the link's absolute orientation in the table frame, degrees
bool seen                   # false: not detected in this frame (x, y, orientation meaningless)
float32 confidence          # 0..1
