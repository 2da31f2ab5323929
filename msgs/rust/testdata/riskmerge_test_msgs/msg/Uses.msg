# Test-only type: nesting, sequences of structs, arrays longer than 32, arrays of bool and
# string, and Rust keywords as field names.
Bounded[<=2] items
Empty e
std_msgs/Header header
Empty[] many
geometry_msgs/Point[4] corners
float64[40] big
bool[3] flags
string[2] names
string type
uint8 match
int32 loop
