/*
 * Tests of the clear coat (coat_): Snell's law and the internal aspect
 * angle against closed forms in the plane of incidence, the readings
 * reproduced at the instrument's geometry, reciprocity, the energy of a
 * white base under a mirror coat against a one-dimensional closed form,
 * the glossy lobe's narrow-lobe albedo against Fresnel, and the meter's
 * 20° reading of a near-mirror coat against the smooth-dielectric table
 * and the meter's own mirror integral.
 */
#include "testutil.h"
#include "testutil_paints.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "base/num.h"
#include "colour/coat.h"
#include "colour/flop.h"
#include "colour/lab.h"
#include "cubature/cub.h"
#include "meter/meter.h"

/* The base coat of sample s (lngamma through 15/45/110, sRGB, peak). */
static void
base_of(const flop_sample *s, flop_base *b)
{
	static const double fit[3] = { 15, 45, 110 };
	lab_space sp;
	flop_curve c;
	err_rec e;

	err_clear(&e);
	assert_int_equal(lab_space_init(&sp, "d65/2", "srgb", &e), ERR_OK);
	assert_int_equal(flop_fit(s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD, fit, 3, &c, &e),
		ERR_OK);
	assert_int_equal(flop_base_init(b, &c, &sp, FLOP_NORM_PEAK, &e), ERR_OK);
}

/* A perfect diffuser: L* = 100, a* = b* = 0 at 15, 45, 110. */
static void
white_base(flop_base *b)
{
	flop_sample s;
	int i;

	memset(&s, 0, sizeof s);
	strcpy(s.name, "white");
	s.illumination = 45;
	s.n = 3;
	for (i = 0; i < 3; i++) {
		s.r[i].aspecular = i == 0 ? 15 : i == 1 ? 45 : 110;
		s.r[i].lab[0] = 100;
	}
	base_of(&s, b);
}

static void
test_refraction(void **state)
{
	static const double n[] = { 1.33, 1.5, 1.567, 2.0 };
	int i, t;

	(void)state;
	for (i = 0; i < 4; i++)
		for (t = 0; t < 90; t += 7) {
			vec3 d = dir_polar(t, 33), r = coat_refract(n[i], d);

			assert_close(v3_len(r), 1.0, 1e-15, 0);
			/* Snell: sin t' = sin t / n, azimuth kept */
			assert_close(sqrt(r.x * r.x + r.y * r.y),
				sin(t * NUM_DEGREE) / n[i], 1e-15, 1e-14);
			if (t > 0)
				assert_close(atan2(r.y, r.x), 33 * NUM_DEGREE, 1e-12, 0);
		}
	/* transmittance is 1 - F: 0.951212 at normal incidence for 1.567 */
	assert_close(coat_transmit(1.567, 1.0), 1.0 - 0.048788, 1e-6, 0);
}

static void
test_instrument_geometry(void **state)
{
	static const enum coat_ss forms[] = { COAT_SS_SUM, COAT_SS_THROUGH };
	flop_set set;
	err_rec e;
	int i, f, k, checked = 0;

	(void)state;
	err_clear(&e);
	test_read_paints(&set);
	for (i = 0; i < set.n; i++) {
		flop_base b;
		coat c;
		double g;

		base_of(&set.s[i], &b);
		for (f = 0; f < 2; f++) {
			assert_int_equal(coat_init(&c, &b, COAT_MIRROR, 1.5, 0, forms[f],
				45, &e), ERR_OK);
			for (g = 15; g <= 110; g += 2.5) {
				/* light at 45 on the -x side, detector at 45 - g */
				vec3 l = dir_polar(45, 180), v = dir_polar(45 - g, 0);
				double rho[3], want[3], gt, ti, tv;

				if (v.x < 0)
					v = dir_polar(g - 45, 180);
				/* in the plane the internal aspect angle is the
				 * difference of the refracted polar angles */
				ti = asin(sin(45 * NUM_DEGREE) / 1.5);
				tv = asin(sin((45 - g) * NUM_DEGREE) / 1.5);
				gt = coat_internal_aspect(&c, l, v);
				assert_close(gt, (ti - tv) / NUM_DEGREE, 1e-9, 0);
				assert_close(coat_instrument_aspect(&c, gt), g, 1e-9, 0);
				coat_ss_eval(&c, l, v, rho);
				flop_base_at(&b, g, want);
				/* sum: the readings attenuated by the coat both ways */
				for (k = 0; k < 3 && forms[f] == COAT_SS_SUM; k++)
					want[k] *= (1 - num_fresnel_dielectric(1.5, l.z)) *
						(1 - num_fresnel_dielectric(1.5, v.z));
				for (k = 0; k < 3; k++)
					assert_close(rho[k], want[k], 1e-15, 1e-9);
				checked++;
			}
		}
	}
	assert_true(checked > 1000);
	flop_set_free(&set);
}

static void
test_reciprocity(void **state)
{
	flop_set set;
	flop_base b;
	err_rec e;
	int f, s, t1, t2, k;

	(void)state;
	err_clear(&e);
	test_read_paints(&set);
	base_of(&set.s[3], &b);
	for (f = 0; f < 3; f++)
		for (s = 0; s < 2; s++) {
			coat c;

			assert_int_equal(coat_init(&c, &b, (enum coat_surface)s, 1.55,
				0.15, (enum coat_ss)f, 45, &e), ERR_OK);
			for (t1 = 0; t1 < 90; t1 += 11)
				for (t2 = 3; t2 < 90; t2 += 13) {
					vec3 l = dir_polar(t1, 17 + 3 * t2);
					vec3 v = dir_polar(t2, 200 - t1);
					double a[3], r[3];

					coat_eval(&c, l, v, a);
					coat_eval(&c, v, l, r);
					for (k = 0; k < 3; k++)
						assert_close(a[k], r[k], 1e-14, 1e-11);
				}
		}
	flop_set_free(&set);
}

/* ---- hemispherical integrals -------------------------------------------------- */

struct albedo_ctx {
	const coat *c;
	vec3 l;
	int part;               /* 0: rho_ss green, 1: rho_fs */
};

/* x = (mu, phi): cos-weighted dw = mu dmu dphi */
static int
albedo_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	const struct albedo_ctx *a = vctx;
	double mu = x[0], s = sqrt(fmax(0.0, 1.0 - mu * mu));
	vec3 v = v3(s * cos(x[1]), s * sin(x[1]), mu);
	double rho[3];

	(void)fdim;
	(void)ferr;
	if (a->part == 0) {
		coat_ss_eval(a->c, a->l, v, rho);
		fval[0] = rho[1] * mu;
	} else {
		fval[0] = coat_fs_eval(a->c, a->l, v) * mu;
	}
	return 0;
}

static double
albedo(const coat *c, vec3 l, int part, const double *mu_cuts, int ncuts,
	const double *phi_cuts, int nphi)
{
	double mx[8], px[8];
	cub_rect cells[64];
	cub_opts o;
	cub_work w;
	cub_result r;
	struct albedo_ctx a = { c, l, part };
	err_rec e;
	long n;
	int i;

	mx[0] = 0;
	for (i = 0; i < ncuts; i++)
		mx[i + 1] = mu_cuts[i];
	mx[ncuts + 1] = 1;
	px[0] = -NUM_PI;
	for (i = 0; i < nphi; i++)
		px[i + 1] = phi_cuts[i];
	px[nphi + 1] = NUM_PI;
	n = cub_grid(mx, (size_t)ncuts + 2, px, (size_t)nphi + 2, cells, 64);
	assert_true(n > 0);
	memset(&o, 0, sizeof o);
	o.fdim = 1;
	o.rel_tol = 1e-7;
	o.abs_tol = 1e-10;
	o.max_evals = 20000000;
	o.initial = cells;
	o.n_initial = (size_t)n;
	err_clear(&e);
	cub_work_init(&w);
	assert_int_equal(cub_integrate(albedo_integrand, &a, NULL, &o, &w, &r, &e),
		ERR_OK);
	cub_work_free(&w);
	assert_int_equal(r.status, CUB_CONVERGED);
	return r.val[0];
}

/* 2 int_0^1 F(n, mu) mu dmu by composite Simpson (the diffuse reflectance
 * of the interface from outside). */
static double
fresnel_hemi(double n)
{
	const int m = 20000;
	double s = 0;
	int i;

	for (i = 0; i <= m; i++) {
		double mu = (double)i / m, w = i == 0 || i == m ? 1 : i % 2 ? 4 : 2;

		s += w * num_fresnel_dielectric(n, mu) * mu;
	}
	return 2.0 * s / (3.0 * m);
}

/*
 * The split for indirect light: the diffuse reals are a share of the base
 * part's bihemispherical albedo, integrated here by the test's own rule
 * (adaptive cubature over views at 5 Gauss-Legendre incidences,
 * weight sin 2 theta, green channel), so they have its chromaticity; the rest
 * BRDF - d / pi keeps a brightness above the floor on a 1-degree grid of
 * light and view up to the promised angle (BRTDfunc drops a darker one),
 * and the share is the largest that does: 3% more crosses the floor.
 */
static void
test_split(void **state)
{
	static const double gx[5] = { -0.9061798459386640, -0.5384693101056831,
		0.0, 0.5384693101056831, 0.9061798459386640 };
	static const double gw[5] = { 0.2369268850561891, 0.4786286704993665,
		0.5688888888888889, 0.4786286704993665, 0.2369268850561891 };
	static const int paints[] = { 0, 2, 12, 16 };
	flop_set set;
	err_rec e;
	int pi, f;

	(void)state;
	err_clear(&e);
	test_read_paints(&set);
	for (pi = 0; pi < 4; pi++)
		for (f = -1; f < 3; f++) {
			flop_base b;
			coat c, *cp = f >= 0 ? &c : NULL;
			coat_split_info si;
			double a = 0, lowest = HUGE_VAL, over = HUGE_VAL;
			int i, j, p, k;

			base_of(&set.s[paints[pi]], &b);
			if (f >= 0)
				assert_int_equal(coat_init(&c, &b, f == 1 ? COAT_GLOSSY :
					COAT_MIRROR, 1.5, 0.1, (enum coat_ss)f, 45, &e), ERR_OK);
			assert_int_equal(coat_split(&b, cp, &si, &e), ERR_OK);
			assert_close(si.theta, f >= 0 ? COAT_SPLIT_THETA : 89, 0, 0);
			assert_true(si.share > 0 && si.share <= 1);
			for (k = 0; k < 3; k++) {
				assert_close(b.diffuse[k], si.share * si.albedo[k], 1e-15, 0);
				if (f >= 0)
					assert_close(c.base.diffuse[k], b.diffuse[k], 0, 0);
			}
			/* the albedo, with a white base's green as a check of scale */
			for (i = 0; i < 5; i++) {
				double t = 0.25 * NUM_PI * (1 + gx[i]);
				vec3 l = dir_polar(t / NUM_DEGREE, 180);
				coat bare;

				if (f < 0) {    /* the base alone: a coat of no effect */
					assert_int_equal(coat_init(&bare, &b, COAT_MIRROR, 1.5, 0,
						COAT_SS_SUM, 45, &e), ERR_OK);
					bare.ior = 1.0;
				}
				a += 0.25 * NUM_PI * gw[i] * sin(2 * t) * albedo(f >= 0 ? &c
					: &bare, l, 0, NULL, 0, NULL, 0);
			}
			assert_close(si.albedo[1], a, 0, 1e-3);
			/* the rest on a grid of its own */
			for (i = 0; i <= (int)si.theta; i++)
				for (j = 0; j <= (int)si.theta; j++)
					for (p = 0; p <= 180; p += 6) {
						vec3 l = dir_polar(i, 180), v = dir_polar(j, p);
						double rho[3], r[3], r2[3];

						if (f >= 0)
							coat_eval(&c, l, v, rho);
						else
							flop_base_eval(&b, l, v, rho);
						for (k = 0; k < 3; k++) {
							r[k] = rho[k] - b.diffuse[k] / NUM_PI;
							r2[k] = rho[k] - 1.03 * b.diffuse[k] / NUM_PI;
						}
						lowest = fmin(lowest, coat_brightness(r));
						over = fmin(over, coat_brightness(r2));
					}
			assert_true(lowest > COAT_SPLIT_FLOOR);
			if (si.share < 1)
				assert_true(over < COAT_SPLIT_FLOOR);
		}
	flop_set_free(&set);
}

static void
test_energy_bare_white(void **state)
{
	static const double n[] = { 1.3, 1.5, 2.0 };
	flop_base b;
	err_rec e;
	int i, t;

	(void)state;
	err_clear(&e);
	white_base(&b);
	assert_close(b.cmax, 1.0, 1e-9, 0);
	for (i = 0; i < 3; i++) {
		coat c;
		double fbar = fresnel_hemi(n[i]);

		assert_int_equal(coat_init(&c, &b, COAT_MIRROR, n[i], 0, COAT_SS_BARE,
			45, &e), ERR_OK);
		for (t = 0; t < 90; t += 10) {
			vec3 l = dir_polar(t, 0);
			double ss = albedo(&c, l, 0, NULL, 0, NULL, 0);
			double fs = coat_mirror(&c, l.z);
			/* one pass in, a Lambertian base, one pass out */
			double want = coat_transmit(n[i], l.z) * (1 - fbar) / (n[i] * n[i]);

			assert_close(ss, want, 1e-7, 1e-6);
			assert_close(fs, num_fresnel_dielectric(n[i], l.z), 0, 0);
			assert_true(fs + ss <= 1.0);
		}
	}
}

static void
test_glossy_albedo(void **state)
{
	flop_base b;
	err_rec e;
	coat c;
	int t;

	(void)state;
	err_clear(&e);
	white_base(&b);
	assert_int_equal(coat_init(&c, &b, COAT_GLOSSY, 1.567, 0.005,
		COAT_SS_BARE, 45, &e), ERR_OK);
	for (t = 0; t <= 70; t += 10) {
		vec3 l = dir_polar(t, 180);
		double mu = cos(t * NUM_DEGREE), w = 0.02;
		double cuts[2] = { fmax(mu - w, 0.01), fmin(mu + w, 0.999) };
		double phis[2] = { -0.05, 0.05 };
		double fs = albedo(&c, l, 1, cuts, 2, phis, 2);
		double ss = albedo(&c, l, 0, NULL, 0, NULL, 0);

		/* the narrow lobe's albedo is its facets' Fresnel reflectance
		 * at the mirror angle (the ward-gmd lobe's albedo tends to 1) */
		assert_close(fs, num_fresnel_dielectric(1.567, mu), 0, 2e-3);
		assert_true(fs + ss <= 1.0);
	}
}

static void
test_meter_mirror_limit(void **state)
{
	/* smooth dielectric of index n at 20°: 100 F(n)/F(1.567)
	 * (standards.md §3 table) */
	static const struct { double n, gloss; } table[] = {
		{ 1.567, 100.0 }, { 1.5, 82.05 }, { 1.6, 109.12 },
	};
	const meter_instrument *ins = meter_instrument_find("d523-20");
	err_rec e;
	int i;

	(void)state;
	assert_non_null(ins);
	err_clear(&e);
	for (i = 0; i < 3; i++) {
		double mirror, glossy, rough;

		/* the mirror, integrated as a mirror */
		assert_int_equal(coat_surface_gloss(COAT_MIRROR, table[i].n, 0, ins,
			&mirror, &e), ERR_OK);
		assert_close(mirror, table[i].gloss, 0.01, 0);
		/* a narrow lobe, integrated as a lobe by the meter */
		assert_int_equal(coat_surface_gloss(COAT_GLOSSY, table[i].n, 1e-3,
			ins, &glossy, &e), ERR_OK);
		assert_close(glossy, table[i].gloss, 0.05, 0);
		assert_close(glossy, mirror, 0, 1e-4);
		/* and a rough one reads less */
		assert_int_equal(coat_surface_gloss(COAT_GLOSSY, table[i].n, 0.03,
			ins, &rough, &e), ERR_OK);
		assert_true(rough < 0.5 * glossy);
	}
	/* the mirror coat's reflectance is the standard's at 20° */
	{
		flop_base b;
		coat c;

		white_base(&b);
		assert_int_equal(coat_init(&c, &b, COAT_MIRROR, 1.567, 0,
			COAT_SS_THROUGH, 45, &e), ERR_OK);
		assert_close(coat_mirror(&c, cos(20 * NUM_DEGREE)), 0.049078, 1e-6, 0);
		assert_close(coat_mirror(&c, cos(60 * NUM_DEGREE)), 0.100056, 1e-6, 0);
		assert_close(coat_fs_eval(&c, v3(0, 0, 1), v3(0, 0, 1)), 0, 0, 0);
	}
}

static void
test_alpha_for_gloss(void **state)
{
	/* Figure 16's coats, and a 60° one */
	static const struct { const char *ins; double n, gloss; } cases[] = {
		{ "d523-20", 1.5, 10 }, { "d523-20", 1.5, 60 },
		{ "d523-20", 1.567, 90 }, { "d523-60", 1.567, 50 },
	};
	err_rec e;
	int i;

	(void)state;
	err_clear(&e);
	for (i = 0; i < 4; i++) {
		const meter_instrument *ins = meter_instrument_find(cases[i].ins);
		double alpha, g, gp, gm;

		assert_int_equal(coat_alpha_for_gloss(cases[i].n, ins, cases[i].gloss,
			&alpha, &e), ERR_OK);
		assert_int_equal(coat_surface_gloss(COAT_GLOSSY, cases[i].n, alpha,
			ins, &g, &e), ERR_OK);
		assert_close(g, cases[i].gloss, 1e-3, 0);
		/* and it is the root: a 1% change of alpha moves the reading
		 * across the target */
		assert_int_equal(coat_surface_gloss(COAT_GLOSSY, cases[i].n,
			alpha * 1.01, ins, &gp, &e), ERR_OK);
		assert_int_equal(coat_surface_gloss(COAT_GLOSSY, cases[i].n,
			alpha / 1.01, ins, &gm, &e), ERR_OK);
		assert_true(gp < cases[i].gloss && gm > cases[i].gloss);
	}
	/* 82.05 is all a smooth coat of index 1.5 reads at 20° */
	assert_int_equal(coat_alpha_for_gloss(1.5, meter_instrument_find("d523-20"),
		90, &(double){ 0 }, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "G20 gloss 90 is out of reach"));
	/* just below it the reading is within reach but barely moves with
	 * alpha: refused by the fit, in the coat's words */
	assert_int_equal(coat_alpha_for_gloss(1.5, meter_instrument_find("d523-20"),
		82.045, &(double){ 0 }, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "a coat of index 1.5: "));
	assert_non_null(strstr(e.msg, "hardly changes with alpha"));
}

static void
test_bad_values(void **state)
{
	flop_base b;
	err_rec e;
	coat c;
	enum coat_ss ss;

	(void)state;
	err_clear(&e);
	white_base(&b);
	assert_int_equal(coat_init(&c, &b, COAT_MIRROR, 0.9, 0, COAT_SS_SUM, 45,
		&e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "coat index 0.9"));
	assert_int_equal(coat_init(&c, &b, COAT_GLOSSY, 1.5, 0, COAT_SS_SUM, 45,
		&e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "coat roughness 0"));
	assert_int_equal(coat_init(&c, &b, COAT_MIRROR, 1.5, 0, COAT_SS_SUM, 90,
		&e), ERR_INPUT);
	assert_int_equal(coat_ss_lookup("Through", &ss, &e), ERR_OK);
	assert_int_equal(ss, COAT_SS_THROUGH);
	assert_int_equal(coat_ss_lookup("over", &ss, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "'over'"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_refraction),
		cmocka_unit_test(test_instrument_geometry),
		cmocka_unit_test(test_reciprocity),
		cmocka_unit_test(test_energy_bare_white),
		cmocka_unit_test(test_split),
		cmocka_unit_test(test_glossy_albedo),
		cmocka_unit_test(test_meter_mirror_limit),
		cmocka_unit_test(test_alpha_for_gloss),
		cmocka_unit_test(test_bad_values),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
