/*
 * brdf_layer.c -- the models other renderers evaluate for a glossy
 * dielectric over a diffuse base, each as that renderer defines it, so a
 * material fitted through the meter reads its target there:
 *
 *   gltf              glTF 2.0 metallic-roughness, metallic 0 (with
 *                     KHR_materials_specular's weight and
 *                     KHR_materials_ior's index): Schlick's Fresnel of
 *                     F0 = ((ior - 1)/(ior + 1))^2 mixes the diffuse
 *                     base into GGX, alpha = roughness^2, separable
 *                     Smith visibility (the specification's Appendix B):
 *                       (1 - w F) Y / pi + w F D V
 *   mitsuba-ggx,      Mitsuba 3's roughplastic (linear): exact dielectric
 *   mitsuba-beckmann  Fresnel, GGX or Beckmann D, Smith G1 G1 (Beckmann's
 *                     G1 in Walter's rational form, as Mitsuba has it):
 *                       ks F D G / (4 cos cos)
 *                       + Y / (1 - R_i) T(cos_l) T(cos_v) / (pi eta^2)
 *   pbrt-coated       pbrt-v4's coateddiffuse (its stochastic layers read
 *                     in closed form, no absorption in the coat): GGX with
 *                     height-correlated Smith G and exact Fresnel on top,
 *                       F D G / (4 cos cos)
 *                       + Y / (1 - Y R_i) T(cos_l) T(cos_v) / (pi eta^2)
 *   gltf-metal        glTF metallic 1: (Y + (1 - Y)(1 - v.h)^5) D V
 *   metal-ggx         a conductor whose Fresnel is its colour: Mitsuba's
 *                     roughconductor (material none, GGX, Smith G1 G1) and
 *                     pbrt-v4's conductor from a reflectance at normal
 *                     incidence differ only in G; this is the former:
 *                       Y D G / (4 cos cos)
 *
 * Y is the diffuse (or metal) colour's luminance: the lobe is the whole
 * BRDF (brdf_model.whole_param), so the meter, which reads luminance,
 * reads the renderer's angle-dependent diffuse part as it is.  T(c) =
 * 1 - F(eta, c) is the smooth interface's transmittance and R_i = 1 -
 * (1 - R_e)/eta^2 its internal diffuse reflectance, R_e = 2 int F mu dmu:
 * Mitsuba tabulates T and R_i for the rough interface instead (within
 * 1 % of T up to alpha 0.1), pbrt walks the layers at random.
 */
#include "brdf_int.h"

/* Gauss-Legendre nodes and weights on [0, 1], 12 points. */
static const double gl_x[12] = {
	0.009219682876640, 0.047941371814763, 0.115048662902848,
	0.206341022856691, 0.316084250500910, 0.437383295744266,
	0.562616704255735, 0.683915749499090, 0.793658977143309,
	0.884951337097152, 0.952058628185237, 0.990780317123360,
};
static const double gl_w[12] = {
	0.023587668193256, 0.053469662997659, 0.080039164271673,
	0.101583713361533, 0.116746268269177, 0.124573522906701,
	0.124573522906701, 0.116746268269177, 0.101583713361533,
	0.080039164271673, 0.053469662997659, 0.023587668193256,
};

/* The smooth interface's internal diffuse reflectance R_i. */
static double
internal_reflectance(double eta)
{
	double re = 0.0;
	int i;

	for (i = 0; i < 12; i++)
		re += 2.0 * gl_w[i] * gl_x[i] * num_fresnel_dielectric(eta, gl_x[i]);
	return 1.0 - (1.0 - re) / (eta * eta);
}

static double
tan2_of(double cz)
{
	return (1.0 - cz * cz) / (cz * cz);
}

/* Smith G1 of GGX and (Walter's rational form) of Beckmann. */
static double
ggx_g1(double a, double cz)
{
	return 2.0 / (1.0 + sqrt(1.0 + a * a * tan2_of(cz)));
}

static double
beckmann_g1(double a, double cz)
{
	double b = 1.0 / (a * sqrt(tan2_of(cz)));

	if (!(b < 1.6))
		return 1.0;
	return (3.535 * b + 2.181 * b * b) / (1.0 + 2.276 * b + 2.577 * b * b);
}

static double
schlick5(double c)
{
	double m = 1.0 - fabs(c), m2 = m * m;

	return m2 * m2 * m;
}

/* ---- glTF --------------------------------------------------------------- */

/* p = { roughness, specular weight, ior, Y } */
static double
gltf_lobe(const double *p, vec3 l, vec3 v)
{
	double a = p[0] * p[0], w = p[1], f0 = (p[2] - 1.0) / (p[2] + 1.0);
	double fr, vis, d;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	f0 = fmin(f0 * f0, 1.0);
	fr = f0 + (1.0 - f0) * schlick5(v3_dot(v, h));
	d = brdf_ggx_d(a, h);
	vis = 1.0 / ((l.z + sqrt(a * a + (1.0 - a * a) * l.z * l.z)) *
	    (v.z + sqrt(a * a + (1.0 - a * a) * v.z * v.z)));
	return (1.0 - w * fr) * p[3] / NUM_PI + w * fr * d * vis;
}

static double
gltf_width(const double *p)
{
	return sqrt(2.0) * p[0] * p[0];
}

const brdf_model brdf_gltf = {
	.name = "gltf",
	.summary = "glTF 2.0 metallic-roughness dielectric: (1 - w F) Y/pi + "
		"w F D V, GGX alpha = roughness^2, Schlick F",
	.nparams = 4,
	.params = {
		{ "roughness", "roughnessFactor (GGX alpha = roughness^2)", 1e-3,
		  1.0, 0.3, -1, 1 },
		{ "specular", "KHR_materials_specular specularFactor", 0.0, 1.0,
		  1.0, -1, 0 },
		{ "ior", "KHR_materials_ior ior (1.5: F0 = 0.04)", 1.0, 3.0, 1.5,
		  -1, 0 },
		{ "base_y", "luminance of baseColorFactor (default: of -d)", 0.0,
		  1.0, 0.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .power_tail = 1, .whole_param = 4,
	.lobe = gltf_lobe, .width = gltf_width,
};

/* p = { roughness, Y } */
static double
gltf_metal_lobe(const double *p, vec3 l, vec3 v)
{
	double a = p[0] * p[0], fr, vis;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	fr = p[1] + (1.0 - p[1]) * schlick5(v3_dot(v, h));
	vis = 1.0 / ((l.z + sqrt(a * a + (1.0 - a * a) * l.z * l.z)) *
	    (v.z + sqrt(a * a + (1.0 - a * a) * v.z * v.z)));
	return fr * brdf_ggx_d(a, h) * vis;
}

const brdf_model brdf_gltf_metal = {
	.name = "gltf-metal",
	.summary = "glTF 2.0 metallic-roughness metal: (Y + (1 - Y)(1 - v.h)^5) "
		"D V, GGX alpha = roughness^2",
	.nparams = 2,
	.params = {
		{ "roughness", "roughnessFactor (GGX alpha = roughness^2)", 1e-3,
		  1.0, 0.3, -1, 1 },
		{ "base_y", "luminance of baseColorFactor (default: of -d)", 0.0,
		  1.0, 0.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .power_tail = 1, .whole_param = 2,
	.lobe = gltf_metal_lobe, .width = gltf_width,
};

/* ---- Mitsuba 3 ---------------------------------------------------------- */

/* The diffuse part of a dielectric-coated base of luminance y. */
static double
coated_diffuse(double y, double eta, double ri, int nonlinear, vec3 l,
	vec3 v)
{
	double t = (1.0 - num_fresnel_dielectric(eta, l.z)) *
	    (1.0 - num_fresnel_dielectric(eta, v.z));

	return y / (1.0 - (nonlinear ? y * ri : ri)) * t /
	    (NUM_PI * eta * eta);
}

/* p = { alpha, specular_reflectance, eta, Y }; beckmann: the other D */
static double
mitsuba_lobe(const double *p, vec3 l, vec3 v, int beckmann)
{
	double a = p[0], eta = p[2], d, g, spec;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	if (beckmann) {
		d = brdf_beckmann_d(a, h);
		g = beckmann_g1(a, l.z) * beckmann_g1(a, v.z);
	} else {
		d = brdf_ggx_d(a, h);
		g = ggx_g1(a, l.z) * ggx_g1(a, v.z);
	}
	spec = p[1] * num_fresnel_dielectric(eta, v3_dot(v, h)) * d * g /
	    (4.0 * l.z * v.z);
	return spec + coated_diffuse(p[3], eta, internal_reflectance(eta), 0,
	    l, v);
}

static double
mitsuba_ggx_lobe(const double *p, vec3 l, vec3 v)
{
	return mitsuba_lobe(p, l, v, 0);
}

static double
mitsuba_beckmann_lobe(const double *p, vec3 l, vec3 v)
{
	return mitsuba_lobe(p, l, v, 1);
}

static double
alpha_width(const double *p)
{
	return sqrt(2.0) * p[0];
}

#define MITSUBA_PARAMS { \
	{ "alpha", "alpha of the distribution", 1e-4, 1.0, 0.1, -1, 1 }, \
	{ "ks", "specular_reflectance", 0.0, 1.0, 1.0, -1, 0 }, \
	{ "eta", "int_ior / ext_ior (polypropylene in air: 1.4896)", 1.001, \
	  3.0, 1.49 / 1.000277, -1, 0 }, \
	{ "diffuse_y", "luminance of diffuse_reflectance (default: of -d)", \
	  0.0, 1.0, 0.5, -1, 0 }, \
}

const brdf_model brdf_mitsuba_ggx = {
	.name = "mitsuba-ggx",
	.summary = "Mitsuba 3 roughplastic, GGX: ks F D G1 G1 / (4 cos cos) + "
		"coated diffuse",
	.nparams = 4, .params = MITSUBA_PARAMS,
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .power_tail = 1, .whole_param = 4,
	.lobe = mitsuba_ggx_lobe, .width = alpha_width,
};

const brdf_model brdf_mitsuba_beckmann = {
	.name = "mitsuba-beckmann",
	.summary = "Mitsuba 3 roughplastic, Beckmann: ks F D G1 G1 / (4 cos cos) "
		"+ coated diffuse",
	.nparams = 4, .params = MITSUBA_PARAMS,
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .whole_param = 4,
	.lobe = mitsuba_beckmann_lobe, .width = alpha_width,
};

/* p = { alpha, Y }: specular_reflectance Y, Fresnel 1 */
static double
metal_ggx_lobe(const double *p, vec3 l, vec3 v)
{
	double a = p[0];
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	return p[1] * brdf_ggx_d(a, h) * ggx_g1(a, l.z) * ggx_g1(a, v.z) /
	    (4.0 * l.z * v.z);
}

const brdf_model brdf_metal_ggx = {
	.name = "metal-ggx",
	.summary = "a conductor reflecting its colour: Y D G1 G1 / (4 cos cos), "
		"GGX (Mitsuba roughconductor, material none)",
	.nparams = 2,
	.params = {
		{ "alpha", "GGX alpha", 1e-4, 1.0, 0.1, -1, 1 },
		{ "metal_y", "luminance of the reflectance (default: of -d)", 0.0,
		  1.0, 0.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .power_tail = 1, .whole_param = 2,
	.lobe = metal_ggx_lobe, .width = alpha_width,
};

/* ---- pbrt-v4 ------------------------------------------------------------ */

/* p = { alpha, eta, Y } */
static double
pbrt_coated_lobe(const double *p, vec3 l, vec3 v)
{
	double a = p[0], eta = p[1], g;
	vec3 h;

	if (brdf_half_of(l, v, &h) != 0)
		return 0.0;
	g = 1.0 / (1.0 + brdf_ggx_lambda(a, l.z) + brdf_ggx_lambda(a, v.z));
	return num_fresnel_dielectric(eta, v3_dot(v, h)) * brdf_ggx_d(a, h) * g /
	    (4.0 * l.z * v.z) +
	    coated_diffuse(p[2], eta, internal_reflectance(eta), 1, l, v);
}

const brdf_model brdf_pbrt_coated = {
	.name = "pbrt-coated",
	.summary = "pbrt-v4 coateddiffuse: F D G / (4 cos cos), GGX with "
		"height-correlated G, + coated diffuse",
	.nparams = 3,
	.params = {
		{ "roughness", "roughness = alpha (remaproughness false)", 1e-4,
		  1.0, 0.1, -1, 1 },
		{ "eta", "index of the coat", 1.001, 3.0, 1.5, -1, 0 },
		{ "reflectance_y", "luminance of reflectance (default: of -d)", 0.0,
		  1.0, 0.5, -1, 0 },
	},
	.has_lobe = 1, .has_fresnel = 1, .roughness = 0, .roughness_up = 1,
	.spec_default = 1.0, .power_tail = 1, .whole_param = 3,
	.lobe = pbrt_coated_lobe, .width = alpha_width,
};
