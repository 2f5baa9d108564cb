/*
 * bench_cub.c -- cost of the adaptive cubature: driver time per evaluation
 * beyond the integrand, evaluations against tolerance on a peaked Gaussian
 * (plain and with a 3x3 partition whose middle cell, half-width 6/c, holds
 * the peak), a nested integral that folds the inner error estimates, and
 * Genz's six families (genz.h) beside Cubpack++'s counts on the same
 * draws, measured once as doc/cubature.md describes.
 *
 *   make build/bench/bench_cub && build/bench/bench_cub
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "cubature/cub.h"
#include "genz.h"

#define PI 3.14159265358979323846

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- driver overhead ---------------------------------------------------- */

/* Cheap (no libm) but peaked enough to need thousands of regions. */
static int
f_rational(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	double dx = x[0] - 0.3141, dy = x[1] - 0.5926;

	(void)ctx; (void)fdim; (void)fe;
	fv[0] = 1 / (1e-3 + dx * dx + dy * dy);
	return 0;
}

static void
bench_overhead(cub_work *w)
{
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	cub_opts o = { 1, 0, 1e-11, 4000000, NULL, 0 };
	cub_result res;
	err_rec e;
	cub_integrand fp = f_rational;
	double t0, t_drv, t_f, sink = 0;
	long reps = 0, i, n;
	unsigned long s = 12345;

	t0 = now();
	do {
		if (cub_integrate(f_rational, NULL, &r, &o, w, &res, &e) != ERR_OK) {
			err_print(stderr, "bench_cub", &e);
			exit(1);
		}
		reps++;
	} while (now() - t0 < 0.5);
	t_drv = (now() - t0) / ((double)reps * (double)res.evals);
	/* The integrand alone, through a pointer, at as many scattered points. */
	n = reps * res.evals;
	t0 = now();
	for (i = 0; i < n; i++) {
		double x[2], v, fe = 0;

		s = s * 6364136223846793005u + 1442695040888963407u;
		x[0] = (double)(s >> 11) * 0x1.0p-53;
		x[1] = 1 - x[0];
		fp(x, NULL, 1, &v, &fe);
		sink += v;
	}
	t_f = (now() - t0) / (double)n;
	printf("driver overhead, rational peak, rel tol 1e-11:\n");
	printf("  evals %ld, regions %zu, status %s, value %.15g +- %.2g\n",
		res.evals, res.regions, res.status == CUB_CONVERGED ? "converged" : "budget",
		res.val[0], res.err[0]);
	printf("  %.1f ns per evaluation in cub_integrate, %.1f ns for the integrand "
		"alone (+ point generation): driver %.1f ns per evaluation\n",
		1e9 * t_drv, 1e9 * t_f, 1e9 * (t_drv - t_f));
	if (sink == 42)
		printf("\n");
}

/* ---- peaked Gaussian ---------------------------------------------------- */

typedef struct gauss {
	double c, w[2];
} gauss;

static int
f_gauss(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const gauss *g = ctx;
	double dx = x[0] - g->w[0], dy = x[1] - g->w[1];

	(void)fdim; (void)fe;
	fv[0] = exp(-g->c * g->c * (dx * dx + dy * dy));
	return 0;
}

static double
gauss_exact(const gauss *g)
{
	double ix = sqrt(PI) / (2 * g->c) * (erf(g->c * (1 - g->w[0])) + erf(g->c * g->w[0]));
	double iy = sqrt(PI) / (2 * g->c) * (erf(g->c * (1 - g->w[1])) + erf(g->c * g->w[1]));

	return ix * iy;
}

static void
bench_gauss(cub_work *w)
{
	static const double cs[] = { 10, 100, 1000 }, tols[] = { 1e-3, 1e-6, 1e-9 };
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	size_t i, j;

	printf("\npeaked Gaussian exp(-c^2 |x - w|^2) on [0,1]^2, w = (0.37, 0.61), "
		"relative tolerance:\n");
	printf("  %6s %6s %10s %10s %10s  | 3x3 seeded: %10s %10s\n", "c", "tol",
		"evals", "true err", "estimate", "evals", "true err");
	for (i = 0; i < sizeof cs / sizeof cs[0]; i++)
		for (j = 0; j < sizeof tols / sizeof tols[0]; j++) {
			gauss g = { cs[i], { 0.37, 0.61 } };
			cub_opts o = { 1, 0, tols[j], 50000000, NULL, 0 };
			cub_result plain, seeded;
			cub_rect grid[9];
			double exact = gauss_exact(&g), h = 6 / g.c;  /* tail erfc(6) ~ 2e-17 */
			double bx[4] = { 0, fmax(0, g.w[0] - h), fmin(1, g.w[0] + h), 1 };
			double by[4] = { 0, fmax(0, g.w[1] - h), fmin(1, g.w[1] + h), 1 };
			err_rec e;
			long n;

			if (cub_integrate(f_gauss, &g, &r, &o, w, &plain, &e) != ERR_OK)
				goto fail;
			n = cub_grid(bx, 4, by, 4, grid, 9);
			if (n < 0) {
				fprintf(stderr, "bench_cub: bad seed grid\n");
				exit(1);
			}
			o.initial = grid;
			o.n_initial = (size_t)n;
			if (cub_integrate(f_gauss, &g, &r, &o, w, &seeded, &e) != ERR_OK)
				goto fail;
			printf("  %6g %6g %10ld %10.2e %10.2e%s | %22ld %10.2e%s\n", g.c, tols[j],
				plain.evals, fabs(plain.val[0] - exact) / exact,
				plain.err[0] / exact, plain.status ? " BUDGET" : "",
				seeded.evals, fabs(seeded.val[0] - exact) / exact,
				seeded.status ? " BUDGET" : "");
			continue;
fail:
			err_print(stderr, "bench_cub", &e);
			exit(1);
		}
}

/* ---- nested integral ---------------------------------------------------- */

typedef struct nest {
	double c, x[2], inner_tol;
	cub_work *inner_work;
	long inner_evals;
} nest;

static int
f_inner(const double *u, void *ctx, unsigned fdim, double *fv, double *fe)
{
	const nest *n = ctx;
	double du = u[0] - n->x[0], dv = u[1] - n->x[1];

	(void)fdim; (void)fe;
	fv[0] = exp(-n->c * n->c * (du * du + dv * dv));
	return 0;
}

static int
f_outer(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	nest *n = ctx;
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	cub_opts o = { 1, 0, n->inner_tol, 1000000, NULL, 0 };
	cub_result res;
	err_rec e;
	int rc;

	(void)fdim;
	n->x[0] = x[0];
	n->x[1] = x[1];
	rc = cub_integrate(f_inner, n, &r, &o, n->inner_work, &res, &e);
	if (rc != ERR_OK)
		return rc;
	if (res.status != CUB_CONVERGED)
		return ERR_LIMIT;
	n->inner_evals += res.evals;
	fv[0] = res.val[0];
	fe[0] = res.err[0];
	return 0;
}

static void
bench_nested(void)
{
	static const double tols[] = { 1e-4, 1e-6, 1e-8 };
	cub_rect r = { { 0, 0 }, { 1, 1 } };
	cub_work outer_w, inner_w;
	size_t j;

	cub_work_init(&outer_w);
	cub_work_init(&inner_w);
	printf("\nnested: outer over [0,1]^2 of the inner integral over [0,1]^2 of "
		"exp(-c^2 |u - x|^2), c = 20, inner tol 0.1 x outer:\n");
	printf("  %6s %8s %10s %10s %10s %9s\n", "tol", "outer", "inner", "true err",
		"estimate", "ns/inner");
	for (j = 0; j < sizeof tols / sizeof tols[0]; j++) {
		nest n = { 20, { 0, 0 }, 0.1 * tols[j], &inner_w, 0 };
		cub_opts o = { 1, 0, tols[j], 10000000, NULL, 0 };
		cub_result res;
		err_rec e;
		double one = sqrt(PI) / n.c * erf(n.c) - (1 - exp(-n.c * n.c)) / (n.c * n.c);
		double exact = one * one, t0 = now(), t;
		int rc = cub_integrate(f_outer, &n, &r, &o, &outer_w, &res, &e);

		t = now() - t0;
		if (rc != ERR_OK) {
			fprintf(stderr, "bench_cub: nested integral failed (%d)\n", rc);
			exit(1);
		}
		printf("  %6g %8ld %10ld %10.2e %10.2e %9.1f%s\n", tols[j], res.evals,
			n.inner_evals, fabs(res.val[0] - exact) / exact, res.err[0] / exact,
			1e9 * t / (double)n.inner_evals, res.status ? " BUDGET" : "");
	}
	cub_work_free(&outer_w);
	cub_work_free(&inner_w);
}

/* ---- Genz's families beside Cubpack++ ----------------------------------- */

/*
 * Cubpack++ on the same draws and tolerances (doc/cubature.md: Cubpack++
 * as published, Integrate() on the unit square with absolute tolerance 0,
 * this relative tolerance and at most 1e7 evaluations, the integrand's
 * calls counted): evaluations summed over the ten draws, false
 * "converged" (success reported, true error above the tolerance) and
 * budget failures.
 */
static const long peer_cubpack[GENZ_N_FAMILY][GENZ_NTOL][3] = {
	{ { 71336, 0, 0 }, { 98568, 0, 0 }, { 149480, 0, 0 }, { 198172, 0, 0 }, { 241832, 0, 0 }, { 361934, 0, 0 }, { 538868, 0, 0 }, },   /* oscillatory */
	{ { 40330, 0, 0 }, { 57128, 0, 0 }, { 80142, 0, 0 }, { 110038, 0, 0 }, { 144078, 0, 0 }, { 189884, 0, 0 }, { 263958, 0, 0 }, },   /* product peak */
	{ { 9102, 0, 0 }, { 10730, 0, 0 }, { 18204, 0, 0 }, { 24346, 0, 0 }, { 29896, 0, 0 }, { 44252, 0, 0 }, { 59274, 0, 0 }, },   /* corner peak */
	{ { 16724, 0, 0 }, { 25826, 0, 0 }, { 37666, 0, 0 }, { 55352, 0, 0 }, { 81548, 0, 0 }, { 118030, 0, 0 }, { 166500, 0, 0 }, },   /* gaussian */
	{ { 52170, 0, 0 }, { 90650, 0, 0 }, { 151330, 0, 0 }, { 257594, 0, 0 }, { 526436, 1, 0 }, { 1327930, 1, 0 }, { 9141368, 1, 0 }, },   /* c0 */
	{ { 69560, 1, 0 }, { 98716, 1, 0 }, { 132460, 2, 0 }, { 169756, 2, 0 }, { 210752, 2, 0 }, { 259074, 2, 0 }, { 310504, 2, 0 }, },   /* discontinuous */
};

/* Returns the number of false "converged" of gonio's rule. */
static int
bench_genz(cub_work *w)
{
	uint64_t seed = GENZ_SEED;
	long tot[2][GENZ_N_FAMILY] = { { 0 } };
	int fam, t, d, all_false = 0, peer_false = 0;

	printf("\nGenz's six families on [0,1]^2, %d draws each, relative tolerance "
	    "10^-3 ... 10^-9, budget 1e7\n(evaluations summed over the draws / false "
	    "'converged' / budget spent; Cubpack++ measured once, doc/cubature.md):\n\n",
	    GENZ_DRAWS);
	printf("| family | tolerance | gonio | false | budget | Cubpack++ | false | "
	    "budget | gonio / Cubpack++ |\n|---|---|---|---|---|---|---|---|---|\n");
	for (fam = 0; fam < GENZ_N_FAMILY; fam++) {
		long ev[GENZ_NTOL] = { 0 };
		int fc[GENZ_NTOL] = { 0 }, bud[GENZ_NTOL] = { 0 };

		for (d = 0; d < GENZ_DRAWS; d++) {
			genz_case g;
			double exact;

			genz_draw(&seed, (enum genz_family)fam, &g);
			exact = genz_exact(&g);
			for (t = 0; t < GENZ_NTOL; t++) {
				double tol = pow(10.0, -3 - t);
				cub_rect r = { { 0, 0 }, { 1, 1 } };
				cub_opts o = { 1, 0, tol, 10000000, NULL, 0 };
				cub_result res;
				err_rec e;

				if (cub_integrate(genz_f, &g, &r, &o, w, &res, &e) != ERR_OK) {
					err_print(stderr, "bench_cub", &e);
					exit(1);
				}
				ev[t] += res.evals;
				if (res.status != CUB_CONVERGED)
					bud[t]++;
				else if (fabs(res.val[0] - exact) > tol * fabs(exact))
					fc[t]++;
			}
		}
		for (t = 0; t < GENZ_NTOL; t++) {
			const long *p = peer_cubpack[fam][t];

			printf("| %s | 1e-%d | %ld | %d | %d | %ld | %ld | %ld | %.2f |\n",
			    genz_name[fam], 3 + t, ev[t], fc[t], bud[t], p[0], p[1],
			    p[2], (double)ev[t] / (double)p[0]);
			tot[0][fam] += ev[t];
			tot[1][fam] += p[0];
			all_false += fc[t];
			peer_false += (int)p[1];
		}
	}
	printf("\n| family | gonio, all tolerances | Cubpack++ | gonio / Cubpack++ |\n"
	    "|---|---|---|---|\n");
	for (fam = 0; fam < GENZ_N_FAMILY; fam++)
		printf("| %s | %ld | %ld | %.2f |\n", genz_name[fam], tot[0][fam],
		    tot[1][fam], (double)tot[0][fam] / (double)tot[1][fam]);
	printf("\nfalse 'converged' in %d runs: gonio %d, Cubpack++ %d\n",
	    GENZ_N_FAMILY * GENZ_DRAWS * GENZ_NTOL, all_false, peer_false);
	return all_false;
}

int
main(void)
{
	cub_work w;

	cub_work_init(&w);
	bench_overhead(&w);
	bench_gauss(&w);
	bench_genz(&w);
	cub_work_free(&w);
	bench_nested();
	if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
		perror("bench_cub: stdout");
		return 2;
	}
	return 0;
}
