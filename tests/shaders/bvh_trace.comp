// Traces a buffer of rays through the BVH (closest or any hit): the BVH GPU test compares
// it with a brute-force CPU reference, penumbra-bench times it.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bvh_trace_main.glsl"
