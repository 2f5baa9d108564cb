/* brdf_int.h -- model definitions shared between the registry and tests. */
#ifndef GONIO_BRDF_INT_H
#define GONIO_BRDF_INT_H

#include <math.h>

#include "brdf.h"

extern const brdf_model brdf_lambert, brdf_phong, brdf_ward, brdf_ward_duer,
	brdf_ward_gmd, brdf_cook_torrance, brdf_ggx, brdf_gltf, brdf_gltf_metal,
	brdf_mitsuba_ggx, brdf_mitsuba_beckmann, brdf_metal_ggx,
	brdf_pbrt_coated;

/* Microfacet distributions per sr of half vectors (times cos^-1 of the
 * half vector's angle, as D is defined) for roughness a, half vector h,
 * and GGX's Smith Lambda at direction cosine cz (brdf_micro.c). */
double brdf_beckmann_d(double a, vec3 h);
double brdf_ggx_d(double a, vec3 h);
double brdf_ggx_lambda(double a, double cz);

/* Mirror of d about the +z normal. */
static inline vec3 brdf_mirror(vec3 d) { return v3(-d.x, -d.y, d.z); }

/* Reflect v about the unit half vector h: the light direction that
 * makes h the half vector of (l, v). */
static inline vec3 brdf_reflect(vec3 v, vec3 h)
{
	return v3_sub(v3_scale(h, 2.0 * v3_dot(v, h)), v);
}

/* Unit half vector from the angles of a sampled microfacet normal. */
static inline vec3 brdf_half_from(double tan_theta, double phi)
{
	double c = 1.0 / sqrt(1.0 + tan_theta * tan_theta);
	double s = tan_theta * c;

	return v3(s * cos(phi), s * sin(phi), c);
}

/* Shared by the Beckmann-like (Ward family) lobes: sample a half vector
 * whose density is exp(-tan^2 (cos^2/ax^2 + sin^2/ay^2)) /
 * (pi ax ay cos^3) per sr of half vectors, and its pdf. */
vec3 brdf_ward_sample_half(double ax, double ay, double u1, double u2);
double brdf_ward_half_pdf(double ax, double ay, vec3 h);

/* The light direction reflecting v about a sampled unit half vector h of
 * density half_pdf (per sr of half vectors), and its density; -1 when it
 * falls below the horizon. */
int brdf_light_from_half(vec3 v, vec3 h, double half_pdf, vec3 *l,
	double *pdf);
/* The unit half vector of (l, v); -1 when either is below the horizon. */
int brdf_half_of(vec3 l, vec3 v, vec3 *h);

#endif
