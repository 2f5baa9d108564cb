/*
 * fit.h -- from appearance readings to model parameters, and the plan of
 * a fit: what it solves, matches and reports.
 *
 * A fit solves one or two free quantities of a material -- its
 * specularity or any model parameter, usually the roughness -- so that
 * its readings on one or two instruments meet targets, everything else
 * fixed.  Free quantity i is solved for target i.
 *
 * One free quantity x: the reading R(x) is first sampled at scan points
 * spread over x's search range in its natural scale (log for parameters
 * with brdf_param.log_scale).  The target must be crossed on exactly one
 * stretch where the samples are monotone beyond their error estimates.
 * The scan reads from the wide-lobe end, where readings are cheap, toward
 * the narrow one: each point first coarsely (to 5 % of the target), again
 * at the scan tolerance where that does not tell the side of the target.
 * Once a lobe is finer than the instrument's geometry (the margin
 * between the source's image and the receptor's edges, the gap to the
 * side receptors), the narrow end is read too: where the two lie on one
 * side of the target, far from it, the lobes between are not read -- a
 * lobe that fine only gathers or sheds its faint tails as it narrows, so
 * their readings lie between.  Brent's method (base/root.h) then closes in on the
 * crossing with loose readings, and a final reading there is accepted or
 * closed in on once more at the final tolerance; every reading is checked
 * against the monotone trend of the others.  The specularity s needs no
 * search where the reading is gloss or haze: those are affine in s,
 * R(s) = D + s (L - D) with D the reading of the diffuse part alone and
 * L that of the lobe alone, so s = (t - D) / (L - D) from two readings.
 * Two free quantities: the same search over x2 for target 2, where every
 * evaluation first solves x1 for target 1 (nested one-dimensional fits).
 * Where target 1 cannot be met, x2 is outside the feasible range; its
 * edges are located by bisection when the target lies beyond the scan
 * points.  fit_opts.exhaustive reads every scan point at the scan
 * tolerance, searches s like any quantity and takes every Brent reading
 * at the final tolerance: the reference the default is tested against.
 *
 * Tolerances: the final readings are integrated to tol / 10 and accepted
 * when within tol / 2 of the target.  How well a reading good to tol
 * resolves the parameters is reported as their uncertainty, from the
 * slopes of the readings at the solution.
 *
 * Refusals are ERR_INPUT with a message that names the reachable range:
 * a target out of reach ("20 deg specular gloss 95 needs specularity >=
 * 0.047 for ward-gmd ..."), a target reached on two monotone stretches
 * (ambiguous: narrow the search range), a target on a stretch where the
 * reading does not change beyond its error (flat), a solution the reading
 * does not determine (a reading good to tol leaves the quantity uncertain
 * by more than a factor e, or a fifth of a linear range), a reading found
 * not monotone near the root, or a target that is not a finite number.  A
 * reading that spends its budget is ERR_LIMIT.
 *
 * The Radiance material of a fitted instance: radout/radw.h
 * (radw_brdf_material).
 */
#ifndef GONIO_FIT_H
#define GONIO_FIT_H

#include <stdio.h>

#include "base/err.h"
#include "meter/meter.h"
#include "models/brdf.h"

#define FIT_MAX_FREE 2
#define FIT_SPEC (-1)           /* the free quantity is the specularity */

typedef struct fit_target {
	const meter_instrument *ins;
	double value;           /* in the reading's units (GU, haze, DOI) */
} fit_target;

typedef struct fit_opts {
	meter_opts meter;       /* weighting, Fresnel scaling and budget;
	                           the fit sets the tolerances */
	double tol;             /* accepted |reading - target| (0.01) */
	double scan_tol;        /* meter tolerance while scanning (0.05) */
	double per_decade;      /* scan points per decade, log scale (4) */
	int linear_points;      /* scan points of a linear parameter (5, >= 2);
	                           the specularity, affine in most readings,
	                           takes 3 */
	double lo[FIT_MAX_FREE], hi[FIT_MAX_FREE];  /* search ranges; NaN:
	                           fit_default_range */
	int max_iter;           /* Brent iterations per solve (60) */
	int exhaustive;         /* 1: every scan point read at scan_tol, the
	                           specularity searched like any quantity, all
	                           Brent readings final: the reference the
	                           cheaper default is tested against (0) */
} fit_opts;

typedef struct fit_result {
	brdf_inst material;     /* the solved material */
	int nfree;
	int which[FIT_MAX_FREE];
	double value[FIT_MAX_FREE];
	double uncert[FIT_MAX_FREE];    /* change that moves a reading by tol */
	meter_reading reading[FIT_MAX_FREE];    /* at the solution */
	long evals;             /* model evaluations, all readings */
	long readings;          /* meter readings taken */
} fit_result;

void fit_opts_init(fit_opts *o);

/* "spec" or the parameter's name. */
const char *fit_quantity_name(const brdf_model *m, int which);

/* "spec", "rough" (the model's roughness parameter) or a parameter name
 * into *which (FIT_SPEC or a parameter index). */
int fit_quantity_find(const brdf_model *m, const char *name, int *which,
	err_rec *e);

/*
 * Default search range of a free quantity: [0, 1] for the specularity;
 * for a log-scale parameter the values whose lobe width (brdf_model.width)
 * lies between 3e-5 rad (every reading at its smooth limit) and 1.5 rad,
 * within the parameter's range; otherwise the parameter's range.  b
 * supplies the other parameters.
 */
int fit_default_range(const brdf_inst *b, int which, double *lo, double *hi,
	err_rec *e);

/* Set a free quantity and check the material (brdf_inst_finish). */
int fit_set(brdf_inst *b, int which, double value, err_rec *e);
double fit_get(const brdf_inst *b, int which);

/*
 * Solve quantities which[0..n-1] of start (n = 1 or 2) for targets
 * t[0..n-1].  res is filled on success.
 */
int fit_solve(const brdf_inst *start, const fit_target *t, int n,
	const int *which, const fit_opts *o, fit_result *res, err_rec *e);

/*
 * Targets for a cross-model equivalence: the readings of ref on
 * ins[0..n-1] at the final tolerance of o.  r (may be NULL) receives the
 * readings with their errors.
 */
int fit_targets_like(const brdf_inst *ref, const meter_instrument *const *ins,
	int n, const fit_opts *o, fit_target *t, meter_reading *r, err_rec *e);

/* ---- fit plans -------------------------------------------------------- */

/* What a fit solves and, for a cross-model equivalence, matches. */
typedef struct fit_plan {
	int nfree;
	int which[FIT_MAX_FREE];        /* as fit_quantity_find */
	const meter_instrument *match[FIT_MAX_FREE];    /* like: whose
	                                   readings of the reference are the
	                                   targets */
	int nmatch;
} fit_plan;

/*
 * The free quantities: those of fit_list (comma-separated names, as
 * fit_quantity_find) or else one per target -- the roughness for one (and
 * for like, targets from a reference's readings), the specularity and the
 * roughness for two.  With like, the instruments match[0..nmatch-1], or
 * by default d523-60 for one quantity and d523-20, d523-60 for two.  The
 * quantities must be as many as the targets (like: the instruments);
 * ERR_INPUT names what disagrees, and refuses targets with like and
 * match instruments without it.
 */
int fit_plan_make(const brdf_model *m, const char *fit_list, int ntargets,
	int like, const meter_instrument *const *match, int nmatch,
	fit_plan *p, err_rec *e);

/* Search the plan's quantity name in [lo, hi] (glossfit -range). */
int fit_plan_range(const fit_plan *p, const brdf_model *m, const char *name,
	double lo, double hi, fit_opts *o, err_rec *e);

/* The instruments reported when there are no targets and none are named:
 * d523-20, d523-60, d523-85 (at most max); returns how many. */
int fit_report_default(const meter_instrument **ins, int max);

/* The meter options of readings reported beside a fit: o's weighting,
 * Fresnel scaling and budget, integrated to 1e-9 relative and tol / 10
 * absolute, finer than the fit accepts. */
void fit_report_opts(const fit_opts *o, meter_opts *mo);

/* Readings of b on ins[0..n-1] at the report tolerances into r, their
 * model evaluations added to *evals; ERR_LIMIT when one does not
 * converge within the budget. */
int fit_report(const brdf_inst *b, const meter_instrument *const *ins, int n,
	const fit_opts *o, meter_reading *r, long *evals, err_rec *e);

/*
 * The regions of b's reading on ins at the report tolerances, as text:
 * fit_write_regions the outer integral's regions (the lobe's share of the
 * flux), fit_write_inner_regions those of the inner integral at the outer
 * point at_deg (degrees in the aperture); bounds in degrees, a header of
 * comment lines.  ERR_SYSTEM when fp refuses a write.
 */
int fit_write_regions(FILE *fp, const brdf_inst *b,
	const meter_instrument *ins, const fit_opts *o, err_rec *e);
int fit_write_inner_regions(FILE *fp, const brdf_inst *b,
	const meter_instrument *ins, const fit_opts *o, const double at_deg[2],
	err_rec *e);

/* ---- what a fit reports ----------------------------------------------- */

#define FIT_MAX_REPORT 16

/* A fitted (or given) material with the readings reported beside it:
 * the targets' first, then the other instruments'. */
typedef struct fit_summary {
	brdf_inst material;
	fit_result fit;         /* fit.nfree 0: nothing was solved */
	const meter_instrument *ins[FIT_MAX_REPORT];
	double target[FIT_MAX_REPORT];  /* NaN where not a target */
	meter_reading r[FIT_MAX_REPORT];
	int n;
	long evals, readings;   /* the fit's and the report's */
} fit_summary;

/*
 * The summary of b as fitted by fr (NULL: nothing was solved, b is as
 * given) for targets t[0..nt-1]: the targets' readings from fr, then the
 * readings of extra[0..nextra-1] at the report tolerances -- or, when
 * extra is NULL and there are no targets, of fit_report_default's.
 */
int fit_summary_make(fit_summary *s, const brdf_inst *b,
	const fit_result *fr, const fit_target *t, int nt,
	const meter_instrument *const *extra, int nextra, const fit_opts *o,
	err_rec *e);

/* The summary as a header line and a row of tab-separated values: the
 * model, each quantity with its uncertainty ("-" when not solved), each
 * reading with its error, the model evaluations. */
int fit_summary_tsv(FILE *fp, const fit_summary *s, err_rec *e);

/* The same laid out for reading, with the targets and the tolerance. */
int fit_summary_text(FILE *fp, const fit_summary *s, const fit_opts *o,
	err_rec *e);

/* Reading k as a line of text ("20 deg specular gloss 80.0015 (target
 * 80)"), for the comments of a material file. */
void fit_summary_line(const fit_summary *s, int k, const fit_opts *o,
	char *buf, size_t cap);

/* ---- a whole fit, as glossfit runs it ---------------------------------- */

/* What to fit, match, search and report. */
typedef struct fit_request {
	const char *fit_list;   /* as fit_plan_make; NULL: the default */
	fit_target t[FIT_MAX_FREE];     /* targets, without like */
	int nt;
	const brdf_inst *like;  /* a reference whose readings are the
	                           targets, or NULL */
	const meter_instrument *match[FIT_MAX_FREE];    /* like: whose */
	int nmatch;
	const char *range_q[FIT_MAX_FREE];      /* as fit_plan_range */
	double range[FIT_MAX_FREE][2];
	int nrange;
	const meter_instrument *const *report;  /* also read, or NULL */
	int nreport;
} fit_request;

/* Add a target to rq: instrument id (in any case) reading value (text);
 * what names the option in messages.  ERR_INPUT for an unknown
 * instrument, a value that is not a number, or a target too many. */
int fit_request_target(fit_request *rq, const char *what, const char *id,
	const char *value, err_rec *e);

/* Add a search range to rq: quantity q (as fit_plan_range) from lo to hi
 * (text). */
int fit_request_range(fit_request *rq, const char *what, const char *q,
	const char *lo, const char *hi, err_rec *e);

/*
 * The plan of rq for start (fit_plan_make), the targets (like: the
 * reference's readings, fit_targets_like), the ranges, the solve when
 * there is anything to solve, and the summary of the result
 * (fit_summary_make).  o's ranges are set from rq.
 */
int fit_run(const brdf_inst *start, const fit_request *rq, fit_opts *o,
	fit_summary *sum, err_rec *e);

#endif
