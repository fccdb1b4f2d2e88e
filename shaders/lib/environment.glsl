// Radiance of the environment toward a world direction: the shared sky and lat-long
// functions, rotation and intensity, exactly as penumbra::environmentRadiance on the CPU.
// The including shader declares `environmentMap` and, for environmentRadiance, `environment`
// (EnvironmentGpu).
#ifndef PENUMBRA_LIB_ENVIRONMENT_GLSL
#define PENUMBRA_LIB_ENVIRONMENT_GLSL
#include "shared/environment_gpu.h"
#include "shared/latlong.h"
#include "shared/sky.h"

// An includer that knows the kind when its pipeline is made defines PENUMBRA_ENVIRONMENT_KIND
// (a specialisation constant; kEnvironmentAnyKind reads it at run time): lavapipe runs the
// code of every kind otherwise, the lat-long map's filtered fetch included.
#ifndef PENUMBRA_ENVIRONMENT_KIND
#define PENUMBRA_ENVIRONMENT_KIND kEnvironmentAnyKind
#endif

// The radiance of environment `e` (whose lat-long map, if any, is `environmentMap`).
vec3 environmentRadianceOf(EnvironmentGpu e, vec3 toward) {
    // The content turns by +rotation, so a world direction looks up the content at -rotation.
    vec3 d = rotateAboutY(normalize(toward), e.cosRotation, -e.sinRotation);
    vec3 radiance = vec3(0.0);
    uint kind = PENUMBRA_ENVIRONMENT_KIND == kEnvironmentAnyKind ? e.kind : PENUMBRA_ENVIRONMENT_KIND;
    if (kind == kEnvironmentUniform) radiance = e.color;
    else if (kind == kEnvironmentSky) radiance = skyRadiance(e.sky, d);
    else if (kind == kEnvironmentLatLong) radiance = textureLod(environmentMap, latLongImageFromDirection(d), 0.0).rgb;
    return e.intensity * radiance;
}

vec3 environmentRadiance(vec3 toward) {
    return environmentRadianceOf(environment, toward);
}

#endif
