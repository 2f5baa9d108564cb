/*
 * bench_cal -- time one BRDF function of a .cal file per light sample.
 *
 * usage: bench_cal [file.cal [function]]
 * Default: tests/data/cal/lobe.cal (gauss), a Gaussian in the angle from
 * the mirror direction in the constructs of Radiance's aspecular.cal, so
 * that a fresh clone times what the committed table timed.  Prints
 * ns per call with the ray fixed (several light samples per ray, as a
 * renderer does), ns per ray (19 externals set, then one call), and the same
 * formula written in C for scale.  Each figure is the best of TRIALS runs:
 * on a shared machine the minimum is the reproducible statistic.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "base/num.h"
#include "cal/cal.h"

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double
c_aspec(const double *d, const double *n, const double *l, double sigma)
{
	double rdot = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
	double nl = l[0] * n[0] + l[1] * n[1] + l[2] * n[2];
	double c = 2 * nl * rdot + (l[0] * d[0] + l[1] * d[1] + l[2] * d[2]);
	double a = num_safe_acos(c);

	return exp(-0.5 * (a / sigma) * (a / sigma)) / (2 * NUM_PI * sigma * sigma);
}

#define NL 64
#define TRIALS 7

int
main(int argc, char **argv)
{
	static const double args[] = { 0.6, 0.15, 0.1, 0.08, 0.12 };
	const char *file = "tests/data/cal/lobe.cal", *fname = "gauss";
	double light[NL][4], d[3] = { 0.3, -0.2, -0.93 }, n[3] = { 0, 0, 1 };
	double t0, t1, best, sum = 0, ray_vals[19];
	int ext[19], fn, i, k, trial, reps = 5000;
	const char *const *names;
	static const char *ray_names[] = { "Dx", "Dy", "Dz", "Nx", "Ny", "Nz",
		"Px", "Py", "Pz", "Rdot", "NxP", "NyP", "NzP", "RdotP", "CrP", "CgP",
		"CbP", "T", "S" };
	cal_prog *p;
	cal_state *s;
	err_rec e;

	if (argc > 1) {
		file = argv[1];
		fname = argc > 2 ? argv[2] : "aspec";
	}
	v3_normalize((vec3 *)(void *)d);
	p = cal_prog_new(NULL, &e);
	if (p == NULL || cal_prog_add_ray_vars(p, &e) < 0 ||
	    cal_prog_load_file(p, file, &e) < 0 || cal_prog_link(p, &e) < 0 ||
	    (fn = cal_prog_function(p, fname, 4, &e)) < 0 ||
	    (s = cal_state_new(p, &e)) == NULL) {
		err_print(stderr, "bench_cal", &e);
		return 1;
	}
	names = ray_names;
	for (i = 0; i < 19; i++)
		ext[i] = cal_prog_external(p, names[i], &e);
	{
		double nx = n[0], ny = n[1], nz = n[2];
		double rdot = -(d[0] * nx + d[1] * ny + d[2] * nz);
		double v[19] = { d[0], d[1], d[2], nx, ny, nz, 0, 0, 0, rdot,
			nx, ny, nz, rdot, 0.6, 0.15, 0.1, 1, 1 };

		memcpy(ray_vals, v, sizeof v);
	}
	for (i = 0; i < 19; i++)
		cal_state_set(s, ext[i], ray_vals[i]);
	cal_state_set_args(s, args, 5);
	for (k = 0; k < NL; k++) {
		double th = (k % 8) * 0.18, ph = (k / 8) * 0.8;

		light[k][0] = sin(th) * cos(ph) - 0.3;
		light[k][1] = sin(th) * sin(ph) + 0.2;
		light[k][2] = cos(th);
		v3_normalize((vec3 *)(void *)light[k]);
		light[k][3] = 1e-3;
	}

	/* warm up, check it evaluates */
	for (k = 0; k < NL; k++) {
		double v;

		if (cal_call(s, fn, light[k], 4, &v, &e) < 0) {
			err_print(stderr, "bench_cal", &e);
			return 1;
		}
		sum += v;
	}
	best = 1e30;
	for (trial = 0; trial < TRIALS; trial++) {
		t0 = now();
		for (i = 0; i < reps; i++)
			for (k = 0; k < NL; k++) {
				double v;

				cal_call(s, fn, light[k], 4, &v, &e);
				sum += v;
			}
		t1 = now();
		best = fmin(best, t1 - t0);
	}
	printf("%s %s: %.1f ns per call (ray fixed)\n", file, fname,
		best * 1e9 / ((double)reps * NL));

	best = 1e30;
	for (trial = 0; trial < TRIALS; trial++) {
		t0 = now();
		for (i = 0; i < reps; i++)
			for (k = 0; k < NL; k++) {
				double v;
				int j;

				for (j = 0; j < 19; j++)
					cal_state_set(s, ext[j], ray_vals[j]);
				cal_call(s, fn, light[k], 4, &v, &e);
				sum += v;
			}
		t1 = now();
		best = fmin(best, t1 - t0);
	}
	printf("%s %s: %.1f ns per ray (19 externals set + 1 call)\n", file, fname,
		best * 1e9 / ((double)reps * NL));

	best = 1e30;
	for (trial = 0; trial < TRIALS; trial++) {
		t0 = now();
		for (i = 0; i < reps; i++)
			for (k = 0; k < NL; k++) {
				volatile double sigma = 0.12;

				sum += c_aspec(d, n, light[k], sigma);
			}
		t1 = now();
		best = fmin(best, t1 - t0);
	}
	printf("same formula in C: %.1f ns per call\n",
		best * 1e9 / ((double)reps * NL));
	printf("(checksum %.6g)\n", sum);
	cal_state_free(s);
	cal_prog_free(p);
	return 0;
}
