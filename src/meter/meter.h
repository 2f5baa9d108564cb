/*
 * meter.h -- the virtual glossmeter and hazemeter.
 *
 * Conventions (see glossmeter(1)): normal +z, plane of incidence xz, the
 * source centred at (-sin t, 0, cos t), the specular receptor at
 * (sin t, 0, cos t).  Apertures are gnomonic rectangles: tangent-plane
 * coordinates |x| <= tan(a_par/2), |y| <= tan(a_perp/2).  A receptor at
 * aspecular offset g (positive toward the source) is centred at polar
 * angle t - g on the specular side.
 *
 * Flux through a receptor per unit source radiance:
 *     Phi(rho) = int_S int_R rho(s, r) (s.n) (r.n) dw_r dw_s
 * The black-glass standard (index std_ior, an exact Fresnel mirror) is
 * integrated through the same apertures.  Gloss = 100 Phi / Phi_std.
 *
 * A tilted sample (geom.tilt) is measured as an instrument measures a
 * sample that does not lie flat: source and receptors stay where the
 * instrument holds them, the sample's normal turns by the tilt in the
 * plane of incidence, and the standard was measured level (calibration).
 * Gloss and haze are then the fluxes through the fixed receptors in
 * percent of the level standard's, and DOI compares the sample's own
 * fluxes through the fixed specular and side receptors; a tilt of a few
 * tenths of a degree moves a sharp image off the narrow DOI receptor,
 * and the DOI of an image that misses it altogether is undefined.
 */
#ifndef GONIO_METER_H
#define GONIO_METER_H

#include <stddef.h>

#include "base/err.h"
#include "cubature/cub.h"
#include "models/brdf.h"

typedef struct meter_geom {
	double theta;           /* specular angle, degrees, (0, 90) */
	double src[2];          /* source a_par, a_perp, full widths, degrees */
	double rec[2];          /* receptor a_par, a_perp */
	double std_ior;         /* index of the standard, 1.567 */
	double rotation;        /* sample rotation about its normal, degrees */
	double tilt;            /* sample tilt in the plane of incidence, degrees */
} meter_geom;

enum meter_kind {
	METER_GLOSS,            /* 100 Phi(spec) / Phi_std */
	METER_HAZE,             /* 100 mean Phi(+-offset) / Phi_std(spec) */
	METER_DOI,              /* 100 (R_s - mean R_+-offset) / R_s */
	METER_HAZE_INDEX        /* G60 - G20 (ASTM D4039) */
};

typedef struct meter_instrument {
	const char *id;         /* "d523-60" */
	const char *standard;   /* "ASTM D523 / ISO 2813" */
	const char *title;      /* "60 deg specular gloss" */
	const char *column;     /* short output column name, "G60" */
	int kind;               /* enum meter_kind */
	meter_geom geom;
	double offset;          /* |g| of the side receptors, degrees */
} meter_instrument;

int meter_instrument_count(void);
const meter_instrument *meter_instrument_at(int i);
/* The instrument of this id, in any case (D523-20 is d523-20), or NULL. */
const meter_instrument *meter_instrument_find(const char *id);

/*
 * The "custom" instrument, for geometries of one's own: the D523 60 deg
 * geometry, a gloss reading or, when offset != 0, a haze reading with
 * side receptors at +-|offset| degrees.  Reshape its geom as needed and
 * check it with meter_geom_check.
 */
meter_instrument meter_instrument_custom(double offset);

/* Check a geometry (angles, apertures inside the hemisphere). */
int meter_geom_check(const meter_geom *g, double offset, err_rec *e);

typedef struct meter_opts {
	double rel_tol;         /* relative tolerance of each reading */
	double abs_tol;         /* absolute tolerance of each reading, GU */
	long max_evals;         /* budget per reading; 0: meter_budget's
				   default, scaled to rel_tol */
	int fresnel_scale;      /* scale lobes without Fresnel by F(std, t) */
	int weighting;          /* enum brdf_weighting */
	int sides;              /* haze/DOI: also report each side */
	int haze_sum;           /* haze: the sum of the two sides, not their
				   mean (instruments that add both receptors,
				   and Westlund & Meyer's Figure 8 values) */
} meter_opts;

/* Defaults: rel_tol 1e-5, abs_tol 1e-3 GU, the default budget. */
void meter_opts_init(meter_opts *o);

/* Evaluations per reading of the default budget at rel_tol 1e-5: twice
 * the costliest converging reading measured there (GGX, alpha 1e-5,
 * E430), 0.2 to 1 s; it grows as rel_tol^(-1/3) below that. */
#define METER_BUDGET_DEFAULT 2000000L

/* The budget a reading with options o gets: o->max_evals, or when that
 * is 0 the default for o->rel_tol. */
long meter_budget(const meter_opts *o);

/* What became of a reading. */
enum meter_status {
	METER_CONVERGED = CUB_CONVERGED,  /* within its tolerances */
	METER_BUDGET = CUB_BUDGET,        /* the evaluation budget ran out */
	METER_UNDEFINED = 2               /* the reading has no meaning here:
	                                   * see meter_reading.note */
};

/*
 * A reading.  Only a METER_CONVERGED reading is one: its value, error and
 * sides are finite.  Otherwise note says what happened, and value, err
 * and side may be NaN (an unfinished or undefined number) or a partial
 * estimate.  A reading is METER_UNDEFINED when a number it divides by is
 * too small to mean anything -- the specular flux of a DOI reading below
 * METER_MIN_REFERENCE of the standard's -- or when its value or error is
 * not finite.
 */
typedef struct meter_reading {
	double value;           /* GU (or haze units) */
	double err;             /* estimated absolute error of value */
	double side[2];         /* haze/DOI: [0] +offset (toward source), [1] -offset */
	long evals;             /* integrand evaluations, all fluxes included */
	int status;             /* enum meter_status */
	char note[160];         /* why, when status is not METER_CONVERGED */
} meter_reading;

/* Smallest specular flux, relative to the standard's, a DOI reading
 * divides by (a receptor reading 1e-4 GU sees no image to judge). */
#define METER_MIN_REFERENCE 1e-6

/* Reusable workspaces for the nested integration. */
typedef struct meter_work {
	cub_work outer, inner;
} meter_work;

void meter_work_init(meter_work *w);
void meter_work_free(meter_work *w);

/*
 * Reading of instrument ins on material b.  geom overrides the
 * instrument's geometry when not NULL (custom geometry).
 */
int meter_read(const meter_instrument *ins, const meter_geom *geom,
	const brdf_inst *b, const meter_opts *o, meter_work *w,
	meter_reading *out, err_rec *e);

/*
 * Building blocks, exposed for tests and tools.  Flux of material b into
 * the receptor at aspecular offset g, and the flux of a smooth dielectric
 * mirror of index n into the same receptor.
 */
int meter_flux(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, meter_work *w, double *flux, double *err,
	long *evals, int *status, err_rec *e);
int meter_mirror_flux(const meter_geom *geom, double g, double n,
	const meter_opts *o, meter_work *w, double *flux, double *err,
	long *evals, err_rec *e);

/* ---- diagnostics: where the integrator worked (meter_diag.c) ------- */

/* One region of an integral's final partition. */
typedef struct meter_region {
	double lo[2], hi[2];    /* tangent-plane rectangle (x par, y perp) */
	double val, err;        /* its share of the integral and its error */
} meter_region;

/*
 * The sample flux into the receptor at offset g with a reading's
 * tolerances (o->rel_tol, and o->abs_tol GU of the standard's flux), and
 * the regions the adaptive cubature ended with over the aperture it
 * integrated outside (*outer_is_source: the source, else the receptor),
 * in that aperture's tangent-plane coordinates.  *out is allocated (free
 * it); their values add up to the lobe's share of *flux (the diffuse
 * part is integrated apart, without regions).  For pictures and tests.
 */
int meter_flux_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, meter_work *w, meter_region **out, size_t *n,
	int *outer_is_source, double *flux, err_rec *e);

/* What meter_inner_regions reports besides the regions. */
typedef struct meter_inner {
	int inner_is_receptor;  /* else the source: the meter swapped them */
	double point[2];        /* the outer point, outer tangent plane */
	double mirror[2];       /* its mirror image in the inner tangent plane
	                         * (NaN when behind it) */
	double width[2];        /* the lobe's deviations there, x and y, that
	                         * scale the inner maps */
	double val, err;        /* the inner integral and its error estimate */
	long evals;
	int status;             /* enum cub_status */
} meter_inner;

/*
 * One inner integral of the flux into the receptor at offset g, as the
 * reading runs it (its tolerances, maps and cells): for the outer
 * aperture's tangent-plane point (NULL: its centre), the lobe's cosine-
 * weighted BRDF integrated over the inner aperture -- the share of light
 * from that direction the lobe reflects into it (without the diffuse
 * part).  *out gets the final partition in the inner aperture's
 * tangent-plane coordinates with each region's share of info->val
 * (allocated: free it).  The outer point must lie in the outer aperture
 * and above the horizon.  Refused for a lobe with power-law tails
 * (brdf_model.power_tail), whose inner integrals run in polar cells.
 * For pictures and tests.
 */
int meter_inner_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, const double *point, meter_work *w,
	meter_region **out, size_t *n, meter_inner *info, err_rec *e);

#endif
