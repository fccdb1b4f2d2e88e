// Radiance of the environment toward a world direction: the shared sky and lat-long
// functions, rotation and intensity, exactly as penumbra::environmentRadiance on the CPU.
// The including shader declares `environment` (EnvironmentGpu) and `environmentMap`.
#ifndef PENUMBRA_LIB_ENVIRONMENT_GLSL
#define PENUMBRA_LIB_ENVIRONMENT_GLSL
#include "shared/environment_gpu.h"
#include "shared/latlong.h"
#include "shared/sky.h"

vec3 environmentRadiance(vec3 toward) {
    // The content turns by +rotation, so a world direction looks up the content at -rotation.
    vec3 d = rotateAboutY(normalize(toward), environment.cosRotation, -environment.sinRotation);
    vec3 radiance = vec3(0.0);
    if (environment.kind == kEnvironmentUniform) radiance = environment.color;
    else if (environment.kind == kEnvironmentSky) radiance = skyRadiance(environment.sky, d);
    else if (environment.kind == kEnvironmentLatLong)
        radiance = textureLod(environmentMap, latLongImageFromDirection(d), 0.0).rgb;
    return environment.intensity * radiance;
}

#endif
