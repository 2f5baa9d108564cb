/*
 * brdf.h -- the registry of reflection models.
 *
 * Every part of gonio (meter, fitter, writers, renderer) sees the same
 * models through this table.  A material is
 *
 *     rho(l, v) = C (1 - s) / pi  +  s S f(p; l, v)
 *
 * with colour C (RGB), specularity s, S = 1 (plastic: white highlight) or
 * S = C (metal), and f the model's specular lobe (1/sr) with its shape
 * parameters p.  This is the convention of Radiance's plastic, metal,
 * plasfunc and metfunc, so a material measured here renders the same
 * there.  The lambert model has no lobe (s is forced to 0).
 *
 * Directions are unit vectors in the local frame: normal +z, tangent +x
 * (the anisotropic alpha_x axis), l toward the light, v toward the viewer.
 * Every lobe is unchanged when l and v are mirrored together across the
 * xz or the yz plane (the meter halves its work on that symmetry).
 */
#ifndef GONIO_BRDF_H
#define GONIO_BRDF_H

#include "base/err.h"
#include "base/num.h"

#define BRDF_MAX_PARAMS 4

typedef struct brdf_param {
	const char *name;       /* "alpha_x", "exponent", "m", "ior", ... */
	const char *meaning;    /* one line for usage and man pages */
	double lo, hi;          /* valid closed range */
	double def;             /* default value */
	int same_as;            /* index whose value it takes when unset, or -1 */
	int log_scale;          /* 1 when sweeps and fits should work in log */
} brdf_param;

typedef struct brdf_model {
	const char *name;       /* "ward-gmd" */
	const char *summary;    /* one line */
	int nparams;
	brdf_param params[BRDF_MAX_PARAMS];
	int has_lobe;           /* 0 only for lambert */
	int has_fresnel;        /* lobe carries its own Fresnel term */
	int roughness;          /* index of the parameter that sets the width */
	int roughness_up;       /* +1: larger value = wider lobe; -1: narrower */
	double spec_default;    /* s of brdf_inst_init */
	int mirror_lobe;        /* lobe symmetric about the mirror direction
				   (phong); otherwise a half-vector lobe,
				   narrower by cos(theta) out of the plane */
	int anisotropic;        /* params[roughness] and the next one are the
				   widths along x and y; equal: isotropic */
	int power_tail;         /* the lobe falls off as a power of the
				   deviation (GGX: D ~ t^-4), not as a
				   Gaussian; the meter maps it in polar cells */
	/* Specular lobe f(p; l, v) in 1/sr, 0 below the horizon. */
	double (*lobe)(const double *p, vec3 l, vec3 v);
	/* Instead of lobe, for a model whose lobe is more than numbers (a
	 * function material read from a file): called with the instance's
	 * ctx.  May be NULL. */
	double (*lobe_ctx)(void *ctx, const double *p, vec3 l, vec3 v);
	/* 1 when the lobe need be neither unchanged under the mirrorings
	 * above nor reciprocal (a function of unknown symmetry): the meter
	 * integrates it whole, light from the source aperture. */
	int asymmetric;
	/* 1 + the index of the parameter that carries the colour's luminance
	 * (sRGB weights) in a lobe that is the whole BRDF -- the renderers'
	 * layered models, whose diffuse part depends on the angles, read by
	 * the luminance the meter reads; 0 for the others.  brdf_inst_finish
	 * sets it from the colour unless it was given, and the specularity
	 * of such a model is 1 (no diffuse part besides the lobe) and it is
	 * no metal. */
	int whole_param;
	/* Angular standard deviation (radians) of the reflected lobe about
	 * the mirror direction near normal incidence; tells the meter where
	 * to refine.  */
	double (*width)(const double *p);
	/* Importance sampling of the lobe: from v and two uniforms pick l
	 * (returns -1 when the sample falls below the horizon) and its pdf
	 * (per sr).  May be NULL. */
	int (*sample)(const double *p, vec3 v, double u1, double u2,
		vec3 *l, double *pdf);
	double (*pdf)(const double *p, vec3 l, vec3 v);
} brdf_model;

/* A model with its values: what a tool's options produce. */
typedef struct brdf_inst {
	const brdf_model *model;
	double colour[3];       /* C */
	double spec;            /* s in [0, 1] */
	int metal;              /* 1: highlight coloured by C */
	double p[BRDF_MAX_PARAMS];
	unsigned set;           /* bit i: p[i] was given explicitly */
	void *ctx;              /* what model->lobe_ctx evaluates, or NULL */
} brdf_inst;

int brdf_count(void);
const brdf_model *brdf_at(int i);
/* NULL when unknown. */
const brdf_model *brdf_find(const char *name);
/* Index of the parameter called name in m, or -1. */
int brdf_param_index(const brdf_model *m, const char *name);

/* Defaults: grey 0.5 colour, the model's spec_default, plastic. */
void brdf_inst_init(brdf_inst *b, const brdf_model *m);
/* Set parameter i (explicitly); range checked in brdf_inst_finish. */
void brdf_inst_set(brdf_inst *b, int i, double value);
/* Resolve same_as defaults and check every range; names the culprit. */
int brdf_inst_finish(brdf_inst *b, err_rec *e);

/* 1 when the lobe is symmetric under rotations about the normal. */
int brdf_isotropic(const brdf_inst *b);

/* The lobe f(p; l, v) of b's model (through lobe_ctx when it has one). */
double brdf_lobe(const brdf_inst *b, vec3 l, vec3 v);
/* Specular lobe f times s (no colour): the part the meter scales by
 * Fresnel when the model has none. */
double brdf_spec(const brdf_inst *b, vec3 l, vec3 v);
/* Full RGB BRDF (1/sr). */
void brdf_eval_rgb(const brdf_inst *b, vec3 l, vec3 v, double rgb[3]);

/* Luminance weights: sRGB/Rec.709 primaries, or Radiance's defaults. */
enum brdf_weighting { BRDF_WEIGHT_SRGB = 0, BRDF_WEIGHT_RADIANCE = 1 };
void brdf_weights(int weighting, double w[3]);

#endif
