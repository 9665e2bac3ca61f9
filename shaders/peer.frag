#version 460
// The peer's fragment stage writes the triangle id (1 + primitive index).
layout(location = 0) out uint id;
void main() { id = uint(gl_PrimitiveID) + 1u; }
