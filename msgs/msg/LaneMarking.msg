# One lane-marking detection of a side-looking camera, in the vehicle frame.

std_msgs/Header header

# Which marking: of the AV's own lane, on its left or its right.
uint8 SIDE_LEFT=0
uint8 SIDE_RIGHT=1
uint8 side

# False when no marking was detected (dropout, out of view); the geometry is then 0.
bool detected

# Lateral distance from the vehicle origin to the marking [m], positive to the left.
float64 lateral_offset_m

# Direction of the marking relative to the vehicle heading [rad], positive counter-clockwise.
float64 heading_rad

# Curvature of the marking [1/m], positive turning left.
float64 curvature_per_m

# Detection quality in [0, 1].
float64 quality

# Marking type.
uint8 TYPE_UNKNOWN=0
uint8 TYPE_DASHED=1
uint8 TYPE_SOLID=2
uint8 marking_type
