/*
 * Tests of the goniochromatic-colour module (flop_; the reader is tested
 * in test_flop_read.c): the interpolants against closed forms, hold-out
 * errors against numbers computed elsewhere for the shipped paint data,
 * the flop index, and the base-coat BRDF against geometry and the perfect
 * diffuser.
 */
#include "testutil.h"
#include "testutil_paints.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "base/num.h"
#include "colour/flop.h"
#include "colour/lab.h"

/* Read text as file "t.csv" into set; returns the status. */
static int
read_text(const char *text, int flags, flop_set *set, err_rec *e)
{
	FILE *fp = fmemopen((void *)(size_t)text, strlen(text), "r");
	int rc;

	assert_non_null(fp);
	rc = flop_read(fp, "t.csv", flags, set, e);
	fclose(fp);
	return rc;
}

/* ---- interpolants ------------------------------------------------------------- */

/* Lagrange form through three points: independent of the normal equations. */
static double
lagrange(const double *u, const double *y, double x)
{
	return y[0] * (x - u[1]) * (x - u[2]) / ((u[0] - u[1]) * (u[0] - u[2]))
		+ y[1] * (x - u[0]) * (x - u[2]) / ((u[1] - u[0]) * (u[1] - u[2]))
		+ y[2] * (x - u[0]) * (x - u[1]) / ((u[2] - u[0]) * (u[2] - u[1]));
}

static void
test_polyfit_exact(void **state)
{
	const double u[3] = { 15, 45, 110 }, y[3] = { 108.56, 40.91, 8.72 };
	const double lu[3] = { log(15), log(45), log(110) };
	double c[3], x;

	(void)state;
	assert_int_equal(flop_polyfit(u, y, 3, c), ERR_OK);
	for (x = 0; x <= 130; x += 6.5)
		assert_close(c[0] + c[1] * x + c[2] * x * x, lagrange(u, y, x),
			1e-10, 1e-12);
	assert_int_equal(flop_polyfit(lu, y, 3, c), ERR_OK);
	for (x = 2.0; x <= 5.0; x += 0.25)
		assert_close(c[0] + c[1] * x + c[2] * x * x, lagrange(lu, y, x),
			1e-10, 1e-12);
	/* degenerate: two distinct abscissae */
	assert_int_equal(flop_polyfit((const double[]){ 1, 1, 2, 2 },
		(const double[]){ 0, 1, 2, 3 }, 4, c), ERR_INPUT);
	assert_int_equal(flop_polyfit(u, y, 2, c), ERR_INPUT);
}

static double
det3(double m[3][3])
{
	return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
		- m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
		+ m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Least squares against Cramer's rule on the raw normal equations. */
static void
test_polyfit_least_squares(void **state)
{
	const double u[6] = { 15, 25, 45, 75, 110, 60 };
	const double y[6] = { 108.56, 77.08, 40.91, 20.25, 8.72, 31.0 };
	double s[5] = { 0 }, t[3] = { 0 }, n[3][3], c[3], r[3] = { 0 };
	int i, j, k;

	(void)state;
	for (i = 0; i < 6; i++) {
		for (k = 0; k < 5; k++)
			s[k] += pow(u[i], k);
		for (k = 0; k < 3; k++)
			t[k] += y[i] * pow(u[i], k);
	}
	assert_int_equal(flop_polyfit(u, y, 6, c), ERR_OK);
	for (k = 0; k < 3; k++) {
		double m[3][3], d;

		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				n[i][j] = m[i][j] = s[i + j];
		d = det3(n);
		for (i = 0; i < 3; i++)
			m[i][k] = t[i];
		assert_close(c[k], det3(m) / d, 1e-9, 1e-7);
	}
	/* the residual is orthogonal to 1, u, u^2 */
	for (i = 0; i < 6; i++) {
		double res = y[i] - (c[0] + c[1] * u[i] + c[2] * u[i] * u[i]);

		for (k = 0; k < 3; k++)
			r[k] += res * pow(u[i], k) / pow(110.0, k);
	}
	for (k = 0; k < 3; k++)
		assert_close(r[k], 0, 1e-9, 0);
}

/* A sample with L* = 100 - 2 g + 0.0125 g^2 (minimum at 80) and a* rising
 * like -(g - 60)^2 (maximum at 60). */
static void
synthetic_sample(flop_sample *s, const double *angles, int n)
{
	int i;

	memset(s, 0, sizeof *s);
	strcpy(s->name, "synthetic");
	strcpy(s->file, "mem");
	s->line = 7;
	s->illumination = 45;
	s->n = n;
	for (i = 0; i < n; i++) {
		double g = angles[i];

		s->r[i].aspecular = g;
		s->r[i].lab[0] = 100 - 2 * g + 0.0125 * g * g;
		s->r[i].lab[1] = -0.01 * (g - 60) * (g - 60);
		s->r[i].lab[2] = 5 + 0.1 * g;
		s->r[i].line = 7 + i;
	}
}

static void
test_fit_exact_and_hold(void **state)
{
	const double angles[] = { -15, 15, 25, 45, 75, 110 };
	flop_sample s;
	flop_curve c, raw;
	double lab[3], prev[3];
	err_rec e;
	int i;

	(void)state;
	synthetic_sample(&s, angles, 6);
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD,
		(const double[]){ 110, 15, 45 }, 3, &c, &e), ERR_OK);
	assert_close(c.lo, 15, 0, 0);
	assert_close(c.hi, 110, 0, 0);
	/* the data are quadratics: the coefficients come back exactly */
	assert_close(c.coef[0][0], 100, 1e-10, 0);
	assert_close(c.coef[0][1], -2, 1e-12, 0);
	assert_close(c.coef[0][2], 0.0125, 1e-14, 0);
	assert_close(c.coef[2][1], 0.1, 1e-12, 0);
	/* stationary points -c1/(2 c2) */
	assert_int_equal(c.held[0], 1);
	assert_close(c.hold[0], 80, 1e-9, 0);
	assert_int_equal(c.held[1], 1);
	assert_close(c.hold[1], 60, 1e-9, 0);
	assert_int_equal(c.held[2], 0);
	/* through the fit points; held beyond the stationary point */
	flop_eval(&c, 45, lab);
	assert_close(lab[0], s.r[3].lab[0], 1e-10, 0);
	flop_eval(&c, 100, lab);
	assert_close(lab[0], 100 - 2 * 80 + 0.0125 * 6400, 1e-10, 0);
	assert_close(lab[1], 0, 1e-10, 0);
	assert_close(lab[2], 15, 1e-10, 0);
	/* clamped to the fitted range */
	flop_eval(&c, 0, lab);
	flop_eval(&c, 15, prev);
	assert_close(lab[0], prev[0], 0, 0);
	/* monotone in every channel, sampled densely */
	flop_eval(&c, 0, prev);
	for (i = 1; i <= 2000; i++) {
		double g = 140.0 * i / 2000;

		flop_eval(&c, g, lab);
		assert_true(lab[0] <= prev[0] + 1e-12);   /* falls, then holds */
		assert_true(lab[1] >= prev[1] - 1e-12);   /* rises, then holds */
		assert_true(lab[2] >= prev[2] - 1e-12);
		memcpy(prev, lab, sizeof prev);
	}
	/* without the clamp the polynomial turns back up */
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_NONE,
		(const double[]){ 15, 45, 110 }, 3, &raw, &e), ERR_OK);
	assert_int_equal(raw.held[0], 0);
	flop_eval(&raw, 110, lab);
	assert_close(lab[0], s.r[5].lab[0], 1e-10, 0);
	flop_eval(&raw, 80, prev);
	assert_true(lab[0] > prev[0] + 10);
	/* all positive angles: least squares, exact here, rms 0 */
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(c.nfit, 5);
	assert_close(c.rms[0], 0, 1e-10, 0);
	assert_close(c.coef[0][2], 0.0125, 1e-13, 0);
}

static void
test_fit_errors(void **state)
{
	const double angles[] = { -15, 15, 45, 110 };
	flop_sample s;
	flop_curve c;
	err_rec e;

	(void)state;
	synthetic_sample(&s, angles, 4);
	err_clear(&e);
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD,
		(const double[]){ 15, 25, 110 }, 3, &c, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "no reading at aspecular angle 25"));
	assert_string_equal(e.file, "mem");
	assert_int_equal(e.line, 7);
	assert_int_equal(flop_fit(&s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD,
		(const double[]){ -15, 45, 110 }, 3, &c, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "only positive"));
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD,
		(const double[]){ 15, 45, 15 }, 3, &c, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "twice"));
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD,
		(const double[]){ 15, 45 }, 2, &c, &e), ERR_INPUT);
	/* -15 does not count: two positive angles are not enough */
	s.n = 3;
	assert_int_equal(flop_fit(&s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "2 positive aspecular angles"));
}

static void
test_kind_names(void **state)
{
	enum flop_kind k;
	err_rec e;

	(void)state;
	assert_int_equal(flop_kind_lookup("lngamma", &k, &e), ERR_OK);
	assert_int_equal(k, FLOP_LNGAMMA);
	assert_string_equal(flop_kind_name(k), "lngamma");
	assert_int_equal(flop_kind_lookup("QUAD", &k, &e), ERR_OK);
	assert_int_equal(k, FLOP_QUAD);
	assert_int_equal(flop_kind_lookup("cubic", &k, &e), ERR_INPUT);
	assert_close(flop_variable(FLOP_LNGAMMA, exp(1.0)), 1.0, 1e-15, 0);
}

/*
 * standards.md §5: fitted on 15/45/110, the quadratic in gamma misses 25
 * and 75 by a mean Delta E*ab of 5.7 and 10.2, the quadratic in ln gamma by
 * 1.8 and 1.1 (means over the 16 effect paints; white-paint, a solid
 * colour, is left out of the quoted means).  These are the plain
 * polynomials; the quadratic in gamma is unaffected by the hold at 25 and
 * 75 (its stationary points all lie beyond 75).
 */
static void
test_holdout_oracle(void **state)
{
	static const struct {
		enum flop_kind kind;
		enum flop_clamp clamp;
		double mean25, mean75;
	} cases[] = {
		{ FLOP_QUAD, FLOP_CLAMP_NONE, 5.7, 10.2 },
		{ FLOP_QUAD, FLOP_CLAMP_HOLD, 5.7, 10.2 },
		{ FLOP_LNGAMMA, FLOP_CLAMP_NONE, 1.8, 1.1 },
	};
	const double fit[3] = { 15, 45, 110 };
	flop_set set;
	size_t c;
	int i, j;

	(void)state;
	test_read_paints(&set);
	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		double sum25 = 0, sum75 = 0;
		int n = 0;

		for (i = 0; i < set.n; i++) {
			flop_curve curve;
			flop_holdout h;
			err_rec e;

			if (strcmp(set.s[i].name, "white-paint") == 0)
				continue;
			assert_int_equal(flop_fit(&set.s[i], cases[c].kind,
				cases[c].clamp, fit, 3, &curve, &e), ERR_OK);
			flop_holdout_eval(&set.s[i], &curve, &h);
			/* -15 is not scored: 25 and 75 remain */
			assert_int_equal(h.n, 2);
			assert_close(h.angle[0], 25, 0, 0);
			assert_close(h.angle[1], 75, 0, 0);
			assert_close(h.mean76, 0.5 * (h.de76[0] + h.de76[1]), 1e-12, 0);
			for (j = 0; j < 2; j++)
				assert_true(h.de00[j] > 0 && h.de00[j] <= h.max00);
			assert_close(h.mean00, 0.5 * (h.de00[0] + h.de00[1]), 1e-12, 0);
			sum25 += h.de76[0];
			sum75 += h.de76[1];
			n++;
		}
		assert_int_equal(n, 16);
		assert_close(sum25 / n, cases[c].mean25, 0.05, 0);
		assert_close(sum75 / n, cases[c].mean75, 0.05, 0);
	}
	flop_set_free(&set);
}

/* The hold keeps every paint's curve monotone (sampled densely). */
static void
test_paints_monotone(void **state)
{
	const double fit[3] = { 15, 45, 110 };
	flop_set set;
	int i, k, kind;

	(void)state;
	test_read_paints(&set);
	for (i = 0; i < set.n; i++)
		for (kind = 0; kind < 2; kind++) {
			flop_curve c;
			err_rec e;
			double prev[3], lab[3];
			int dir[3] = { 0, 0, 0 }, j;

			assert_int_equal(flop_fit(&set.s[i], (enum flop_kind)kind,
				FLOP_CLAMP_HOLD, fit, 3, &c, &e), ERR_OK);
			flop_eval(&c, 15, prev);
			for (j = 1; j <= 1000; j++) {
				flop_eval(&c, 15 + 95.0 * j / 1000, lab);
				for (k = 0; k < 3; k++) {
					double d = lab[k] - prev[k];
					int sgn = (d > 1e-12) - (d < -1e-12);

					if (sgn != 0 && dir[k] != 0 && sgn != dir[k])
						fail_msg("%s %s channel %d not monotone",
							set.s[i].name, flop_kind_name(c.kind), k);
					if (sgn != 0)
						dir[k] = sgn;
				}
				memcpy(prev, lab, sizeof prev);
			}
		}
	flop_set_free(&set);
}

/* ---- flop index ----------------------------------------------------------------- */

static void
test_flop_index(void **state)
{
	double fi, fi2;
	err_rec e;

	(void)state;
	/* by hand (bc -l): 2.69 * e(1.11*l(80)) / e(0.86*l(50)) */
	assert_int_equal(flop_index(100, 50, 20, &fi, &e), ERR_OK);
	assert_close(fi, 12.052245286794607, 1e-12, 0);
	/* unit difference and unit face lightness: FI = 2.69 */
	assert_int_equal(flop_index(16, 1, 15, &fi, &e), ERR_OK);
	assert_close(fi, 2.69, 1e-15, 0);
	/* solid colour: no flop */
	assert_int_equal(flop_index(40, 40, 40, &fi, &e), ERR_OK);
	assert_close(fi, 0, 0, 0);
	/* reverse flop: odd extension */
	assert_int_equal(flop_index(20, 50, 100, &fi2, &e), ERR_OK);
	assert_close(fi2, -12.052245286794607, 1e-12, 0);
	assert_int_equal(flop_index(100, 0, 20, &fi, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "L*45"));
}

static void
test_sample_index(void **state)
{
	const double fit[3] = { 15, 45, 110 };
	flop_set set;
	flop_curve c;
	double fi;
	int measured;
	err_rec e;
	flop_sample s;

	(void)state;
	test_read_paints(&set);
	/* silver-metallic-paint: L* 108.56, 40.91, 8.72; by hand with bc -l */
	assert_string_equal(set.s[0].name, "silver-metallic-paint");
	assert_int_equal(flop_sample_index(&set.s[0], NULL, &fi, &measured, &e),
		ERR_OK);
	assert_int_equal(measured, 1);
	assert_close(fi, 18.315003370745773, 1e-12, 0);
	/* without the 110 reading: from the curve through 15/45/110 */
	assert_int_equal(flop_fit(&set.s[0], FLOP_QUAD, FLOP_CLAMP_NONE, fit, 3,
		&c, &e), ERR_OK);
	s = set.s[0];
	s.n--;          /* drop the 110 reading (the last) */
	assert_int_equal(flop_sample_index(&s, NULL, &fi, &measured, &e), ERR_INPUT);
	assert_int_equal(flop_sample_index(&s, &c, &fi, &measured, &e), ERR_OK);
	assert_int_equal(measured, 0);
	assert_close(fi, 18.315003370745773, 1e-9, 0);
	flop_set_free(&set);
}

/* ---- base-coat BRDF --------------------------------------------------------------- */

static void
test_aspect_angle(void **state)
{
	const vec3 n = v3(0, 0, 1);
	int ti, tv, pv;

	(void)state;
	/* in plane: light at -theta_i (source side), detector at theta_v; the
	 * aspect angle is |theta_i - theta_v| (standards.md §1: a receptor at
	 * aspecular gamma sits at theta_i - gamma) */
	for (ti = 5; ti < 90; ti += 10)
		for (tv = -85; tv < 90; tv += 10) {
			vec3 l = v3(-sin(ti * NUM_DEGREE), 0, cos(ti * NUM_DEGREE));
			vec3 v = v3(sin(tv * NUM_DEGREE), 0, cos(tv * NUM_DEGREE));

			assert_close(acos(flop_aspect_cos(n, l, v)) / NUM_DEGREE,
				fabs((double)ti - tv), 1e-6, 0);
		}
	/* out of plane: the angle between v and the mirror image of l */
	for (ti = 0; ti < 90; ti += 15)
		for (tv = 0; tv < 90; tv += 15)
			for (pv = 0; pv < 360; pv += 30) {
				vec3 l = dir_polar(ti, 180), v = dir_polar(tv, pv);
				vec3 m = v3(-l.x, -l.y, l.z);   /* mirror about +z */

				assert_close(flop_aspect_cos(n, l, v), v3_dot(m, v),
					1e-14, 0);
			}
}

static void
solid_sample(flop_sample *s, double l, double a, double b)
{
	const double angles[3] = { 15, 45, 110 };
	int i;

	synthetic_sample(s, angles, 3);
	for (i = 0; i < 3; i++) {
		s->r[i].lab[0] = l;
		s->r[i].lab[1] = a;
		s->r[i].lab[2] = b;
	}
}

static void
test_base_white_diffuser(void **state)
{
	static const char *const whites[] = { "d65/2", "d65/10", "d50/2" };
	static const char *const prims[] = { "srgb", "radiance" };
	flop_sample s;
	size_t w, p;
	int norm, kind, ti, tv, pv;

	(void)state;
	solid_sample(&s, 100, 0, 0);
	for (w = 0; w < 3; w++)
		for (p = 0; p < 2; p++)
			for (norm = 0; norm < 2; norm++)
				for (kind = 0; kind < 2; kind++) {
					lab_space sp;
					flop_curve c;
					flop_base b;
					err_rec e;

					assert_int_equal(lab_space_init(&sp, whites[w], prims[p],
						&e), ERR_OK);
					assert_int_equal(flop_fit(&s, (enum flop_kind)kind,
						FLOP_CLAMP_HOLD, NULL, 0, &c, &e), ERR_OK);
					assert_int_equal(flop_base_init(&b, &c, &sp,
						(enum flop_norm)norm, &e), ERR_OK);
					assert_close(b.cmax, 1.0, 1e-12, 0);
					assert_close(b.clamped, 0, 0, 0);
					for (ti = 0; ti < 90; ti += 20)
						for (tv = 0; tv < 90; tv += 20)
							for (pv = 0; pv < 360; pv += 45) {
								double rho[3];
								int k;

								flop_base_eval(&b, dir_polar(ti, 180),
									dir_polar(tv, pv), rho);
								for (k = 0; k < 3; k++)
									assert_close(rho[k], 1 / NUM_PI,
										1e-12, 0);
							}
				}
}

static void
test_base_norms_and_range(void **state)
{
	const double angles[] = { 15, 25, 45, 75, 110 };
	lab_space sp;
	flop_sample s;
	flop_curve c;
	flop_base peak, white;
	double rho[3], rho2[3], peak_rho = 0;
	err_rec e;
	int i, k;

	(void)state;
	assert_int_equal(lab_space_init(&sp, "d65/2", "srgb", &e), ERR_OK);
	/* a mid grey: reflectance factor 0.1841865 (standards.md §6) */
	solid_sample(&s, 50, 0, 0);
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(&white, &c, &sp, FLOP_NORM_WHITE, &e), ERR_OK);
	assert_int_equal(flop_base_init(&peak, &c, &sp, FLOP_NORM_PEAK, &e), ERR_OK);
	flop_base_at(&white, 30, rho);
	flop_base_at(&peak, 30, rho2);
	for (k = 0; k < 3; k++) {
		assert_close(rho[k], 0.1841865 / NUM_PI, 1e-8, 0);
		assert_close(rho2[k], 1 / NUM_PI, 1e-12, 0);
	}
	/* a flop: peak normalisation puts the brightest channel at 1/pi */
	synthetic_sample(&s, angles, 5);
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(&peak, &c, &sp, FLOP_NORM_PEAK, &e), ERR_OK);
	for (i = 0; i <= 500; i++) {
		flop_base_at(&peak, 180.0 * i / 500, rho);
		for (k = 0; k < 3; k++) {
			assert_true(rho[k] >= 0);
			peak_rho = fmax(peak_rho, rho[k]);
		}
	}
	assert_close(peak_rho, 1 / NUM_PI, 1e-6, 0);
	/* beyond the fitted range the ends are held */
	flop_base_at(&peak, 0, rho);
	flop_base_at(&peak, 15, rho2);
	assert_memory_equal(rho, rho2, sizeof rho);
	flop_base_at(&peak, 170, rho);
	flop_base_at(&peak, 110, rho2);
	assert_memory_equal(rho, rho2, sizeof rho);
	/* below the horizon: nothing */
	flop_base_eval(&peak, v3(0, 0.6, -0.8), v3(0, 0, 1), rho);
	assert_close(rho[0] + rho[1] + rho[2], 0, 0, 0);
	flop_base_eval(&peak, v3(0, 0, 1), v3(0.6, 0, -0.8), rho);
	assert_close(rho[0] + rho[1] + rho[2], 0, 0, 0);
	/* black paint cannot be peak-normalised, but has a white-normalised BRDF */
	solid_sample(&s, 0, 0, 0);
	assert_int_equal(flop_fit(&s, FLOP_QUAD, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(&peak, &c, &sp, FLOP_NORM_PEAK, &e), ERR_INPUT);
	assert_int_equal(flop_base_init(&white, &c, &sp, FLOP_NORM_WHITE, &e), ERR_OK);
}

static void
test_base_gamut_clamp(void **state)
{
	lab_space sp;
	flop_sample s;
	flop_curve c;
	flop_base b;
	double rgb[3], rho[3];
	err_rec e;

	(void)state;
	assert_int_equal(lab_space_init(&sp, "d65/2", "srgb", &e), ERR_OK);
	/* a green beyond sRGB: red comes out negative */
	solid_sample(&s, 60, -100, 60);
	lab_to_rgb(&sp, s.r[0].lab, rgb);
	assert_true(rgb[0] < 0);
	assert_int_equal(flop_fit(&s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(&b, &c, &sp, FLOP_NORM_WHITE, &e), ERR_OK);
	assert_close(b.clamped, 1.0, 0, 0);
	assert_close(b.rgb_min, rgb[0], 1e-9, 0);
	flop_base_at(&b, 40, rho);
	assert_close(rho[0], 0, 0, 0);
	assert_close(rho[1], rgb[1] / NUM_PI, 1e-9, 0);
	/* inside the gamut: nothing clamped */
	solid_sample(&s, 60, 10, 10);
	assert_int_equal(flop_fit(&s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD, NULL, 0, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(&b, &c, &sp, FLOP_NORM_WHITE, &e), ERR_OK);
	assert_close(b.clamped, 0, 0, 0);
	assert_close(b.rgb_min, 0, 0, 0);
}


/* ---- the default interpolant: shape-preserving cubic in ln gamma ------------- */

/* Closed forms: a straight line in u is reproduced exactly (every slope is
 * the line's); with equal spacing an interior slope is the harmonic mean
 * of its neighbouring secants, 0 at a turn; the curve is C1 at the knots
 * (one-sided difference quotients agree with the slope). */
static void
test_pchip_closed_forms(void **state)
{
	const double u[5] = { 0, 1, 2, 3, 4 }, line[5] = { 3, 1, -1, -3, -5 };
	const double y[5] = { 10, 6, 4, 5, 5 };
	double d[5], x;
	int i;

	(void)state;
	flop_pchip_slopes(u, line, 5, d);
	for (i = 0; i < 5; i++)
		assert_close(d[i], -2, 1e-15, 0);
	for (x = -1; x <= 5; x += 0.013)
		assert_close(flop_pchip_eval(u, line, d, 5, x),
			x < 0 ? 3 : x > 4 ? -5 : 3 - 2 * x, 1e-13, 0);
	flop_pchip_slopes(u, y, 5, d);
	assert_close(d[1], 2 / (1 / -4.0 + 1 / -2.0), 1e-15, 0);
	assert_close(d[2], 0, 0, 0);        /* 6 -> 4 -> 5 turns */
	assert_close(d[3], 0, 0, 0);        /* 4 -> 5 -> 5 is flat after */
	/* three-point end slope ((2 h0 + h1) del0 - h0 del1) / (h0 + h1) */
	assert_close(d[0], (3 * -4.0 - -2.0) / 2, 1e-15, 0);
	for (i = 0; i < 5; i++) {
		double h = 1e-6;

		assert_close(flop_pchip_eval(u, y, d, 5, u[i]), y[i], 1e-15, 0);
		if (i > 0)
			assert_close((y[i] - flop_pchip_eval(u, y, d, 5, u[i] - h)) / h,
				d[i], 1e-4, 0);
		if (i < 4)
			assert_close((flop_pchip_eval(u, y, d, 5, u[i] + h) - y[i]) / h,
				d[i], 1e-4, 0);
	}
	/* no overshoot: each segment stays between its end values */
	for (x = 0; x <= 4; x += 0.001) {
		int k = x >= 4 ? 3 : (int)x;
		double v = flop_pchip_eval(u, y, d, 5, x);

		assert_true(v >= fmin(y[k], y[k + 1]) - 1e-12 &&
			v <= fmax(y[k], y[k + 1]) + 1e-12);
	}
}

/*
 * The default fit (pchip at every positive angle) keeps its promises on
 * every shipped paint: it passes through every fitted reading (the
 * green-metallic-paint's L* 17.04 at 110 included, which the paper's hold
 * moves to 7.07), and between neighbouring readings it stays between them.
 */
static void
test_default_exact_on_paints(void **state)
{
	flop_set set;
	err_rec e;
	int i, j, k, checked = 0;

	(void)state;
	test_read_paints(&set);
	for (i = 0; i < set.n; i++) {
		const flop_sample *s = &set.s[i];
		flop_curve c, q;
		double lab[3], g;

		assert_int_equal(flop_fit(s, FLOP_PCHIP, FLOP_CLAMP_HOLD, NULL, 0, &c,
			&e), ERR_OK);
		assert_int_equal(c.nfit, 5);
		for (j = 0; j < s->n; j++) {
			if (!(s->r[j].aspecular > 0))
				continue;
			flop_eval(&c, s->r[j].aspecular, lab);
			for (k = 0; k < 3; k++)
				assert_close(lab[k], s->r[j].lab[k], 1e-9, 0);
			checked++;
		}
		for (j = 0; j + 1 < c.nfit; j++)
			for (g = c.fit[j]; g <= c.fit[j + 1]; g += 0.05) {
				flop_eval(&c, g, lab);
				for (k = 0; k < 3; k++)
					assert_true(lab[k] >= fmin(c.knot_y[k][j],
						c.knot_y[k][j + 1]) - 1e-9 && lab[k] <=
						fmax(c.knot_y[k][j], c.knot_y[k][j + 1]) + 1e-9);
			}
		if (strcmp(s->name, "green-metallic-paint") == 0) {
			flop_eval(&c, 110, lab);
			assert_close(lab[0], 17.04, 1e-9, 0);
			/* the paper's hold: 7.07 */
			assert_int_equal(flop_fit(s, FLOP_QUAD, FLOP_CLAMP_HOLD,
				(const double[]){ 15, 45, 110 }, 3, &q, &e), ERR_OK);
			flop_eval(&q, 110, lab);
			assert_close(lab[0], 7.07, 0.005, 0);
		}
	}
	assert_int_equal(checked, 17 * 5);
	flop_set_free(&set);
}

/* A 15 degree illumination set (positive angles 15, 45, 80, no 110): the
 * default fit works; leave one out scores 45 by the line in ln gamma
 * through 15 and 80, which the quadratics cannot fit. */
static void
test_default_fifteen_degree_set(void **state)
{
	const char *text = "sample,illum,aspecular,L,a,b\n"
		"s,15,-45,120,1,2\ns,15,-30,110,1,2\ns,15,-15,100,1,2\n"
		"s,15,15,80,1,2\ns,15,45,40,1,3\ns,15,80,20,1,4\n";
	flop_set set;
	flop_curve c;
	flop_holdout h;
	err_rec e;
	double lab[3], want;

	(void)state;
	err_clear(&e);
	flop_set_init(&set);
	assert_int_equal(read_text(text, 0, &set, &e), ERR_OK);
	assert_int_equal(flop_fit(&set.s[0], FLOP_PCHIP, FLOP_CLAMP_HOLD, NULL, 0,
		&c, &e), ERR_OK);
	assert_int_equal(c.nfit, 3);
	flop_eval(&c, 80, lab);
	assert_close(lab[0], 20, 1e-12, 0);
	flop_holdout_loo(&set.s[0], FLOP_PCHIP, FLOP_CLAMP_HOLD, &h);
	assert_int_equal(h.n, 1);
	assert_close(h.angle[0], 45, 0, 0);
	want = 80 + (20 - 80) * log(45 / 15.0) / log(80 / 15.0);
	assert_close(h.de76[0], sqrt(num_sq(want - 40) + num_sq(3 - (2 +
		2 * log(3.0) / log(80 / 15.0)))), 1e-9, 0);
	flop_holdout_loo(&set.s[0], FLOP_QUAD, FLOP_CLAMP_HOLD, &h);
	assert_int_equal(h.n, 0);
	flop_set_free(&set);
}

/* ---- the default interpolant against the paper's, by hold-out ---------------- */

/* xorshift64*: a fixed sequence, so the synthetic sets are the same on
 * every run */
static double
rng_uniform(unsigned long long *x)
{
	*x ^= *x >> 12;
	*x ^= *x << 25;
	*x ^= *x >> 27;
	return (double)((*x * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static double
rng_gauss(unsigned long long *x)
{
	double u = rng_uniform(x), v = rng_uniform(x);

	return sqrt(-2 * log(u + 1e-300)) * cos(2 * NUM_PI * v);
}

/*
 * An instrument-like set: the reflectance factor of each sRGB channel is
 * a diffuse floor plus a flake lobe falling with the aspecular angle,
 * R_k = d_k + s_k exp(-(g/w)^p) (1 + c cos(g/50 + phi_k)) (the cosine
 * shifts the hue with angle as an interference pigment does), read at the
 * BYK angles 15 25 45 75 110 and rounded to 0.01 after instrument noise of
 * 0.1 (L*) and 0.08 (a*, b*) standard deviation.
 */
static void
synthetic_paint(unsigned long long *rng, const lab_space *sp, flop_sample *s)
{
	static const double at[5] = { 15, 25, 45, 75, 110 };
	double d[3], sc[3], phi[3], w, p, c, base;
	int i, k;

	memset(s, 0, sizeof *s);
	strcpy(s->name, "syn");
	strcpy(s->file, "synthetic");
	s->illumination = 45;
	w = 8 + 35 * rng_uniform(rng);
	p = 0.8 + 1.2 * rng_uniform(rng);
	c = rng_uniform(rng) < 0.3 ? 0.4 * rng_uniform(rng) : 0;
	base = 0.01 + 0.25 * rng_uniform(rng);
	for (k = 0; k < 3; k++) {
		d[k] = base * (0.3 + 0.7 * rng_uniform(rng));
		sc[k] = 0.3 + 1.4 * rng_uniform(rng);
		phi[k] = 2 * NUM_PI * rng_uniform(rng);
	}
	s->n = 5;
	for (i = 0; i < 5; i++) {
		double rgb[3];

		for (k = 0; k < 3; k++)
			rgb[k] = d[k] + sc[k] * exp(-pow(at[i] / w, p)) *
				(1 + c * cos(at[i] / 50 + phi[k]));
		s->r[i].aspecular = at[i];
		lab_from_rgb(sp, rgb, s->r[i].lab);
		for (k = 0; k < 3; k++)
			s->r[i].lab[k] = round(100 * (s->r[i].lab[k] +
				(k == 0 ? 0.1 : 0.08) * rng_gauss(rng))) / 100;
	}
}

/* Hold-out errors of one interpolant over a set of samples, pooled. */
struct pool {
	double de00[4096], de76[4096];
	int n;
};

static void
pool_add(struct pool *p, const flop_holdout *h)
{
	int j;

	for (j = 0; j < h->n && p->n < 4096; j++, p->n++) {
		p->de00[p->n] = h->de00[j];
		p->de76[p->n] = h->de76[j];
	}
}

static void
pool_stats(const struct pool *p, double st[6])
{
	assert_int_equal(flop_stats(p->de00, p->n, &st[0], &st[1], &st[2]),
		ERR_OK);
	assert_int_equal(flop_stats(p->de76, p->n, &st[3], &st[4], &st[5]),
		ERR_OK);
}

/*
 * Both hold-out schemes, on the shipped paints and on 300 synthetic sets:
 * fitted at 15/45/110 predicting 25 and 75 (the paper's angles), and leave
 * one out over the interior positive angles (fitted on the other four).
 * The default (pchip) must have lower mean, p95 and maximum Delta E00
 * than the paper's quadratic with its hold under both schemes, on both
 * data.  The figures are printed.
 */
static void
test_holdout_default_beats_paper(void **state)
{
	static const double fit3[3] = { 15, 45, 110 };
	static const enum flop_kind kinds[3] = { FLOP_PCHIP, FLOP_QUAD,
		FLOP_LNGAMMA };
	static struct pool pools[2][2][3];      /* data, scheme, kind */
	unsigned long long rng = 0x9e3779b97f4a7c15ULL;
	lab_space sp;
	flop_set set;
	err_rec e;
	int d, i, k, sc, n;

	(void)state;
	err_clear(&e);
	memset(pools, 0, sizeof pools);
	assert_int_equal(lab_space_init(&sp, "d65/10", "srgb", &e), ERR_OK);
	test_read_paints(&set);
	for (d = 0; d < 2; d++) {
		n = d == 0 ? set.n : 300;
		for (i = 0; i < n; i++) {
			flop_sample syn;
			const flop_sample *s = &syn;

			if (d == 0)
				s = &set.s[i];
			else
				synthetic_paint(&rng, &sp, &syn);
			for (k = 0; k < 3; k++) {
				flop_curve c;
				flop_holdout h;

				assert_int_equal(flop_fit(s, kinds[k], FLOP_CLAMP_HOLD, fit3,
					3, &c, &e), ERR_OK);
				flop_holdout_eval(s, &c, &h);
				assert_int_equal(h.n, 2);
				pool_add(&pools[d][0][k], &h);
				flop_holdout_loo(s, kinds[k], FLOP_CLAMP_HOLD, &h);
				assert_int_equal(h.n, 3);
				pool_add(&pools[d][1][k], &h);
			}
		}
	}
	for (d = 0; d < 2; d++)
		for (sc = 0; sc < 2; sc++) {
			double st[3][6];

			for (k = 0; k < 3; k++) {
				pool_stats(&pools[d][sc][k], st[k]);
				print_message("%s, %s, %-7s dE00 mean %.3f p95 %.3f max %.3f"
					"  dE*ab mean %.3f p95 %.3f max %.3f\n",
					d ? "synthetic" : "shipped", sc ? "leave-one-out"
					: "15/45/110", flop_kind_name(kinds[k]), st[k][0],
					st[k][1], st[k][2], st[k][3], st[k][4], st[k][5]);
			}
			for (k = 0; k < 3; k++)
				assert_true(st[0][k] < st[1][k]);
		}
	flop_set_free(&set);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_polyfit_exact),
		cmocka_unit_test(test_polyfit_least_squares),
		cmocka_unit_test(test_fit_exact_and_hold),
		cmocka_unit_test(test_fit_errors),
		cmocka_unit_test(test_kind_names),
		cmocka_unit_test(test_holdout_oracle),
		cmocka_unit_test(test_paints_monotone),
		cmocka_unit_test(test_flop_index),
		cmocka_unit_test(test_sample_index),
		cmocka_unit_test(test_aspect_angle),
		cmocka_unit_test(test_base_white_diffuser),
		cmocka_unit_test(test_base_norms_and_range),
		cmocka_unit_test(test_base_gamut_clamp),
		cmocka_unit_test(test_pchip_closed_forms),
		cmocka_unit_test(test_default_exact_on_paints),
		cmocka_unit_test(test_default_fifteen_degree_set),
		cmocka_unit_test(test_holdout_default_beats_paper),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
