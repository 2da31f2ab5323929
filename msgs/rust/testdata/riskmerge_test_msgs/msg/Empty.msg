# Test-only type without fields (rosidl gives it a uint8 placeholder member).
