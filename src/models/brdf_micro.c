/*
 * brdf_micro.c -- microfacet models with their own Fresnel term:
 * Cook-Torrance (Beckmann D, V-cavity G) and GGX (Smith G), both in the
 * modern normalisation D G F / (4 cos_i cos_o), which is the one that
 * tends to the standard's 100 GU as the roughness goes to 0 at n = 1.567.
 */
#include "brdf_int.h"

/* tan^2 of the unit half vector's polar angle from its components: as
 * 1 - cos^2 it would keep only -log10(t2) + 16 digits, a noise the meter
 * cannot integrate below t2 ~ 1e-12 (slopes of 1e-6). */
static double
half_tan2(vec3 h, double c2)
{
	return (h.x * h.x + h.y * h.y) / c2;
}

double
brdf_beckmann_d(double m, vec3 h)
{
	double c2 = h.z * h.z, t2 = half_tan2(h, c2);

	return exp(-t2 / (m * m)) / (NUM_PI * m * m * c2 * c2);
}

static double
ct_lobe(const double *p, vec3 l, vec3 v)
{
	double m = p[0], ior = p[1], vh, g;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	vh = v3_dot(v, h);
	g = fmin(1.0, fmin(2.0 * h.z * v.z / vh, 2.0 * h.z * l.z / vh));
	return brdf_beckmann_d(m, h) * g * num_fresnel_dielectric(ior, vh) /
		(4.0 * l.z * v.z);
}

static double
ct_width(const double *p)
{
	return sqrt(2.0) * p[0];
}

/* Beckmann half vectors, density D cos per sr: Ward's isotropic sampler
 * draws exactly that. */
static int
ct_sample(const double *p, vec3 v, double u1, double u2, vec3 *l,
	double *pdf)
{
	vec3 h = brdf_ward_sample_half(p[0], p[0], u1, u2);

	return brdf_light_from_half(v, h, brdf_beckmann_d(p[0], h) * h.z, l, pdf);
}

static double
ct_pdf(const double *p, vec3 l, vec3 v)
{
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	return brdf_beckmann_d(p[0], h) * h.z / (4.0 * v3_dot(v, h));
}

const brdf_model brdf_cook_torrance = {
	.name = "cook-torrance",
	.summary = "Cook-Torrance: Beckmann D, V-cavity G, exact Fresnel, "
		"D G F / (4 cos_i cos_o)",
	.nparams = 2,
	.params = {
		{ "m", "RMS facet slope (Beckmann)", 1e-6, 1.0, 0.05, -1, 1 },
		{ "ior", "refractive index of the Fresnel term", 1.01, 4.0, 1.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0,
	.lobe = ct_lobe, .width = ct_width, .sample = ct_sample, .pdf = ct_pdf,
};

double
brdf_ggx_d(double a, vec3 h)
{
	double c2 = h.z * h.z, t2 = half_tan2(h, c2), q = 1.0 + t2 / (a * a);

	return 1.0 / (NUM_PI * a * a * c2 * c2 * q * q);
}

/* Smith Lambda for GGX. */
double
brdf_ggx_lambda(double a, double cz)
{
	double t2 = (1.0 - cz * cz) / (cz * cz);

	return 0.5 * (-1.0 + sqrt(1.0 + a * a * t2));
}

static double
ggx_lobe(const double *p, vec3 l, vec3 v)
{
	double a = p[0], vh, g;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	vh = v3_dot(v, h);
	g = 1.0 / (1.0 + brdf_ggx_lambda(a, l.z) + brdf_ggx_lambda(a, v.z));
	return brdf_ggx_d(a, h) * g * num_fresnel_dielectric(p[1], vh) /
		(4.0 * l.z * v.z);
}

static double
ggx_width(const double *p)
{
	return sqrt(2.0) * p[0];
}

/* GGX half vectors: tan^2 = a^2 u / (1 - u), density D cos per sr. */
static int
ggx_sample(const double *p, vec3 v, double u1, double u2, vec3 *l,
	double *pdf)
{
	double a = p[0];
	vec3 h = brdf_half_from(a * sqrt(u1 / (1.0 - u1)), 2.0 * NUM_PI * u2);

	return brdf_light_from_half(v, h, brdf_ggx_d(a, h) * h.z, l, pdf);
}

static double
ggx_pdf(const double *p, vec3 l, vec3 v)
{
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	return brdf_ggx_d(p[0], h) * h.z / (4.0 * v3_dot(v, h));
}

const brdf_model brdf_ggx = {
	.name = "ggx",
	.summary = "GGX / Trowbridge-Reitz with Smith G and exact Fresnel",
	.nparams = 2,
	.params = {
		{ "alpha", "GGX roughness", 1e-6, 1.0, 0.05, -1, 1 },
		{ "ior", "refractive index of the Fresnel term", 1.01, 4.0, 1.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0,
	.power_tail = 1,
	.lobe = ggx_lobe, .width = ggx_width, .sample = ggx_sample, .pdf = ggx_pdf,
};
