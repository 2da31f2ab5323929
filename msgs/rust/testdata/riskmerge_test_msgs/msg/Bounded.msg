# Test-only type: field kinds the suite's messages do not use (bounded strings and
# sequences, byte, defaults, a 64-bit constant). Not part of the ROS package.
string<=8 name "abc"
int16[<=3] values [1, -2]
string<=4[2] tags
string[<=5] words
byte b 7
uint8[] data
float32[3] f [1.0, 2.0, 3.5]
uint64 BIG=18446744073709551615
bool flag true
