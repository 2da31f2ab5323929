# Ground-truth state of one vehicle of the simulation (evaluation only; never perception input).

# Vehicle id in the simulation.
uint32 id
# Position of the vehicle centre in the road frame [m]: x along the road, y to the left.
float64 x_m
float64 y_m
# Heading relative to the road direction [rad], positive counter-clockwise.
float64 heading_rad
# Speed [m/s] and longitudinal acceleration [m/s^2].
float64 speed_mps
float64 accel_mps2
# Lane index (0 is the rightmost lane).
int32 lane
# Footprint length and width [m].
float64 length_m
float64 width_m
# True for the autonomous vehicle.
bool is_av
