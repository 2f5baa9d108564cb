/*
 * Tests of the Radiance types beyond plastic and metal against closed
 * forms written from their documented physics: thin glass as the series
 * of reflections between two Fresnel faces (and glass.c's own
 * transmittance-to-transmissivity formula), trans as plastic that lets
 * part through.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_int.h"
#include "scene/scene.h"

typedef struct fixture {
	scene s;
	render_ctx *c;
} fixture;

static void
setup_opts(fixture *f, const char *text, const render_opts *o)
{
	err_rec e;

	scene_init(&f->s);
	if (scene_read_text(&f->s, text, strlen(text), "t.rad", NULL, &e) !=
	    ERR_OK)
		fail_msg("scene: %s:%ld: %s", e.file, e.line, e.msg);
	if (render_new(&f->c, &f->s, o, &e) != ERR_OK)
		fail_msg("render_new: %s:%ld: %s", e.file, e.line, e.msg);
}

static void
setup(fixture *f, const char *text)
{
	render_opts o;

	render_opts_default(&o);
	setup_opts(f, text, &o);
}

static void
teardown(fixture *f)
{
	render_free(f->c);
	scene_free(&f->s);
}

static void
ray(fixture *f, vec3 org, vec3 dir, unsigned long seed, double rgb[3])
{
	err_rec e;

	assert_int_equal(render_ray(f->c, org, dir, seed, rgb, &e), ERR_OK);
}

/* A scene that must be refused at the given line with text in the
 * message. */
static void
refused(const char *text, long line, const char *what)
{
	scene s;
	err_rec e;

	scene_init(&s);
	assert_int_not_equal(scene_read_text(&s, text, strlen(text), "t.rad",
		NULL, &e), ERR_OK);
	assert_int_equal(e.line, line);
	if (strstr(e.msg, what) == NULL)
		fail_msg("'%s' lacks '%s'", e.msg, what);
	scene_free(&s);
}

/* ---- glass ---------------------------------------------------------------- */

/*
 * A thin sheet of index n seen at incidence angle i: Snell's law gives
 * the inner angle t, the Fresnel equations each face's reflectance for
 * either polarisation, and a pass through the sheet keeps tau =
 * C^(1 / cos t).  The multiple reflections sum to
 *	T = (1 - r)^2 tau / (1 - r^2 tau^2),
 *	R = r + (1 - r)^2 r tau^2 / (1 - r^2 tau^2),
 * averaged over the two polarisations.
 */
static void
sheet(double n, double col, double cos_i, double *T, double *R)
{
	double sin_t = sqrt(1 - cos_i * cos_i) / n, cos_t = sqrt(1 - sin_t * sin_t);
	double rs = pow((cos_i - n * cos_t) / (cos_i + n * cos_t), 2);
	double rp = pow((cos_t - n * cos_i) / (cos_t + n * cos_i), 2);
	double tau = pow(col, 1 / cos_t), r[2] = { rs, rp };
	int k;

	*T = *R = 0;
	for (k = 0; k < 2; k++) {
		double q = 1 - r[k] * r[k] * tau * tau;

		*T += 0.5 * pow(1 - r[k], 2) * tau / q;
		*R += 0.5 * (r[k] + pow(1 - r[k], 2) * r[k] * tau * tau / q);
	}
}

/* A glass pane at z = 0 between a glow backlight below (radiance 1) and
 * a glow ceiling above (radiance 2), neither a light source: a ray from
 * above sees T + 2 R, from below 1 R + 2 T. */
static const char glass_room[] =
	"void glow back 0 0 4 1 1 1 0\n"
	"back polygon below 0 0 12 -50 -50 -1 50 -50 -1 50 50 -1 -50 50 -1\n"
	"void glow top 0 0 4 2 2 2 0\n"
	"top polygon above 0 0 12 -50 -50 3 -50 50 3 50 50 3 50 -50 3\n";

static void
test_glass_sheet(void **state)
{
	static const double deg[] = { 0, 30, 60, 80 };
	static const struct { const char *args; double n, col[3]; } glasses[] = {
		{ "3 .96 .9 .6", 1.52, { .96, .9, .6 } },
		{ "4 .8 .85 .9 1.9", 1.9, { .8, .85, .9 } },
	};
	size_t g, i;

	(void)state;
	for (g = 0; g < 2; g++) {
		char text[1024];
		fixture f;

		snprintf(text, sizeof text, "%s"
			"void glass pane 0 0 %s\n"
			"pane polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			glass_room, glasses[g].args);
		setup(&f, text);
		for (i = 0; i < sizeof deg / sizeof deg[0]; i++) {
			double th = deg[i] * NUM_DEGREE, rgb[3], T, R;
			vec3 d = v3(sin(th), 0, -cos(th)), o = v3(-sin(th), 0, cos(th));
			int k;

			ray(&f, o, d, 0, rgb);
			for (k = 0; k < 3; k++) {
				sheet(glasses[g].n, glasses[g].col[k], cos(th), &T, &R);
				assert_close(rgb[k], T + 2 * R, 1e-12, 1e-9);
			}
			/* from below, through the back face */
			ray(&f, v3(-o.x, 0, -o.z), v3(d.x, 0, -d.z), 0, rgb);
			for (k = 0; k < 3; k++) {
				sheet(glasses[g].n, glasses[g].col[k], cos(th), &T, &R);
				assert_close(rgb[k], R + 2 * T, 1e-12, 1e-9);
			}
		}
		teardown(&f);
	}
}

/* glass.c's formula for the transmissivity tn that gives transmittance
 * Tn at normal incidence (index 1.52), so "88 % glass" is 0.96. */
static void
test_glass_documented_transmittance(void **state)
{
	static const double Tn[] = { 0.88, 0.5, 0.1 };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof Tn / sizeof Tn[0]; i++) {
		double tn = (sqrt(.8402528435 + .0072522239 * Tn[i] * Tn[i]) -
			.9166530661) / .0036261119 / Tn[i], rgb[3];
		char text[1024];
		fixture f;

		snprintf(text, sizeof text, "%s"
			"void glass pane 0 0 3 %.10g %.10g %.10g\n"
			"pane polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			"void glow back 0 0 4 1 1 1 0\n"
			"back polygon below 0 0 12 -50 -50 -1 50 -50 -1 50 50 -1 "
			"-50 50 -1\n", tn, tn, tn);
		setup(&f, text);
		ray(&f, v3(0, 0, 1), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], Tn[i], 0, 2e-6);   /* its 10 digits */
		if (i == 0)
			assert_close(tn, 0.96, 0.002, 0);
		teardown(&f);
	}
}

/* Direct light reaches a floor through glass (both faces of a ball of
 * it) times the sheet's transmission at the light's angle; opaque
 * (black) glass blocks it. */
static void
test_glass_shadow(void **state)
{
	double th = 40 * NUM_DEGREE, half = 0.25 * NUM_DEGREE;
	double omega = 2 * NUM_PI * (1 - cos(half)), E, T, R, T2, rgb[3];
	char text[1024];
	fixture f;
	vec3 l = v3(sin(th), 0, cos(th));

	(void)state;
	E = 1000 * omega * cos(th);
	snprintf(text, sizeof text,
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 %.17g 0 %.17g 0.5\n"
		"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
		"grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n"
		"void glass pane 0 0 3 .9 .9 .9\n"
		"pane polygon p 0 0 12 -1 -1 1 1 -1 1 1 1 1 -1 1 1\n"
		"void glass ball 0 0 4 .9 .9 .9 1.6\n"
		"ball sphere b 0 0 4 5 0 1 .5\n"
		"void glass black 0 0 3 0 0 0\n"
		"black polygon q 0 0 12 -1 5 1 1 5 1 1 7 1 -1 7 1\n", l.x, l.z);
	setup(&f, text);
	/* under the pane (the eye below it too) */
	ray(&f, v3(-tan(th), 0, 0.5), v3(0, 0, -1), 0, rgb);
	sheet(1.52, .9, cos(th), &T, &R);
	assert_close(rgb[0], 0.5 / NUM_PI * E * T, 0, 1e-9);
	/* under the ball's centre: the shadow ray meets the sphere twice,
	 * at the same angle each time (a chord through the centre) */
	ray(&f, v3(5 - tan(th), 0, 0.001), v3(0, 0, -1), 0, rgb);
	sheet(1.6, .9, 1, &T2, &R);
	assert_close(rgb[0], 0.5 / NUM_PI * E * T2 * T2, 0, 1e-6);
	/* black glass is opaque */
	ray(&f, v3(-tan(th), 6, 0.5), v3(0, 0, -1), 0, rgb);
	assert_close(rgb[0], 0, 1e-15, 0);
	/* in the open */
	ray(&f, v3(-3, -4, 3), v3(0, 0, -1), 0, rgb);
	assert_close(rgb[0], 0.5 / NUM_PI * E, 0, 1e-12);
	teardown(&f);
}

static void
test_glass_refused(void **state)
{
	(void)state;
	refused("void glass g 0 0 4 .9 .9 .9 .8\n", 1, "at least 1");
	refused("void glass g 0 0 2 .9 .9\n", 1, "real arguments");
	refused("\nvoid trans t 0 0 7 .5 .5 .5 0 0 1.5 0\n", 2, "[0, 1]");
	refused("void dielectric d 0 0 5 .9 .9 .9 1.5 0\n", 1,
		"type 'dielectric' is not supported");
}

/* ---- trans ---------------------------------------------------------------- */

/* Radiance's Fresnel estimate (radiance.md). */
static double
fresnel_estimate(double c)
{
	return exp(-5.85 * c) - 0.00287989916;
}

/*
 * A smooth trans pane over the backlight: the straight-through part is
 * C trans (1 - s') tspec with s' = s + F(cos) (1 - s) (Radiance's Fresnel
 * estimate added to the specularity of a smooth surface); the mirror
 * sees the ceiling with s'.  A light from below reaches the eye above
 * diffusely: C trans (1 - s') (1 - tspec) (1 - F(cos_l)) E / pi.
 */
static void
test_trans_smooth(void **state)
{
	static const double deg[] = { 0, 45, 75 };
	double C[3] = { .7, .6, .5 }, s = .04, tr = .6, ts = .5;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof deg / sizeof deg[0]; i++) {
		double th = deg[i] * NUM_DEGREE, c = cos(th), rgb[3];
		double sp = s + fresnel_estimate(c) * (1 - s);
		char text[1024];
		fixture f;
		int k;

		snprintf(text, sizeof text, "%s"
			"void trans tr 0 0 7 .7 .6 .5 %g 0 %g %g\n"
			"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			glass_room, s, tr, ts);
		setup(&f, text);
		ray(&f, v3(-sin(th), 0, c), v3(sin(th), 0, -c), 0, rgb);
		for (k = 0; k < 3; k++)
			assert_close(rgb[k], C[k] * tr * (1 - sp) * ts + 2 * sp, 0,
				1e-9);
		teardown(&f);
	}
	{
		double thl = 30 * NUM_DEGREE, half = 0.25 * NUM_DEGREE, rgb[3];
		double omega = 2 * NUM_PI * (1 - cos(half)), E, sp, cl = cos(thl);
		double cv = 1 / sqrt(1 + 0.01 + 0.04);
		char text[1024];
		fixture f;
		int k;

		snprintf(text, sizeof text,
			"void light sun 0 0 3 1000 1000 1000\n"
			"sun source s 0 0 4 %.17g 0 %.17g 0.5\n"
			"void trans tr 0 0 7 .7 .6 .5 %g 0 %g %g\n"
			"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			sin(thl), -cl, s, tr, ts);
		setup(&f, text);
		E = 1000 * omega * cl;
		sp = s + fresnel_estimate(cv) * (1 - s);
		ray(&f, v3(0, 0, 1), v3(0.1, 0.2, -1), 0, rgb);
		for (k = 0; k < 3; k++)
			assert_close(rgb[k], C[k] * tr * (1 - sp) * (1 - ts) *
				(1 - fresnel_estimate(cl)) * E / NUM_PI, 0, 1e-9);
		teardown(&f);
	}
}

/*
 * A rough trans (no Fresnel estimate): a sun seen through it along its
 * own direction is the peak of normal.c's Gaussian transmission lobe,
 * C tspec L omega / (pi (alpha^2 + omega / pi)) (the cosine factor
 * sqrt(-cos_l / cos_v) is 1 there); its diffuse parts follow the
 * plastic formulas with 1 - s - trans and trans (1 - tspec).  Sampled
 * transmission of a uniform backlight gives C tspec L exactly.
 */
static void
test_trans_rough(void **state)
{
	double C[3] = { .7, .6, .5 }, s = .03, a = .1, tr = .7, ts = .6;
	double half = 1 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	double tspec = tr * (1 - s) * ts, tdiff = tr * (1 - s) - tspec;
	double rgb[3];
	char text[1024];
	render_opts o;
	fixture f;
	vec3 l = v3(0.3, -0.2, -0.9);
	int k;

	(void)state;
	v3_normalize(&l);
	snprintf(text, sizeof text,
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 %.17g %.17g %.17g 2\n"
		"void trans tr 0 0 7 .7 .6 .5 %g %g %g %g\n"
		"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
		l.x, l.y, l.z, s, a, tr, ts);
	setup(&f, text);
	/* looking down toward the light below: the lobe's peak and the
	 * diffuse transmission */
	ray(&f, v3_scale(l, -2), l, 0, rgb);
	for (k = 0; k < 3; k++)
		assert_close(rgb[k], C[k] * 1000 * omega * (tspec /
			(NUM_PI * (a * a + omega / NUM_PI)) - l.z * tdiff / NUM_PI),
			0, 1e-9);
	/* from below, on the light's side: diffuse reflection only (the
	 * highlight is far from this view) */
	ray(&f, v3(0.2, 0.1, -1), v3(-0.6, 0.4, 0.7), 0, rgb);
	for (k = 0; k < 3; k++)
		assert_close(rgb[k], C[k] * (1 - s - tr * (1 - s)) * 1000 * omega *
			-l.z / NUM_PI, 0, 1e-6);
	teardown(&f);

	render_opts_default(&o);
	o.st = 0;
	snprintf(text, sizeof text, "%s"
		"void trans tr 0 0 7 .7 .6 .5 %g %g %g %g\n"
		"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
		"void glow back 0 0 4 1 1 1 0\n"
		"back polygon below 0 0 12 -500 -500 -1 500 -500 -1 500 500 -1 "
		"-500 500 -1\n", s, a, tr, ts);
	setup_opts(&f, text, &o);
	for (k = 0; k < 20; k++) {
		render_stats st;

		ray(&f, v3(0, 0, 1), v3(0.2, 0.1, -1), (unsigned long)k, rgb);
		assert_close(rgb[1], C[1] * tspec, 0, 1e-9);
		render_get_stats(f.c, &st);
		/* one transmitted and one reflected sample a ray */
		assert_int_equal(st.glossy, 2 * (unsigned long long)k + 2);
	}
	teardown(&f);
}

/* Shadow rays pass only a smooth trans, times C tspec; a rough one
 * blocks them (its transmitted light is in the lobe instead). */
static void
test_trans_shadow(void **state)
{
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	double E = 1000 * omega, rgb[3], s = .01, tr = .5, ts = .8;
	char text[1024];
	fixture f;

	(void)state;
	snprintf(text, sizeof text,
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 0 1 0.5\n"
		"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
		"grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n"
		"void trans smooth 0 0 7 .8 .8 .8 %g 0 %g %g\n"
		"smooth polygon p 0 0 12 -1 -1 1 1 -1 1 1 1 1 -1 1 1\n"
		"void trans rough 0 0 7 .8 .8 .8 %g .05 %g %g\n"
		"rough polygon q 0 0 12 -1 5 1 1 5 1 1 7 1 -1 7 1\n", s, tr, ts,
		s, tr, ts);
	setup(&f, text);
	ray(&f, v3(0.1, 0, 0.5), v3(0, 0.01, -1), 0, rgb);
	/* spec .01 is below the Fresnel threshold: no estimate */
	assert_close(rgb[0], 0.5 / NUM_PI * E * .8 * tr * (1 - s) * ts, 0, 1e-9);
	ray(&f, v3(0.1, 6, 0.5), v3(0, 0.01, -1), 0, rgb);
	assert_close(rgb[0], 0, 1e-15, 0);
	teardown(&f);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_glass_sheet),
		cmocka_unit_test(test_glass_documented_transmittance),
		cmocka_unit_test(test_glass_shadow),
		cmocka_unit_test(test_glass_refused),
		cmocka_unit_test(test_trans_smooth),
		cmocka_unit_test(test_trans_rough),
		cmocka_unit_test(test_trans_shadow),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
