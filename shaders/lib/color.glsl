// Display encodings of linear values (docs/techniques.md, section 1). Inputs are clamped to [0, 1]
// first, as a UNORM write would, so pow never sees a negative base.
#ifndef PENUMBRA_LIB_COLOR_GLSL
#define PENUMBRA_LIB_COLOR_GLSL

// IEC 61966-2-1 sRGB: linear toe below 0.0031308, then 1.055 x^(1/2.4) - 0.055.
vec3 encodeSrgbExact(vec3 linear) {
    vec3 x = clamp(linear, 0.0, 1.0);
    vec3 lo = 12.92 * x;
    vec3 hi = 1.055 * pow(x, vec3(1.0 / 2.4)) - 0.055;
    return mix(hi, lo, lessThanEqual(x, vec3(0.0031308)));
}

// The inverse of encodeSrgbExact.
vec3 decodeSrgbExact(vec3 encoded) {
    vec3 x = clamp(encoded, 0.0, 1.0);
    vec3 lo = x / 12.92;
    vec3 hi = pow((x + 0.055) / 1.055, vec3(2.4));
    return mix(hi, lo, lessThanEqual(x, vec3(0.04045)));
}

// The lecture's gamma correction for a display with gamma 2.2 (docs/techniques.md, section 1).
vec3 encodePow22(vec3 linear) { return pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)); }

#endif
