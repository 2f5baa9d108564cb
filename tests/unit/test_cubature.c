/*
 * Tests of the cubature module: the rule's exactness against closed-form
 * monomial integrals, the null rules' degrees, the estimator's cases, and
 * the adaptive driver on Genz-style families with closed-form integrals.
 */
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "cubature/cub.h"
#include "cubature/cub_int.h"

#define PI 3.14159265358979323846

/* ---- the rule ----------------------------------------------------------- */

static double
ipow(double x, int n)
{
	double r = 1;

	while (n-- > 0)
		r *= x;
	return r;
}

/* Integral of x^i y^j over [-1,1]^2. */
static double
monomial_exact(int i, int j)
{
	if (i % 2 || j % 2)
		return 0;
	return 4.0 / ((i + 1) * (j + 1));
}

/* Apply orbit weights w (per point of each orbit) to x^i y^j. */
static double
apply_orbit_weights(const double *w, int i, int j)
{
	double s = 0;
	int p;

	for (p = 0; p < CUB_NPTS; p++)
		s += w[cub_rule.pt_orbit[p]] * ipow(cub_rule.pt[p][0], i) *
			ipow(cub_rule.pt[p][1], j);
	return s;
}

static void
test_rule_exact_to_degree_13(void **state)
{
	int i, j;

	(void)state;
	for (i = 0; i <= 13; i++)
		for (j = 0; i + j <= 13; j++) {
			double q = apply_orbit_weights(cub_rule.weight, i, j);

			assert_close(q, monomial_exact(i, j), 1e-15, 1e-14);
		}
}

static void
test_rule_not_exact_at_degree_14(void **state)
{
	double worst = 0;
	int i;

	(void)state;
	for (i = 0; i <= 14; i += 2)
		worst = fmax(worst, fabs(apply_orbit_weights(cub_rule.weight, i, 14 - i) -
			monomial_exact(i, 14 - i)));
	assert_true(worst > 1e-10);
}

static void
test_rule_shape(void **state)
{
	/* doc/cubature.md §1: the published rounded generators. */
	static const double published[CUB_NORBITS][2] = {
		{ 0, 0 }, { 0.99099, 0 }, { 0.62839, 0 }, { 0.91949, 0.91949 },
		{ 0.69732, 0.69732 }, { 0.38057, 0.38057 }, { 0.97085, 0.63903 },
		{ 0.86236, 0.31623 },
	};
	double wsum = 0;
	int k, p, n = 0;

	(void)state;
	for (k = 0; k < CUB_NORBITS; k++) {
		assert_true(cub_rule.weight[k] > 0);
		assert_close(cub_rule.gen[k][0], published[k][0], 5e-6, 0);
		assert_close(cub_rule.gen[k][1], published[k][1], 5e-6, 0);
		wsum += cub_rule.orbit_size[k] * cub_rule.weight[k];
		n += cub_rule.orbit_size[k];
	}
	assert_int_equal(n, CUB_NPTS);
	assert_close(wsum, 4.0, 0, 1e-15);
	for (p = 0; p < CUB_NPTS; p++) {
		int o = cub_rule.pt_orbit[p], q, count = 0;

		assert_true(fabs(cub_rule.pt[p][0]) < 1 && fabs(cub_rule.pt[p][1]) < 1);
		/* Each point is a signed permutation of its orbit's generator. */
		assert_close(fmax(fabs(cub_rule.pt[p][0]), fabs(cub_rule.pt[p][1])),
			fmax(cub_rule.gen[o][0], cub_rule.gen[o][1]), 0, 0);
		assert_close(fmin(fabs(cub_rule.pt[p][0]), fabs(cub_rule.pt[p][1])),
			fmin(cub_rule.gen[o][0], cub_rule.gen[o][1]), 0, 0);
		for (q = 0; q < CUB_NPTS; q++)
			count += cub_rule.pt[q][0] == cub_rule.pt[p][0] &&
				cub_rule.pt[q][1] == cub_rule.pt[p][1];
		assert_int_equal(count, 1);
	}
	/* The driver reads the axis orbits in this order. */
	assert_true(cub_rule.pt[1][0] > 0 && cub_rule.pt[2][0] < 0 &&
		cub_rule.pt[3][1] > 0 && cub_rule.pt[4][1] < 0);
	assert_true(cub_rule.pt[5][0] > 0 && cub_rule.pt[6][0] < 0 &&
		cub_rule.pt[7][1] > 0 && cub_rule.pt[8][1] < 0);
}

static void
test_null_rule_degrees(void **state)
{
	int r, i, j;

	(void)state;
	for (r = 0; r < CUB_NNULL; r++) {
		int d = cub_null_degree[r];
		double worst_next = 0;

		for (i = 0; i <= d; i++)
			for (j = 0; i + j <= d; j++)
				assert_close(apply_orbit_weights(cub_rule.null[r], i, j), 0,
					1e-14, 0);
		/* Odd monomials vanish by symmetry, so the first that can fail
		 * has degree d + 1 (d is odd). */
		for (i = 0; i <= d + 1; i++)
			worst_next = fmax(worst_next,
				fabs(apply_orbit_weights(cub_rule.null[r], i, d + 1 - i)));
		assert_true(worst_next > 1e-6);
	}
}

static void
test_null_rules_orthogonal_with_rule_norm(void **state)
{
	double wnorm2 = 0;
	int a, b, k;

	(void)state;
	for (k = 0; k < CUB_NORBITS; k++)
		wnorm2 += cub_rule.orbit_size[k] * cub_rule.weight[k] * cub_rule.weight[k];
	for (a = 0; a < CUB_NNULL; a++)
		for (b = 0; b < CUB_NNULL; b++) {
			double s = 0;

			for (k = 0; k < CUB_NORBITS; k++)
				s += cub_rule.orbit_size[k] * cub_rule.null[a][k] *
					cub_rule.null[b][k];
			assert_close(s, a == b ? wnorm2 : 0, 1e-15, 1e-14);
		}
}

/* The estimator against the cases of doc/cubature.md §2, worked by hand. */
static void
test_null_error_cases(void **state)
{
	static const struct {
		double q, n[CUB_NNULL], expect;
	} cases[] = {
		/* nothing above noise: 50 eps |q| */
		{ 2.0, { 0, 0, 0, 0, 0, 0, 0 }, 100 * DBL_EPSILON },
		/* E7 = E5 = 1e-3: r = 1, 8 E7 */
		{ 1.0, { 6e-4, 8e-4, 1e-3, 0, 1e-3, 0, 1e-3 }, 8e-3 },
		/* E7 = 5e-4, E5 = 1e-3, E3 = 2e-3, E1 = 4e-3: r = 0.5, 8 r E7 */
		{ 1.0, { 5e-4, 0, 1e-3, 0, 0, 2e-3, 3.4641016151377546e-3 }, 2e-3 },
		/* E7 = 1e-6, E5 = 1e-4, E3 = 1e-3, E1 = 1e-2: r = 0.1, 50 r^3 E7 */
		{ 1.0, { 1e-6, 0, 0, 1e-4, 1e-3, 0, 1e-2 }, 5e-8 },
		/* E5 = 0 below E7 > 0: r infinite, 8 E7 */
		{ 1.0, { 1e-3, 0, 0, 0, 1e-2, 0, 1e-1 }, 8e-3 },
		/* E3 = E1 = 0 (0/0 counts as 1): r = 1, 8 E7 */
		{ 1.0, { 1e-5, 0, 1e-3, 0, 0, 0, 0 }, 8e-5 },
		/* 50 r^3 E7 below the noise: the noise */
		{ 1e6, { 1e-7, 0, 1e-5, 0, 1e-3, 0, 1e-1 }, 5e7 * DBL_EPSILON },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
		assert_close(cub_null_error(cases[i].q, cases[i].n), cases[i].expect,
			0, 1e-12);
}

/* ---- integrands ----------------------------------------------------------- */

typedef struct poly_ctx {
	double cx;
	int calls, abort_at;
	double ferr_scale;
} poly_ctx;

/* 1 + x y - 3 x^p y^q + y^r: degree 13 for the rule, 7 for the null rules. */
static const int poly_deg13[3] = { 5, 8, 13 }, poly_deg7[3] = { 3, 4, 7 };

static int
f_poly(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const int *d = ctx;

	(void)fdim; (void)fe;
	fv[0] = 1 + x[0] * x[1] - 3 * ipow(x[0], d[0]) * ipow(x[1], d[1]) +
		ipow(x[1], d[2]);
	return 0;
}

static double
poly_exact(const int *d, const cub_rect *r)
{
	double a = r->lo[0], b = r->hi[0], c = r->lo[1], e = r->hi[1];

	return (b - a) * (e - c) +
		(b * b - a * a) / 2 * (e * e - c * c) / 2 -
		3 * (ipow(b, d[0] + 1) - ipow(a, d[0] + 1)) / (d[0] + 1) *
		(ipow(e, d[1] + 1) - ipow(c, d[1] + 1)) / (d[1] + 1) +
		(b - a) * (ipow(e, d[2] + 1) - ipow(c, d[2] + 1)) / (d[2] + 1);
}

static int
f_quartic_x(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const poly_ctx *p = ctx;

	(void)fdim; (void)fe;
	fv[0] = ipow(x[0] - p->cx, 4);
	return 0;
}

static int
f_quadratic(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	(void)ctx; (void)fdim; (void)fe;
	fv[0] = 3 + x[0] * x[0] - 2 * x[1] * x[1] + x[0] * x[1];
	return 0;
}

static void
test_rule_apply_polynomial(void **state)
{
	cub_rect r = { { 0.5, -1 }, { 2, 3 } };
	cub_est est;

	(void)state;
	assert_int_equal(cub_rule_apply(f_poly, (void *)poly_deg13, 1, &r, &est), 0);
	assert_close(est.val[0], poly_exact(poly_deg13, &r), 0, 1e-13);
	assert_true(est.err[0] >= fabs(est.val[0] - poly_exact(poly_deg13, &r)));
	/* Within the degree-7 null rules' reach only rounding noise is left. */
	assert_int_equal(cub_rule_apply(f_poly, (void *)poly_deg7, 1, &r, &est), 0);
	assert_close(est.val[0], poly_exact(poly_deg7, &r), 0, 1e-13);
	assert_close(est.err[0], 50 * DBL_EPSILON * fabs(est.val[0]), 0, 1e-12);
}

static void
test_fourth_differences(void **state)
{
	cub_rect r = { { 1, -2 }, { 1.5, 2 } };
	poly_ctx p = { 1.25, 0, 0, 0 };
	double h = 0.25, a1 = cub_rule.gen[1][0], a2 = cub_rule.gen[2][0];
	cub_est est;

	(void)state;
	/* (x - c)^4: second differences 2 (h a)^4, combined with (a2/a1)^2 */
	assert_int_equal(cub_rule_apply(f_quartic_x, &p, 1, &r, &est), 0);
	assert_close(est.d4[0][0], 2 * ipow(h, 4) * a2 * a2 * (a1 * a1 - a2 * a2),
		0, 1e-12);
	assert_close(est.d4[0][1], 0, 0, 0);
	/* A quadratic has no fourth difference beyond rounding. */
	assert_int_equal(cub_rule_apply(f_quadratic, NULL, 1, &r, &est), 0);
	assert_close(est.d4[0][0], 0, 0, 0);
	assert_close(est.d4[0][1], 0, 0, 0);
}

static int
f_const_ferr(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const poly_ctx *p = ctx;

	(void)fdim;
	fv[0] = 1;
	fe[0] = p->ferr_scale * x[0] * x[1];
	return 0;
}

static void
test_rule_apply_folds_ferr(void **state)
{
	cub_rect r = { { 0, 0 }, { 2, 1 } };
	poly_ctx p = { 0, 0, 0, 1e-4 };
	cub_est est;

	(void)state;
	assert_int_equal(cub_rule_apply(f_const_ferr, &p, 1, &r, &est), 0);
	/* The rule integrates x y exactly: 1e-4 times its integral 1, plus noise. */
	assert_close(est.err[0], 1e-4 * 1.0, 1e-13, 1e-12);
}

/* ---- Genz-style families ----------------------------------------------- */

enum family { OSCILLATORY, PRODUCT_PEAK, CORNER_PEAK, GAUSSIAN, C0, POLY_EXP,
	N_FAMILY };
static const char *const family_name[N_FAMILY] = { "oscillatory",
	"product peak", "corner peak", "gaussian", "c0", "poly-exp" };

typedef struct genz {
	enum family fam;
	double c[2], w[2], u;
	long calls;
} genz;

static int
f_genz(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	genz *g = ctx;
	double dx = x[0] - g->w[0], dy = x[1] - g->w[1];

	(void)fdim; (void)fe;
	g->calls++;
	switch (g->fam) {
	case OSCILLATORY:
		fv[0] = cos(2 * PI * g->u + g->c[0] * x[0] + g->c[1] * x[1]);
		break;
	case PRODUCT_PEAK:
		fv[0] = 1 / ((1 / (g->c[0] * g->c[0]) + dx * dx) *
			(1 / (g->c[1] * g->c[1]) + dy * dy));
		break;
	case CORNER_PEAK:
		fv[0] = 1 / ipow(1 + g->c[0] * x[0] + g->c[1] * x[1], 3);
		break;
	case GAUSSIAN:
		fv[0] = exp(-(g->c[0] * g->c[0] * dx * dx + g->c[1] * g->c[1] * dy * dy));
		break;
	case C0:
		fv[0] = exp(-(g->c[0] * fabs(dx) + g->c[1] * fabs(dy)));
		break;
	default:
		fv[0] = x[0] * exp(g->c[0] * x[0]) * x[1] * x[1] * exp(g->c[1] * x[1]);
		break;
	}
	return 0;
}

/* Integral of exp(-c |t - w|) over [a, b]. */
static double
c0_1d(double c, double w, double a, double b)
{
	double s = 0;

	if (a < w)
		s += (exp(-c * (w - fmin(b, w))) - exp(-c * (w - a))) / c;
	if (b > w)
		s += (exp(-c * (fmax(a, w) - w)) - exp(-c * (b - w))) / c;
	return s;
}

static double
genz_exact(const genz *g, const cub_rect *r)
{
	double a0 = r->lo[0], b0 = r->hi[0], a1 = r->lo[1], b1 = r->hi[1];
	double c0 = g->c[0], c1 = g->c[1];

	switch (g->fam) {
	case OSCILLATORY: {
		/* d2/dxdy of -cos(t) is c0 c1 cos(t), t = 2 pi u + c.x */
		double t = 2 * PI * g->u;

		return (-cos(t + c0 * b0 + c1 * b1) + cos(t + c0 * b0 + c1 * a1) +
			cos(t + c0 * a0 + c1 * b1) - cos(t + c0 * a0 + c1 * a1)) / (c0 * c1);
	}
	case PRODUCT_PEAK:
		return c0 * (atan(c0 * (b0 - g->w[0])) - atan(c0 * (a0 - g->w[0]))) *
			c1 * (atan(c1 * (b1 - g->w[1])) - atan(c1 * (a1 - g->w[1])));
	case CORNER_PEAK: {
#define G(x, y) (1 / (2 * c0 * c1 * (1 + c0 * (x) + c1 * (y))))
		return G(b0, b1) - G(b0, a1) - G(a0, b1) + G(a0, a1);
#undef G
	}
	case GAUSSIAN:
		return sqrt(PI) / (2 * c0) * (erf(c0 * (b0 - g->w[0])) - erf(c0 * (a0 - g->w[0]))) *
			sqrt(PI) / (2 * c1) * (erf(c1 * (b1 - g->w[1])) - erf(c1 * (a1 - g->w[1])));
	case C0:
		return c0_1d(c0, g->w[0], a0, b0) * c0_1d(c1, g->w[1], a1, b1);
	default: {
		/* x e^{ax} -> e^{ax}(x/a - 1/a^2); y^2 e^{by} -> e^{by}(y^2/b - 2y/b^2 + 2/b^3) */
#define PX(x) (exp(c0 * (x)) * ((x) / c0 - 1 / (c0 * c0)))
#define PY(y) (exp(c1 * (y)) * ((y) * (y) / c1 - 2 * (y) / (c1 * c1) + 2 / (c1 * c1 * c1)))
		return (PX(b0) - PX(a0)) * (PY(b1) - PY(a1));
#undef PX
#undef PY
	}
	}
}

/* splitmix64: a fixed, portable stream of parameter draws. */
static double
uniform(uint64_t *s, double lo, double hi)
{
	uint64_t z = (*s += 0x9E3779B97F4A7C15u);

	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	z ^= z >> 31;
	return lo + (hi - lo) * (double)(z >> 11) * 0x1.0p-53;
}

static void
draw_genz(uint64_t *s, enum family fam, genz *g, cub_rect *r)
{
	int a;

	memset(g, 0, sizeof *g);
	g->fam = fam;
	for (a = 0; a < 2; a++) {
		double lo = uniform(s, -1, 0.5), width = uniform(s, 0.5, 2);

		if (fam == CORNER_PEAK || fam == POLY_EXP)
			lo = uniform(s, 0, 1);      /* keeps 1 + c.x away from 0 */
		r->lo[a] = lo;
		r->hi[a] = lo + width;
		g->w[a] = uniform(s, lo, lo + width);
		switch (fam) {
		case OSCILLATORY:  g->c[a] = uniform(s, 1, 6); break;
		case PRODUCT_PEAK: g->c[a] = uniform(s, 2, 12); break;
		case CORNER_PEAK:  g->c[a] = uniform(s, 0.3, 3); break;
		case GAUSSIAN:     g->c[a] = uniform(s, 2, 12); break;
		case C0:           g->c[a] = uniform(s, 1, 6); break;
		default:           g->c[a] = (a ? -1 : 1) * uniform(s, 0.5, 2); break;
		}
	}
	g->u = uniform(s, 0, 1);
}

static void
test_genz_families(void **state)
{
	static const double tols[] = { 1e-3, 1e-6, 1e-9 };
	uint64_t seed = 20010812;
	cub_work w;
	int fam, t, draw;

	(void)state;
	cub_work_init(&w);
	for (fam = 0; fam < N_FAMILY; fam++)
		for (draw = 0; draw < 4; draw++) {
			genz g;
			cub_rect r;
			double exact;

			draw_genz(&seed, (enum family)fam, &g, &r);
			exact = genz_exact(&g, &r);
			for (t = 0; t < 3; t++) {
				cub_opts o = { 1, 0, tols[t], 2000000, NULL, 0 };
				cub_result res;
				err_rec e;
				double true_err;
				double bx[3] = { r.lo[0], g.w[0], r.hi[0] };
				double by[3] = { r.lo[1], g.w[1], r.hi[1] };
				cub_rect grid[4];

				/* The oscillatory integral can be near 0: an absolute
				 * floor relative to the integrand's size (1). */
				if (fam == OSCILLATORY)
					o.abs_tol = tols[t];
				/* C0's kinks cost about 2e6 evaluations at 1e-9 unless
				 * they lie on region edges. */
				if (fam == C0 && tols[t] < 1e-8) {
					long n = cub_grid(bx, 3, by, 3, grid, 4);

					assert_int_equal(n, 4);
					o.initial = grid;
					o.n_initial = (size_t)n;
				}
				g.calls = 0;
				assert_int_equal(cub_integrate(f_genz, &g, &r, &o, &w, &res, &e),
					ERR_OK);
				true_err = fabs(res.val[0] - exact);
				if (res.status != CUB_CONVERGED || true_err > res.err[0] ||
				    res.err[0] > fmax(o.abs_tol, tols[t] * fabs(exact)) * (1 + 1e-9))
					print_error("%s draw %d tol %g: status %d, value %.17g, "
						"exact %.17g, error %.3g, estimate %.3g, evals %ld\n",
						family_name[fam], draw, tols[t], res.status,
						res.val[0], exact, true_err, res.err[0], res.evals);
				assert_int_equal(res.status, CUB_CONVERGED);
				assert_true(true_err <= res.err[0]);
				assert_true(res.err[0] <= fmax(o.abs_tol, tols[t] * fabs(exact)) *
					(1 + 1e-9));
				assert_true(res.evals == g.calls && res.evals <= o.max_evals);
			}
		}
	cub_work_free(&w);
}

/* ---- driver behaviour --------------------------------------------------- */

static int
f_corner_singular(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	long *calls = ctx;

	(void)fdim; (void)fe;
	(*calls)++;
	fv[0] = 1 / sqrt(x[0] + x[1]);
	return 0;
}

static void
test_budget_stops_without_success(void **state)
{
	static const long budgets[] = { 37, 100, 1000, 5000 };
	/* (4/3)(2 sqrt 2 - 2): integral of (x + y)^-1/2 over the unit square */
	double exact = 4.0 / 3 * (2 * sqrt(2.0) - 2);
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	cub_work w;
	size_t i;

	(void)state;
	cub_work_init(&w);
	for (i = 0; i < sizeof budgets / sizeof budgets[0]; i++) {
		cub_opts o = { 1, 0, 1e-13, budgets[i], NULL, 0 };
		cub_result res;
		err_rec e;
		long calls = 0;

		assert_int_equal(cub_integrate(f_corner_singular, &calls, &r, &o, &w,
			&res, &e), ERR_OK);
		assert_int_equal(res.status, CUB_BUDGET);
		assert_true(res.evals <= budgets[i]);
		assert_true(res.evals == calls);
		/* It stopped only because the next split would not fit. */
		assert_true(res.evals > budgets[i] - 4 * CUB_NPTS);
		assert_close(res.val[0], exact, 0.05, 0);
		assert_true(res.err[0] > 0 && isfinite(res.err[0]));
	}
	cub_work_free(&w);
}

typedef struct vec_ctx {
	genz g[3];
} vec_ctx;

static int
f_vector(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	vec_ctx *v = ctx;
	unsigned k;

	for (k = 0; k < fdim; k++)
		f_genz(x, &v->g[k], 1, fv + k, fe + k);
	return 0;
}

static void
test_vector_matches_scalar_runs(void **state)
{
	cub_rect r = { { -0.5, 0.25 }, { 1, 1.5 } };
	vec_ctx v;
	cub_opts o = { 3, 0, 1e-8, 2000000, NULL, 0 };
	cub_result res, one;
	cub_work w;
	err_rec e;
	unsigned k;

	(void)state;
	memset(&v, 0, sizeof v);
	v.g[0].fam = GAUSSIAN;
	v.g[0].c[0] = 8; v.g[0].c[1] = 5; v.g[0].w[0] = 0.3; v.g[0].w[1] = 0.7;
	v.g[1].fam = PRODUCT_PEAK;
	v.g[1].c[0] = 3; v.g[1].c[1] = 9; v.g[1].w[0] = -0.2; v.g[1].w[1] = 1.1;
	v.g[2].fam = OSCILLATORY;
	v.g[2].c[0] = 4; v.g[2].c[1] = 2; v.g[2].u = 0.3;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_vector, &v, &r, &o, &w, &res, &e), ERR_OK);
	assert_int_equal(res.status, CUB_CONVERGED);
	for (k = 0; k < 3; k++) {
		cub_opts o1 = o;
		double exact = genz_exact(&v.g[k], &r);

		o1.fdim = 1;
		assert_int_equal(cub_integrate(f_genz, &v.g[k], &r, &o1, &w, &one, &e),
			ERR_OK);
		assert_int_equal(one.status, CUB_CONVERGED);
		assert_true(fabs(res.val[k] - exact) <= res.err[k]);
		assert_true(res.err[k] <= 1e-8 * fabs(exact) * (1 + 1e-9));
		assert_close(res.val[k], one.val[0], res.err[k] + one.err[0], 0);
	}
	cub_work_free(&w);
}

typedef struct step_ctx {
	double edge;
	long calls;
} step_ctx;

static int
f_step(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	step_ctx *s = ctx;

	(void)fdim; (void)fe;
	s->calls++;
	fv[0] = x[0] < s->edge ? 1 : 0;
	return 0;
}

static void
test_breakpoints_make_discontinuity_exact(void **state)
{
	static const double xs[] = { 0, 0.3, 0.3, 1 }, ys[] = { 0, 1 };
	cub_rect domain = { { 0, 0 }, { 1, 1 } }, grid[4];
	step_ctx s = { 0.3, 0 };
	cub_opts o = { 1, 0, 1e-6, 100000, NULL, 0 };
	cub_result with, without;
	cub_work w;
	err_rec e;
	long n;

	(void)state;
	n = cub_grid(xs, 4, ys, 2, grid, 4);
	assert_int_equal(n, 2);       /* the repeated 0.3 is dropped */
	o.initial = grid;
	o.n_initial = (size_t)n;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_step, &s, &domain, &o, &w, &with, &e), ERR_OK);
	assert_int_equal(with.status, CUB_CONVERGED);
	assert_close(with.val[0], 0.3, 1e-15, 0);
	assert_int_equal(with.evals, 2 * CUB_NPTS);
	/* Without the breakpoint the edge costs many regions. */
	o.initial = NULL;
	o.n_initial = 0;
	assert_int_equal(cub_integrate(f_step, &s, &domain, &o, &w, &without, &e),
		ERR_OK);
	assert_true(without.evals > 20 * with.evals);
	cub_work_free(&w);
}

static void
test_grid(void **state)
{
	static const double xs[] = { -1, 0, 2 }, ys[] = { 1, 1, 2, 4 };
	static const double unsorted[] = { 0, 2, 1 };
	cub_rect out[8];
	double area = 0;
	long n, i;

	(void)state;
	n = cub_grid(xs, 3, ys, 4, out, 8);
	assert_int_equal(n, 4);
	for (i = 0; i < n; i++) {
		assert_true(out[i].lo[0] < out[i].hi[0] && out[i].lo[1] < out[i].hi[1]);
		area += (out[i].hi[0] - out[i].lo[0]) * (out[i].hi[1] - out[i].lo[1]);
	}
	assert_close(area, 3.0 * 3.0, 0, 1e-15);
	assert_close(out[1].lo[0], 0, 0, 0);     /* x runs fastest */
	assert_close(out[1].lo[1], 1, 0, 0);
	assert_int_equal(cub_grid(xs, 3, ys, 4, out, 3), -1);
	assert_int_equal(cub_grid(unsorted, 3, ys, 4, out, 8), -1);
}

static void
test_ferr_is_folded(void **state)
{
	cub_rect r = { { 0, 0 }, { 2, 1 } };
	poly_ctx p = { 0, 0, 0, 4e-3 };
	cub_opts o = { 1, 1e-2, 0, 100000, NULL, 0 };
	cub_result res;
	cub_work w;
	err_rec e;

	(void)state;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_const_ferr, &p, &r, &o, &w, &res, &e), ERR_OK);
	assert_int_equal(res.status, CUB_CONVERGED);
	assert_close(res.val[0], 2.0, 0, 1e-14);
	/* 4e-3 * integral of x y over [0,2]x[0,1] = 4e-3 */
	assert_true(res.err[0] >= 4e-3 * (1 - 1e-12));
	/* An inner error that no splitting reduces stops only at the budget. */
	o.abs_tol = 1e-3;
	o.max_evals = 2000;
	assert_int_equal(cub_integrate(f_const_ferr, &p, &r, &o, &w, &res, &e), ERR_OK);
	assert_int_equal(res.status, CUB_BUDGET);
	assert_true(res.err[0] >= 4e-3 * (1 - 1e-12));
	cub_work_free(&w);
}

static void
test_workspace_reuse(void **state)
{
	cub_rect r = { { 0, 0 }, { 1, 2 } };
	genz g;
	cub_opts o = { 1, 0, 1e-9, 1000000, NULL, 0 };
	cub_result a, b;
	cub_work w;
	err_rec e;
	void *buf;
	size_t cap;

	(void)state;
	memset(&g, 0, sizeof g);
	g.fam = GAUSSIAN;
	g.c[0] = 30; g.c[1] = 20; g.w[0] = 0.37; g.w[1] = 1.21;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_genz, &g, &r, &o, &w, &a, &e), ERR_OK);
	assert_true(a.regions > 64);  /* beyond the first allocation */
	assert_true(w.cap >= a.regions);
	buf = w.regions;
	cap = w.cap;
	assert_int_equal(cub_integrate(f_genz, &g, &r, &o, &w, &b, &e), ERR_OK);
	assert_ptr_equal(w.regions, buf);
	assert_int_equal(w.cap, cap);
	assert_memory_equal(&a, &b, sizeof a);
	cub_work_free(&w);
	assert_null(w.regions);
}

static void
test_partition_tiles_and_respects_aspect(void **state)
{
	cub_rect r = { { 0, 0 }, { 1, 1 } }, q;
	genz g;
	cub_opts o = { 1, 0, 1e-10, 1000000, NULL, 0 };
	cub_result res;
	cub_work w;
	err_rec e;
	double area = 0, sum = 0, worst_aspect = 1;
	size_t i;

	(void)state;
	/* Varies along x only: every split that the cap allows halves x. */
	memset(&g, 0, sizeof g);
	g.fam = GAUSSIAN;
	g.c[0] = 40; g.c[1] = 0; g.w[0] = 0.4; g.w[1] = 0.5;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_genz, &g, &r, &o, &w, &res, &e), ERR_OK);
	assert_int_equal(res.status, CUB_CONVERGED);
	for (i = 0; i < res.regions; i++) {
		double v, wx, wy;

		cub_work_region(&w, i, &q, &v, NULL);
		wx = q.hi[0] - q.lo[0];
		wy = q.hi[1] - q.lo[1];
		area += wx * wy;
		sum += v;
		worst_aspect = fmax(worst_aspect, fmax(wx / wy, wy / wx));
		assert_true(wy >= wx);   /* never cut across the constant axis first */
	}
	assert_close(area, 1.0, 0, 1e-14);
	assert_close(sum, res.val[0], 0, 1e-14);
	assert_close(worst_aspect, CUB_MAX_ASPECT, 0, 1e-12);
	cub_work_free(&w);
}

static void
test_strip_is_cut_across(void **state)
{
	/* A strip 8:1 whose integrand varies across it (along y): the strip
	 * is the caller's natural cell, so it is cut across (children up to
	 * 4 x 8 = 32:1), never beyond, and the result meets its estimate. */
	cub_rect r = { { 0, 0 }, { 8, 1 } }, q;
	genz g;
	cub_opts o = { 1, 0, 1e-9, 1000000, NULL, 0 };
	cub_result res;
	cub_work w;
	err_rec e;
	double worst_aspect = 1;
	size_t i;

	(void)state;
	memset(&g, 0, sizeof g);
	g.fam = GAUSSIAN;
	g.c[0] = 1e-3; g.c[1] = 30; g.w[0] = 4; g.w[1] = 0.45;
	cub_work_init(&w);
	assert_int_equal(cub_integrate(f_genz, &g, &r, &o, &w, &res, &e), ERR_OK);
	assert_int_equal(res.status, CUB_CONVERGED);
	assert_true(fabs(res.val[0] - genz_exact(&g, &r)) <= res.err[0]);
	for (i = 0; i < res.regions; i++) {
		cub_work_region(&w, i, &q, NULL, NULL);
		worst_aspect = fmax(worst_aspect, (q.hi[0] - q.lo[0]) / (q.hi[1] - q.lo[1]));
		worst_aspect = fmax(worst_aspect, (q.hi[1] - q.lo[1]) / (q.hi[0] - q.lo[0]));
	}
	assert_true(worst_aspect > 8.5);
	assert_true(worst_aspect <= 32 * (1 + 1e-12));
	cub_work_free(&w);
}

static int
f_abort(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	poly_ctx *p = ctx;

	(void)fdim; (void)fe;
	if (++p->calls == p->abort_at)
		return 42;
	fv[0] = exp(-100 * (x[0] * x[0] + x[1] * x[1]));
	return 0;
}

static void
test_integrand_abort_propagates(void **state)
{
	static const int abort_at[] = { 1, 37, 38, 500 };
	cub_rect r = { { -1, -1 }, { 1, 1 } };
	cub_opts o = { 1, 0, 1e-12, 100000, NULL, 0 };
	cub_work w;
	size_t i;

	(void)state;
	cub_work_init(&w);
	for (i = 0; i < sizeof abort_at / sizeof abort_at[0]; i++) {
		poly_ctx p = { 0, 0, abort_at[i], 0 };
		cub_result res;
		err_rec e;

		assert_int_equal(cub_integrate(f_abort, &p, &r, &o, &w, &res, &e), 42);
		assert_int_equal(p.calls, abort_at[i]);
	}
	cub_work_free(&w);
}

/* A peak at x = 1 and NaN beyond x = edge. */
static int
f_nan_near_edge(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const double *edge = ctx;

	(void)fdim; (void)fe;
	fv[0] = x[0] > *edge ? (double)NAN : exp(-100 * (x[0] - 1) * (x[0] - 1));
	return 0;
}

static void
test_non_finite_integrand(void **state)
{
	/* 0.9 is reached by the first region's points; 0.999 only by the
	 * points of regions at most 1/8 wide, i.e. after splitting. */
	static const double edges[] = { 0.9, 0.999 };
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	cub_opts o = { 1, 0, 1e-9, 100000, NULL, 0 };
	cub_work w;
	size_t i;

	(void)state;
	cub_work_init(&w);
	for (i = 0; i < 2; i++) {
		cub_result res;
		err_rec e;
		double edge = edges[i];

		err_clear(&e);
		assert_int_equal(cub_integrate(f_nan_near_edge, &edge, &r, &o, &w, &res, &e),
			ERR_INPUT);
		assert_non_null(strstr(e.msg, "not finite"));
		if (i == 1) {
			assert_true(res.evals > CUB_NPTS);
			assert_true(isfinite(res.val[0]) && res.status == CUB_BUDGET);
		}
	}
	cub_work_free(&w);
}

static void
test_bad_input(void **state)
{
	static const cub_rect good = { { 0, 0 }, { 1, 1 } };
	static const cub_rect bad_rects[] = {
		{ { 0, 0 }, { 0, 1 } }, { { 1, 0 }, { 0, 1 } }, { { 0, 2 }, { 1, 1 } },
		{ { 0, 0 }, { INFINITY, 1 } }, { { NAN, 0 }, { 1, 1 } },
	};
	static const cub_opts bad_opts[] = {
		{ 0, 1e-6, 0, 1000, NULL, 0 },
		{ CUB_MAX_FDIM + 1, 1e-6, 0, 1000, NULL, 0 },
		{ 1, -1e-6, 0, 1000, NULL, 0 },
		{ 1, 0, -1e-6, 1000, NULL, 0 },
		{ 1, NAN, 0, 1000, NULL, 0 },
		{ 1, 1e-6, 0, 36, NULL, 0 },
		{ 1, 1e-6, 0, 0, NULL, 0 },
		{ 1, 1e-6, 0, 100, &good, 0 },
	};
	cub_rect four[4] = { good, good, good, good };
	cub_opts o = { 1, 1e-6, 0, 1000, NULL, 0 };
	cub_result res;
	cub_work w;
	err_rec e;
	size_t i;

	(void)state;
	cub_work_init(&w);
	for (i = 0; i < sizeof bad_opts / sizeof bad_opts[0]; i++) {
		err_clear(&e);
		assert_int_equal(cub_integrate(f_quadratic, NULL, &good, &bad_opts[i], &w,
			&res, &e), ERR_INPUT);
		assert_true(strlen(e.msg) > 0);
	}
	for (i = 0; i < sizeof bad_rects / sizeof bad_rects[0]; i++) {
		err_clear(&e);
		assert_int_equal(cub_integrate(f_quadratic, NULL, &bad_rects[i], &o, &w,
			&res, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "domain"));
	}
	/* 4 initial regions need 148 evaluations */
	o.initial = four;
	o.n_initial = 4;
	o.max_evals = 147;
	assert_int_equal(cub_integrate(f_quadratic, NULL, NULL, &o, &w, &res, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "budget"));
	o.max_evals = 148;
	assert_int_equal(cub_integrate(f_quadratic, NULL, NULL, &o, &w, &res, &e),
		ERR_OK);
	four[2].hi[1] = four[2].lo[1];
	assert_int_equal(cub_integrate(f_quadratic, NULL, NULL, &o, &w, &res, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "initial region 2"));
	cub_work_free(&w);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rule_exact_to_degree_13),
		cmocka_unit_test(test_rule_not_exact_at_degree_14),
		cmocka_unit_test(test_rule_shape),
		cmocka_unit_test(test_null_rule_degrees),
		cmocka_unit_test(test_null_rules_orthogonal_with_rule_norm),
		cmocka_unit_test(test_null_error_cases),
		cmocka_unit_test(test_rule_apply_polynomial),
		cmocka_unit_test(test_fourth_differences),
		cmocka_unit_test(test_rule_apply_folds_ferr),
		cmocka_unit_test(test_genz_families),
		cmocka_unit_test(test_budget_stops_without_success),
		cmocka_unit_test(test_vector_matches_scalar_runs),
		cmocka_unit_test(test_breakpoints_make_discontinuity_exact),
		cmocka_unit_test(test_grid),
		cmocka_unit_test(test_ferr_is_folded),
		cmocka_unit_test(test_workspace_reuse),
		cmocka_unit_test(test_partition_tiles_and_respects_aspect),
		cmocka_unit_test(test_strip_is_cut_across),
		cmocka_unit_test(test_integrand_abort_propagates),
		cmocka_unit_test(test_non_finite_integrand),
		cmocka_unit_test(test_bad_input),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
