/*
 * cub.h -- globally adaptive cubature over rectangles (Cubpack style).
 *
 * The basic rule is the degree-13, 37-point fully symmetric rule of
 * Rabinowitz & Richter with 7 null rules for the error estimate (Berntsen
 * & Espelid; Cools).  Regions live in a flat array heap ordered by error;
 * the worst is split into 4 (into 2 along one axis when the fourth
 * differences show clear anisotropy, never beyond an aspect ratio cap).
 *
 * Everything the integrator needs is passed in: the integrand's context
 * pointer, a caller-owned workspace (reused across calls, so nested
 * integrals do not allocate per region), the tolerances and the budget.
 * No global state.
 */
#ifndef GONIO_CUB_H
#define GONIO_CUB_H

#include <stddef.h>

#include "base/err.h"

#define CUB_MAX_FDIM 8          /* components of a vector-valued integrand */

/*
 * Integrand at point x[0..1].  Writes fdim values to fval.  It may also
 * write an absolute error estimate of its own to ferr[k] (ferr arrives
 * zeroed): a nested integral reports its inner error there and the
 * driver folds it into the region's error, so the outer estimate covers
 * the inner one.  A non-zero return aborts the integration with that
 * value returned from cub_integrate.
 */
typedef int (*cub_integrand)(const double *x, void *ctx, unsigned fdim,
	double *fval, double *ferr);

typedef struct cub_rect {
	double lo[2], hi[2];
} cub_rect;

enum cub_status {
	CUB_CONVERGED = 0,      /* error <= max(abs_tol, rel_tol |I|) per component */
	CUB_BUDGET = 1          /* stopped because max_evals would be exceeded
	                         * (or the worst region is too small to halve) */
};

typedef struct cub_opts {
	unsigned fdim;          /* 1..CUB_MAX_FDIM */
	double abs_tol;         /* >= 0 */
	double rel_tol;         /* >= 0; both 0 means "run to the budget" */
	long max_evals;         /* evaluation budget, > 0 */
	/* Initial partition of the domain (NULL: the domain itself).  The
	 * rectangles must tile the domain; they are not checked for that. */
	const cub_rect *initial;
	size_t n_initial;
} cub_opts;

typedef struct cub_result {
	double val[CUB_MAX_FDIM];
	double err[CUB_MAX_FDIM];   /* estimated absolute error */
	long evals;                 /* integrand evaluations used */
	size_t regions;             /* regions in the final partition */
	int status;                 /* enum cub_status */
} cub_result;

/* Workspace: opaque contents, owned by the caller. */
typedef struct cub_work {
	void *regions;
	size_t cap;                 /* regions the buffer holds */
	size_t region_size;         /* bytes per region record */
} cub_work;

void cub_work_init(cub_work *w);
void cub_work_free(cub_work *w);

/*
 * Integrate f over the domain.  Returns ERR_OK (look at res->status for
 * converged versus budget spent), ERR_INPUT for bad options or a
 * non-finite integrand, ERR_NOMEM, or the integrand's non-zero return.
 * res is filled in every case where at least the initial regions were
 * evaluated (zeroed otherwise).  domain may be NULL when opt->initial is
 * given.  The worst region (largest error relative to its component's
 * tolerance, as estimated from the initial regions) is split until every
 * component converges; a split is never started that the budget cannot
 * pay for, so res->evals <= max_evals.
 */
int cub_integrate(cub_integrand f, void *ctx, const cub_rect *domain,
	const cub_opts *opt, cub_work *w, cub_result *res, err_rec *e);

/*
 * Region i (< res.regions) of the partition the last cub_integrate with
 * workspace w ended with: its rectangle and its first fdim values and
 * error estimates (val, err may be NULL).
 */
void cub_work_region(const cub_work *w, size_t i, cub_rect *r, double *val,
	double *err);

/*
 * Build the tensor grid of rectangles from sorted breakpoints
 * x[0..nx-1], y[0..ny-1] (nx, ny >= 2; equal neighbours are dropped).
 * Writes at most cap rectangles, x fastest; returns the number written,
 * or -1 when cap is too small or the breakpoints are unsorted or not
 * finite.
 */
long cub_grid(const double *x, size_t nx, const double *y, size_t ny,
	cub_rect *out, size_t cap);

#endif
