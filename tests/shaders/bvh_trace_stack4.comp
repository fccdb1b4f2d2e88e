// The trace kernel with a 4-entry stack, far below the builder's depth bound: the test that
// overflows are counted (rather than silently dropped) runs it on a deep tree.
#version 460
#extension GL_GOOGLE_include_directive : require
#define PENUMBRA_BVH_STACK_SIZE 4
#include "bvh_trace_main.glsl"
