/*
 * cub.c -- globally adaptive cubature over rectangles with the degree-13
 * rule and Cubpack's null-rule error estimator.
 */
#include "cubature/cub.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cubature/cub_int.h"

const int cub_null_degree[CUB_NNULL] = { 7, 7, 5, 5, 3, 3, 1 };

/*
 * Cubpack's estimator.  E7..E1 are the null-rule pairs of degree 7, 5, 3
 * and 1 (the last reuses N6, as Cubpack does).  Their ratios say whether
 * the null-rule sums decay with degree, i.e. whether the expansion
 * converges: r >= 1 means no decay seen, so the degree-7 pair is taken
 * with a safety factor; fast decay (small r) allows a much smaller
 * estimate.  Below the rounding noise of the rule sum nothing is resolved.
 */
static double
ratio(double a, double b)
{
	if (b > 0)
		return a / b;
	return a > 0 ? HUGE_VAL : 1.0;
}

double
cub_null_error(double q, const double *n)
{
	double e7 = sqrt(n[0] * n[0] + n[1] * n[1]);
	double e5 = sqrt(n[2] * n[2] + n[3] * n[3]);
	double e3 = sqrt(n[4] * n[4] + n[5] * n[5]);
	double e1 = sqrt(n[6] * n[6] + n[5] * n[5]);
	double noise = 50 * DBL_EPSILON * fabs(q);
	double r, err;

	if (e7 <= noise)
		return noise;
	r = fmax(ratio(e7, e5), fmax(ratio(e5, e3), ratio(e3, e1)));
	if (r >= 1)
		err = 8 * e7;
	else if (r >= 0.4)
		err = 8 * r * e7;
	else
		err = 50 * r * r * r * e7;
	return fmax(noise, err);
}

/*
 * One pass over the 37 points: per-orbit sums serve the rule and all null
 * rules; the axis points, kept separately, give the fourth differences.
 * Inlined so that the scalar case (the common one) runs with fdim a
 * constant: fixed loops, no memset calls per point.
 */
static inline __attribute__((always_inline)) int
rule_core(cub_integrand f, void *ctx, const unsigned fdim, const cub_rect *r,
	cub_est *out)
{
	const cub_rule13 *R = &cub_rule;
	double cx = 0.5 * (r->lo[0] + r->hi[0]), hx = 0.5 * (r->hi[0] - r->lo[0]);
	double cy = 0.5 * (r->lo[1] + r->hi[1]), hy = 0.5 * (r->hi[1] - r->lo[1]);
	double sum[CUB_NORBITS][CUB_MAX_FDIM];
	double esum[CUB_NORBITS][CUB_MAX_FDIM];   /* |ferr| per orbit */
	double axis[9][CUB_MAX_FDIM];     /* centre and the axis orbits */
	double area4 = hx * hy;           /* area / reference area 4 */
	double c = (R->gen[2][0] / R->gen[1][0]) * (R->gen[2][0] / R->gen[1][0]);
	unsigned i, k, o, first = 0;

	for (o = 0; o < CUB_NORBITS; o++) {
		unsigned last = first + R->orbit_size[o];

		for (k = 0; k < fdim; k++)
			sum[o][k] = esum[o][k] = 0;
		for (i = first; i < last; i++) {
			double x[2], fv[CUB_MAX_FDIM], fe[CUB_MAX_FDIM] = { 0 };
			int rc;

			x[0] = cx + hx * R->pt[i][0];
			x[1] = cy + hy * R->pt[i][1];
			rc = f(x, ctx, fdim, fv, fe);
			if (rc != 0)
				return rc;
			for (k = 0; k < fdim; k++) {
				sum[o][k] += fv[k];
				esum[o][k] += fabs(fe[k]);
			}
			if (i < 9)
				for (k = 0; k < fdim; k++)
					axis[i][k] = fv[k];
		}
		first = last;
	}
	for (k = 0; k < fdim; k++) {
		double q = 0, ferr = 0, n[CUB_NNULL];
		double f0 = axis[0][k], dx, dy, mx, my;
		unsigned j;

		for (o = 0; o < CUB_NORBITS; o++) {
			q += R->weight[o] * sum[o][k];
			ferr += R->weight[o] * esum[o][k];
		}
		for (j = 0; j < CUB_NNULL; j++) {
			double s = 0;

			for (o = 0; o < CUB_NORBITS; o++)
				s += R->null[j][o] * sum[o][k];
			n[j] = s;
		}
		out->val[k] = area4 * q;
		out->rule_err[k] = area4 * cub_null_error(q, n);
		out->err[k] = out->rule_err[k] + area4 * ferr;
		/* Second differences at the outer and inner axis points; the
		 * combination cancels the second derivative, leaving the fourth. */
		dx = fabs((axis[5][k] + axis[6][k] - 2 * f0) -
			c * (axis[1][k] + axis[2][k] - 2 * f0));
		dy = fabs((axis[7][k] + axis[8][k] - 2 * f0) -
			c * (axis[3][k] + axis[4][k] - 2 * f0));
		/* Rounding level of the differences: below it neither says
		 * anything about the direction. */
		mx = fabs(axis[5][k]) + fabs(axis[6][k]) + 2 * fabs(f0) +
			c * (fabs(axis[1][k]) + fabs(axis[2][k]) + 2 * fabs(f0));
		my = fabs(axis[7][k]) + fabs(axis[8][k]) + 2 * fabs(f0) +
			c * (fabs(axis[3][k]) + fabs(axis[4][k]) + 2 * fabs(f0));
		if (dx <= 100 * DBL_EPSILON * mx && dy <= 100 * DBL_EPSILON * my)
			dx = dy = 0;
		out->d4[k][0] = dx;
		out->d4[k][1] = dy;
	}
	return 0;
}

int
cub_rule_apply(cub_integrand f, void *ctx, unsigned fdim, const cub_rect *r,
	cub_est *out)
{
	if (fdim == 1)
		return rule_core(f, ctx, 1, r, out);
	return rule_core(f, ctx, fdim, r, out);
}

/* ---- region records and the heap -------------------------------------- */

/*
 * A region record is a run of doubles: key, the aspect (width over height)
 * of the caller's cell it descends from, rectangle, then val[fdim],
 * err[fdim], d4[fdim][2], rule_err[fdim].  Records live by value in a
 * max-heap on key.
 */
enum { R_KEY, R_SHAPE, R_X0, R_X1, R_Y0, R_Y1, R_VAL };
#define R_PER_FDIM 5
#define REC_MAX (R_VAL + R_PER_FDIM * CUB_MAX_FDIM)

typedef struct run {
	cub_integrand f;
	void *ctx;
	unsigned fdim;
	size_t stride;                  /* doubles per record */
	double *heap;
	size_t n;                       /* records in the heap */
	double wt[CUB_MAX_FDIM];        /* heap key weights per component */
	long evals;
} run;

static double *
rec(const run *u, size_t i)
{
	return u->heap + i * u->stride;
}

static void
sift_down(run *u, size_t i, const double *item)
{
	size_t n = u->n, s = u->stride;

	for (;;) {
		size_t c = 2 * i + 1;

		if (c >= n)
			break;
		if (c + 1 < n && rec(u, c + 1)[R_KEY] > rec(u, c)[R_KEY])
			c++;
		if (rec(u, c)[R_KEY] <= item[R_KEY])
			break;
		memcpy(rec(u, i), rec(u, c), s * sizeof(double));
		i = c;
	}
	memcpy(rec(u, i), item, s * sizeof(double));
}

static void
push(run *u, const double *item)
{
	size_t i = u->n++, s = u->stride;

	while (i > 0) {
		size_t p = (i - 1) / 2;

		if (rec(u, p)[R_KEY] >= item[R_KEY])
			break;
		memcpy(rec(u, i), rec(u, p), s * sizeof(double));
		i = p;
	}
	memcpy(rec(u, i), item, s * sizeof(double));
}

/*
 * The key is the rule's error, not the whole estimate: the integrand's
 * own error (a nested integral's, folded in) is the same however the
 * region is split, so a region it dominates gains nothing from a split.
 */
static double
region_key(const run *u, const double *r)
{
	double key = 0;
	unsigned k;

	for (k = 0; k < u->fdim; k++)
		key = fmax(key, r[R_VAL + 4 * u->fdim + k] * u->wt[k]);
	return key;
}

/* Evaluate the rectangle into record r (key from the current weights);
 * shape is the aspect of the caller's cell it descends from. */
static int
eval_region(run *u, double x0, double x1, double y0, double y1, double shape,
	double *r)
{
	cub_rect box = { { x0, y0 }, { x1, y1 } };
	cub_est est;
	unsigned k, fd = u->fdim;
	int rc = cub_rule_apply(u->f, u->ctx, fd, &box, &est);

	u->evals += CUB_NPTS;
	if (rc != 0)
		return rc;
	r[R_SHAPE] = shape;
	r[R_X0] = x0; r[R_X1] = x1; r[R_Y0] = y0; r[R_Y1] = y1;
	for (k = 0; k < fd; k++) {
		r[R_VAL + k] = est.val[k];
		r[R_VAL + fd + k] = est.err[k];
		r[R_VAL + 2 * fd + 2 * k] = est.d4[k][0];
		r[R_VAL + 2 * fd + 2 * k + 1] = est.d4[k][1];
		r[R_VAL + 4 * fd + k] = est.rule_err[k];
	}
	r[R_KEY] = region_key(u, r);
	return 0;
}

static int
grow(cub_work *w, size_t stride, size_t need, err_rec *e)
{
	size_t bytes = stride * sizeof(double), cap;
	void *p;

	if (w->region_size != bytes) {
		/* Another fdim last time: the same buffer, counted anew. */
		w->cap = w->regions ? w->cap * w->region_size / bytes : 0;
		w->region_size = bytes;
	}
	if (need <= w->cap)
		return ERR_OK;
	cap = w->cap < 64 ? 64 : w->cap;
	while (cap < need)
		cap *= 2;
	if (cap > (size_t)-1 / bytes)
		return err_set(e, ERR_NOMEM, "cubature workspace of %zu regions is too large",
			cap);
	p = realloc(w->regions, cap * bytes);
	if (p == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for %zu cubature regions", cap);
	w->regions = p;
	w->cap = cap;
	return ERR_OK;
}

/*
 * How to split the worst region: 0 or 1 halves that axis, 2 quarters it.
 * Halving follows the fourth differences of the component that dominates
 * the key, but never makes children more than CUB_MAX_ASPECT times
 * flatter than a square or than the caller's cell they descend from,
 * whichever is flatter: the caller's coordinates and cells say what
 * shape is natural (a strip-shaped aperture whose integrand varies across
 * it is cut across, not along), while adaptive halving alone never makes
 * slivers.  A region beyond its cap is halved along its long side.
 */
static int
choose_split(const run *u, const double *r)
{
	unsigned k, kmax = 0, fd = u->fdim;
	double best = -1, dx, dy, wx, wy, lo, hi;
	int axis = -1;

	for (k = 0; k < fd; k++) {
		double v = r[R_VAL + 4 * fd + k] * u->wt[k];

		if (v > best) {
			best = v;
			kmax = k;
		}
	}
	dx = r[R_VAL + 2 * fd + 2 * kmax];
	dy = r[R_VAL + 2 * fd + 2 * kmax + 1];
	wx = r[R_X1] - r[R_X0];
	wy = r[R_Y1] - r[R_Y0];
	/* the allowed range of width / height */
	lo = fmin(1.0, r[R_SHAPE]) / CUB_MAX_ASPECT * (1 - 1e-12);
	hi = fmax(1.0, r[R_SHAPE]) * CUB_MAX_ASPECT * (1 + 1e-12);
	if (dx > 0 && dx >= CUB_ANISO_RATIO * dy)
		axis = 0;
	else if (dy > 0 && dy >= CUB_ANISO_RATIO * dx)
		axis = 1;
	if (axis >= 0) {
		double a = axis == 0 ? 0.5 * wx / wy : 2.0 * wx / wy;

		if (a >= lo && a <= hi)
			return axis;
	}
	if (wx > hi * wy)
		return 0;
	if (wx < lo * wy)
		return 1;
	return 2;
}

static void
sum_heap(const run *u, double *val, double *err)
{
	unsigned k, fd = u->fdim;
	size_t i;

	for (k = 0; k < fd; k++)
		val[k] = err[k] = 0;
	for (i = 0; i < u->n; i++) {
		const double *r = rec(u, i);

		for (k = 0; k < fd; k++) {
			val[k] += r[R_VAL + k];
			err[k] += r[R_VAL + fd + k];
		}
	}
}

static int
converged(const cub_opts *opt, const double *val, const double *err)
{
	unsigned k;

	if (opt->abs_tol == 0 && opt->rel_tol == 0)
		return 0;
	for (k = 0; k < opt->fdim; k++)
		if (!(err[k] <= fmax(opt->abs_tol, opt->rel_tol * fabs(val[k]))))
			return 0;
	return 1;
}

static void
fill_result(const run *u, int status, cub_result *res)
{
	sum_heap(u, res->val, res->err);
	res->evals = u->evals;
	res->regions = u->n;
	res->status = status;
}

static int
check_rect(const cub_rect *r, const char *what, size_t i, err_rec *e)
{
	int a;

	for (a = 0; a < 2; a++)
		if (!isfinite(r->lo[a]) || !isfinite(r->hi[a]) || !(r->lo[a] < r->hi[a]))
			return err_set(e, ERR_INPUT, "%s %zu is empty, inverted or not finite "
				"along %c: [%g, %g]", what, i, "xy"[a], r->lo[a], r->hi[a]);
	return ERR_OK;
}

static int
check_opts(cub_integrand f, const cub_rect *domain, const cub_opts *opt,
	const cub_work *w, const cub_result *res, err_rec *e)
{
	size_t i;
	int rc;

	if (f == NULL || opt == NULL || w == NULL || res == NULL)
		return err_set(e, ERR_INPUT, "cubature: missing integrand, options, "
			"workspace or result");
	if (opt->fdim < 1 || opt->fdim > CUB_MAX_FDIM)
		return err_set(e, ERR_INPUT, "cubature: integrand dimension %u is not "
			"in 1..%d", opt->fdim, CUB_MAX_FDIM);
	if (!(opt->abs_tol >= 0) || !(opt->rel_tol >= 0))
		return err_set(e, ERR_INPUT, "cubature: tolerances must be >= 0 "
			"(absolute %g, relative %g)", opt->abs_tol, opt->rel_tol);
	if (opt->initial == NULL) {
		if (domain == NULL)
			return err_set(e, ERR_INPUT, "cubature: no domain and no "
				"initial partition");
		if ((rc = check_rect(domain, "cubature: domain", 0, e)) != ERR_OK)
			return rc;
	} else {
		if (opt->n_initial == 0)
			return err_set(e, ERR_INPUT, "cubature: empty initial partition");
		for (i = 0; i < opt->n_initial; i++)
			if ((rc = check_rect(&opt->initial[i], "cubature: initial region",
			    i, e)) != ERR_OK)
				return rc;
	}
	{
		size_t n = opt->initial ? opt->n_initial : 1;

		if (opt->max_evals <= 0 || (unsigned long)opt->max_evals / CUB_NPTS < n)
			return err_set(e, ERR_INPUT, "cubature: evaluation budget %ld is "
				"below the %zu x %d evaluations of the initial regions",
				opt->max_evals, n, CUB_NPTS);
	}
	return ERR_OK;
}

/* Weights that make the heap key compare errors against each component's
 * own tolerance (scalar integrands need none). */
static void
key_weights(run *u, const cub_opts *opt, const double *val)
{
	unsigned k;

	for (k = 0; k < u->fdim; k++) {
		double tol = fmax(opt->abs_tol, opt->rel_tol * fabs(val[k]));

		if (u->fdim == 1)
			tol = 1;
		else if (!(tol > 0) || !isfinite(tol))
			tol = fabs(val[k]) > 0 && isfinite(val[k]) ? fabs(val[k]) : 1;
		u->wt[k] = 1 / tol;
	}
}

int
cub_integrate(cub_integrand f, void *ctx, const cub_rect *domain,
	const cub_opts *opt, cub_work *w, cub_result *res, err_rec *e)
{
	const cub_rect *init;
	size_t n_init, i, next_resum;
	double val[CUB_MAX_FDIM], err[CUB_MAX_FDIM];
	unsigned k, fd;
	int rc, status;
	run u;

	if (res != NULL)
		memset(res, 0, sizeof *res);
	if ((rc = check_opts(f, domain, opt, w, res, e)) != ERR_OK)
		return rc;
	init = opt->initial ? opt->initial : domain;
	n_init = opt->initial ? opt->n_initial : 1;
	fd = opt->fdim;
	memset(&u, 0, sizeof u);
	u.f = f;
	u.ctx = ctx;
	u.fdim = fd;
	u.stride = R_VAL + R_PER_FDIM * fd;
	for (k = 0; k < fd; k++)
		u.wt[k] = 1;
	if ((rc = grow(w, u.stride, n_init + 3, e)) != ERR_OK)
		return rc;
	u.heap = w->regions;

	for (i = 0; i < n_init; i++) {
		const cub_rect *b = &init[i];

		rc = eval_region(&u, b->lo[0], b->hi[0], b->lo[1], b->hi[1],
			(b->hi[0] - b->lo[0]) / (b->hi[1] - b->lo[1]), rec(&u, i));
		if (rc != 0)
			return rc;
	}
	u.n = n_init;
	sum_heap(&u, val, err);
	for (k = 0; k < fd; k++)
		if (!isfinite(val[k]) || !isfinite(err[k]))
			return err_set(e, ERR_INPUT, "cubature: integrand is not finite "
				"on the initial regions (component %u)", k);
	key_weights(&u, opt, val);
	for (i = 0; i < n_init; i++)
		rec(&u, i)[R_KEY] = region_key(&u, rec(&u, i));
	/* Heapify bottom-up. */
	for (i = n_init / 2; i-- > 0;) {
		double item[REC_MAX];

		memcpy(item, rec(&u, i), u.stride * sizeof(double));
		sift_down(&u, i, item);
	}

	status = CUB_BUDGET;
	next_resum = 2 * u.n;
	for (;;) {
		double child[4][REC_MAX], top[REC_MAX];
		double xm, ym, x0, x1, y0, y1;
		int axis, nch, c;

		/* The running sums drift when the error falls by many orders:
		 * re-sum whenever the heap has doubled (amortised O(1)). */
		if (u.n >= next_resum) {
			sum_heap(&u, val, err);
			next_resum = 2 * u.n;
		}
		if (converged(opt, val, err)) {
			/* Trust only a fresh sum. */
			sum_heap(&u, val, err);
			if (converged(opt, val, err)) {
				status = CUB_CONVERGED;
				break;
			}
		}
		memcpy(top, rec(&u, 0), u.stride * sizeof(double));
		axis = choose_split(&u, top);
		nch = axis == 2 ? 4 : 2;
		if (u.evals > opt->max_evals - (long)nch * CUB_NPTS)
			break;
		x0 = top[R_X0]; x1 = top[R_X1]; y0 = top[R_Y0]; y1 = top[R_Y1];
		xm = 0.5 * (x0 + x1);
		ym = 0.5 * (y0 + y1);
		/* Resolution limit: no interior midpoint left to split at. */
		if ((axis != 1 && !(x0 < xm && xm < x1)) ||
		    (axis != 0 && !(y0 < ym && ym < y1)))
			break;
		if (axis == 0) {
			rc = eval_region(&u, x0, xm, y0, y1, top[R_SHAPE], child[0]);
			if (rc == 0)
				rc = eval_region(&u, xm, x1, y0, y1, top[R_SHAPE], child[1]);
		} else if (axis == 1) {
			rc = eval_region(&u, x0, x1, y0, ym, top[R_SHAPE], child[0]);
			if (rc == 0)
				rc = eval_region(&u, x0, x1, ym, y1, top[R_SHAPE], child[1]);
		} else {
			rc = eval_region(&u, x0, xm, y0, ym, top[R_SHAPE], child[0]);
			if (rc == 0)
				rc = eval_region(&u, xm, x1, y0, ym, top[R_SHAPE], child[1]);
			if (rc == 0)
				rc = eval_region(&u, x0, xm, ym, y1, top[R_SHAPE], child[2]);
			if (rc == 0)
				rc = eval_region(&u, xm, x1, ym, y1, top[R_SHAPE], child[3]);
		}
		if (rc != 0) {
			fill_result(&u, CUB_BUDGET, res);
			return rc;
		}
		if ((rc = grow(w, u.stride, u.n + nch - 1, e)) != ERR_OK) {
			fill_result(&u, CUB_BUDGET, res);
			return rc;
		}
		u.heap = w->regions;
		for (k = 0; k < fd; k++) {
			val[k] -= top[R_VAL + k];
			err[k] -= top[R_VAL + fd + k];
			for (c = 0; c < nch; c++) {
				val[k] += child[c][R_VAL + k];
				err[k] += child[c][R_VAL + fd + k];
			}
		}
		for (k = 0; k < fd; k++)
			if (!isfinite(val[k]) || !isfinite(err[k])) {
				fill_result(&u, CUB_BUDGET, res);
				return err_set(e, ERR_INPUT, "cubature: integrand is not "
					"finite on [%g, %g] x [%g, %g] (component %u)",
					x0, x1, y0, y1, k);
			}
		sift_down(&u, 0, child[0]);
		for (c = 1; c < nch; c++)
			push(&u, child[c]);
	}
	fill_result(&u, status, res);
	return ERR_OK;
}

void
cub_work_init(cub_work *w)
{
	w->regions = NULL;
	w->cap = 0;
	w->region_size = 0;
}

void
cub_work_free(cub_work *w)
{
	free(w->regions);
	cub_work_init(w);
}

void
cub_work_region(const cub_work *w, size_t i, cub_rect *r, double *val,
	double *err)
{
	size_t stride = w->region_size / sizeof(double);
	unsigned fd = (unsigned)((stride - R_VAL) / R_PER_FDIM), k;
	const double *p = (const double *)w->regions + i * stride;

	r->lo[0] = p[R_X0]; r->hi[0] = p[R_X1];
	r->lo[1] = p[R_Y0]; r->hi[1] = p[R_Y1];
	for (k = 0; k < fd; k++) {
		if (val)
			val[k] = p[R_VAL + k];
		if (err)
			err[k] = p[R_VAL + fd + k];
	}
}

long
cub_grid(const double *x, size_t nx, const double *y, size_t ny,
	cub_rect *out, size_t cap)
{
	size_t i, j, n = 0;

	for (i = 0; i + 1 < nx; i++)
		if (!(x[i] <= x[i + 1]) || !isfinite(x[i]) || !isfinite(x[i + 1]))
			return -1;
	for (j = 0; j + 1 < ny; j++)
		if (!(y[j] <= y[j + 1]) || !isfinite(y[j]) || !isfinite(y[j + 1]))
			return -1;
	for (j = 0; j + 1 < ny; j++) {
		if (y[j] == y[j + 1])
			continue;
		for (i = 0; i + 1 < nx; i++) {
			if (x[i] == x[i + 1])
				continue;
			if (n == cap)
				return -1;
			out[n].lo[0] = x[i];
			out[n].hi[0] = x[i + 1];
			out[n].lo[1] = y[j];
			out[n].hi[1] = y[j + 1];
			n++;
		}
	}
	return (long)n;
}
