/*
 * Tests of the Radiance types beyond plastic and metal against closed
 * forms written from their documented physics: thin glass as the series
 * of reflections between two Fresnel faces (and glass.c's own
 * transmittance-to-transmissivity formula), trans as plastic that lets
 * part through; patterns as factors of what they modify; spotlights as
 * lights cut to a cone that fall off from a focus behind them; illum as a
 * source for the direct term and its alternate material for the rest;
 * mixfunc as the weighted sum of what its sides give; data files and
 * pictures interpolated by hand.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "image/img.h"
#include "render/render_int.h"
#include "scene/scene.h"
#include "testutil_render.h"

static void
ray(trender *f, vec3 org, vec3 dir, unsigned long seed, double rgb[3])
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
		trender f;

		snprintf(text, sizeof text, "%s"
			"void glass pane 0 0 %s\n"
			"pane polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			glass_room, glasses[g].args);
		trender_setup(&f, text, NULL);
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
		trender_teardown(&f);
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
		trender f;

		snprintf(text, sizeof text, "%s"
			"void glass pane 0 0 3 %.10g %.10g %.10g\n"
			"pane polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			"void glow back 0 0 4 1 1 1 0\n"
			"back polygon below 0 0 12 -50 -50 -1 50 -50 -1 50 50 -1 "
			"-50 50 -1\n", tn, tn, tn);
		trender_setup(&f, text, NULL);
		ray(&f, v3(0, 0, 1), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], Tn[i], 0, 2e-6);   /* its 10 digits */
		if (i == 0)
			assert_close(tn, 0.96, 0.002, 0);
		trender_teardown(&f);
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
	trender f;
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
	trender_setup(&f, text, NULL);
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
	trender_teardown(&f);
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
		trender f;
		int k;

		snprintf(text, sizeof text, "%s"
			"void trans tr 0 0 7 .7 .6 .5 %g 0 %g %g\n"
			"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			glass_room, s, tr, ts);
		trender_setup(&f, text, NULL);
		ray(&f, v3(-sin(th), 0, c), v3(sin(th), 0, -c), 0, rgb);
		for (k = 0; k < 3; k++)
			assert_close(rgb[k], C[k] * tr * (1 - sp) * ts + 2 * sp, 0,
				1e-9);
		trender_teardown(&f);
	}
	{
		double thl = 30 * NUM_DEGREE, half = 0.25 * NUM_DEGREE, rgb[3];
		double omega = 2 * NUM_PI * (1 - cos(half)), E, sp, cl = cos(thl);
		double cv = 1 / sqrt(1 + 0.01 + 0.04);
		char text[1024];
		trender f;
		int k;

		snprintf(text, sizeof text,
			"void light sun 0 0 3 1000 1000 1000\n"
			"sun source s 0 0 4 %.17g 0 %.17g 0.5\n"
			"void trans tr 0 0 7 .7 .6 .5 %g 0 %g %g\n"
			"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
			sin(thl), -cl, s, tr, ts);
		trender_setup(&f, text, NULL);
		E = 1000 * omega * cl;
		sp = s + fresnel_estimate(cv) * (1 - s);
		ray(&f, v3(0, 0, 1), v3(0.1, 0.2, -1), 0, rgb);
		for (k = 0; k < 3; k++)
			assert_close(rgb[k], C[k] * tr * (1 - sp) * (1 - ts) *
				(1 - fresnel_estimate(cl)) * E / NUM_PI, 0, 1e-9);
		trender_teardown(&f);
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
	trender f;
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
	trender_setup(&f, text, NULL);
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
	trender_teardown(&f);

	render_opts_default(&o);
	o.st = 0;
	snprintf(text, sizeof text, "%s"
		"void trans tr 0 0 7 .7 .6 .5 %g %g %g %g\n"
		"tr polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
		"void glow back 0 0 4 1 1 1 0\n"
		"back polygon below 0 0 12 -500 -500 -1 500 -500 -1 500 500 -1 "
		"-500 500 -1\n", s, a, tr, ts);
	trender_setup(&f, text, &o);
	for (k = 0; k < 20; k++) {
		render_stats st;

		ray(&f, v3(0, 0, 1), v3(0.2, 0.1, -1), (unsigned long)k, rgb);
		assert_close(rgb[1], C[1] * tspec, 0, 1e-9);
		render_get_stats(f.c, &st);
		/* one transmitted and one reflected sample a ray */
		assert_int_equal(st.glossy, 2 * (unsigned long long)k + 2);
	}
	trender_teardown(&f);
}

/* Shadow rays pass only a smooth trans, times C tspec; a rough one
 * blocks them (its transmitted light is in the lobe instead). */
static void
test_trans_shadow(void **state)
{
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	double E = 1000 * omega, rgb[3], s = .01, tr = .5, ts = .8;
	char text[1024];
	trender f;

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
	trender_setup(&f, text, NULL);
	ray(&f, v3(0.1, 0, 0.5), v3(0, 0.01, -1), 0, rgb);
	/* spec .01 is below the Fresnel threshold: no estimate */
	assert_close(rgb[0], 0.5 / NUM_PI * E * .8 * tr * (1 - s) * ts, 0, 1e-9);
	ray(&f, v3(0.1, 6, 0.5), v3(0, 0.01, -1), 0, rgb);
	assert_close(rgb[0], 0, 1e-15, 0);
	trender_teardown(&f);
}

/* ---- patterns ------------------------------------------------------------- */

/*
 * colorfunc multiplies a material's colour: a plastic floor under a sun
 * reads rho pcol E cos / pi with the pattern's value at the point, in the
 * pattern's own coordinates when it has a transform (-s 2: P / 2).  A
 * brightfunc on the sun's light scales its emission by the value for the
 * shadow ray's direction.
 */
static void
test_colorfunc(void **state)
{
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	double th = 30 * NUM_DEGREE, lx = sin(th), E, rgb[3];
	static const struct { double x, y; } pts[] = {
		{ 0.5, 0.5 }, { 1.5, 0.5 }, { 2.5, 3.5 }, { -1.2, -2.3 },
	};
	char text[2048];
	trender f;
	size_t i;

	(void)state;
	snprintf(text, sizeof text,
		"void brightfunc sund 2 .4+2*Dx . 0 0\n"
		"sund light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 %.17g 0 %.17g 0.5\n"
		"void colorfunc checker 6 "
		"if(sin(PI*Px)*sin(PI*Py),1,.2) if(sin(PI*Px),1,.5) 1 . -s 2 0 0\n"
		"checker plastic floorm 0 0 5 .6 .5 .4 0 0\n"
		"floorm polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n",
		lx, cos(th));
	trender_setup(&f, text, NULL);
	E = 1000 * (.4 + 2 * lx) * omega * cos(th);
	for (i = 0; i < sizeof pts / sizeof pts[0]; i++) {
		double x = pts[i].x / 2, y = pts[i].y / 2;
		double pr = sin(NUM_PI * x) * sin(NUM_PI * y) > 0 ? 1 : .2;
		double pg = sin(NUM_PI * x) > 0 ? 1 : .5;

		ray(&f, v3(pts[i].x, pts[i].y, 3), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], .6 * pr * E / NUM_PI, 0, 1e-12);
		assert_close(rgb[1], .5 * pg * E / NUM_PI, 0, 1e-12);
		assert_close(rgb[2], .4 * E / NUM_PI, 0, 1e-12);
	}
	trender_teardown(&f);
}

/*
 * brightfunc on a glow sky (gensky's way): an escaping ray reads the
 * glow's radiance times the function of its direction; on a light
 * polygon the eye reads the emission times the function of the point;
 * on glass it colours the transmission only.
 */
static void
test_brightfunc(void **state)
{
	double rgb[3], T, R;
	char text[2048];
	trender f;
	int k;

	(void)state;
	trender_setup(&f,
		"void brightfunc skyfunc 2 .3+.7*Dz*Dz . 0 0\n"
		"skyfunc glow skyg 0 0 4 .5 .6 .9 0\n"
		"skyg source sky 0 0 4 0 0 1 180\n"
		"void brightfunc panel 2 1+Px*Px . 0 0\n"
		"panel light lamp 0 0 3 10 20 30\n"
		"lamp polygon p 0 0 12 -1 -1 5 -1 1 5 1 1 5 1 -1 5\n", NULL);
	for (k = 0; k < 3; k++) {
		vec3 d = v3(0.3 * k, -0.2, 1);
		double col[3] = { .5, .6, .9 };

		v3_normalize(&d);
		ray(&f, v3(3, 0, 0), d, 0, rgb);
		assert_close(rgb[k], col[k] * (.3 + .7 * d.z * d.z), 0, 1e-12);
	}
	ray(&f, v3(0.5, 0, 0), v3(0, 0, 1), 0, rgb);
	assert_close(rgb[0], 10 * 1.25, 0, 1e-12);
	assert_close(rgb[2], 30 * 1.25, 0, 1e-12);
	trender_teardown(&f);

	snprintf(text, sizeof text, "%s"
		"void colorfunc tint 4 .5 1 Px . 0 0\n"
		"tint glass pane 0 0 3 .9 .9 .9\n"
		"pane polygon p 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
		"void glow back 0 0 4 1 1 1 0\n"
		"back polygon below 0 0 12 -50 -50 -1 50 -50 -1 50 50 -1 -50 50 -1\n"
		"void glow top 0 0 4 2 2 2 0\n"
		"top polygon above 0 0 12 -50 -50 3 -50 50 3 50 50 3 50 -50 3\n");
	trender_setup(&f, text, NULL);
	ray(&f, v3(0.25, 0, 1), v3(0, 0, -1), 0, rgb);
	sheet(1.52, .9, 1, &T, &R);
	assert_close(rgb[0], .5 * T + 2 * R, 0, 1e-12);
	assert_close(rgb[1], T + 2 * R, 0, 1e-12);
	assert_close(rgb[2], .25 * T + 2 * R, 0, 1e-12);
	trender_teardown(&f);
}

/* ---- spotlight ------------------------------------------------------------ */

/*
 * A tiny spotlight disc of area A and radiance L lights a floor point a
 * distance d away with E = L A cos_s cos_f / (d + flen)^2 inside its cone (the
 * aim vector's length flen puts the focus behind it, srcsupp.c) and not
 * at all outside; the eye sees it only from within the cone.
 */
static void
test_spotlight(void **state)
{
	static const double xs[] = { 0, 0.5, 1.0, 1.2, 2 };
	double L = 5e6, r = 1e-3, A = NUM_PI * r * r, flen = 2, rgb[3];
	double half = 20 * NUM_DEGREE;
	trender f;
	size_t i;

	(void)state;
	trender_setup(&f,
		"void spotlight spot 0 0 7 5e6 5e6 5e6 40 0 0 -2\n"
		"spot ring lamp 0 0 8 0 0 3 0 0 -1 0 0.001\n"
		"void spotlight wide 0 0 7 10 10 10 90 1 0 -1\n"
		"wide polygon panel 0 0 12 5 -1 3 5 1 3 7 1 3 7 -1 3\n"
		"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
		"grey polygon floor 0 0 12 -4 -4 0 4 -4 0 4 4 0 -4 4 0\n", NULL);
	for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
		double d = sqrt(xs[i] * xs[i] + 9), c = 3 / d;
		double E = atan(xs[i] / 3) < half ?
			L * A * c * c / num_sq(d + flen) : 0;

		ray(&f, v3(xs[i], 0, 1), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], .5 * E / NUM_PI, 1e-15, 1e-5);
	}
	/* the panel aims 45 degrees off the vertical toward +x with a cone
	 * of 90 degrees: seen from below it shows within the cone (its
	 * light runs toward +x) and is black straight up */
	ray(&f, v3(6, 0, 2), v3(-0.5, 0, 1), 0, rgb);
	assert_close(rgb[1], 10, 0, 1e-12);
	ray(&f, v3(6, 0, 2), v3(0, 0, 1), 0, rgb);
	assert_close(rgb[1], 0, 1e-15, 0);
	trender_teardown(&f);
	refused("void spotlight s 0 0 7 1 1 1 0 0 0 -1\n", 1, "cone angle");
	refused("void spotlight s 0 0 7 1 1 1 30 0 0 0\n", 1, "aim vector");
}

/* ---- illum ---------------------------------------------------------------- */

/*
 * An illum is a light source for the direct term only: a tiny window of
 * area A and radiance L straight above a floor point at height h lights
 * it with E = L A / h^2; every other ray meets its alternate material, or
 * passes on when that is void (the eye sees the glow behind it).  Shadow
 * rays toward other sources pass a void illum.
 */
static void
test_illum(void **state)
{
	double A = 1e-4, L = 1e4, h = 2, rgb[3], T, R;
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	trender f;

	(void)state;
	trender_setup(&f,
		"void glow back 0 0 4 3 3 3 0\n"
		"back polygon above 0 0 12 -50 -50 5 -50 50 5 50 50 5 50 -50 5\n"
		"void illum win 0 0 3 1e4 1e4 1e4\n"
		"win polygon w 0 0 12 -.005 -.005 2 -.005 .005 2 .005 .005 2 "
		".005 -.005 2\n"
		"void glass clear 0 0 3 .9 .9 .9\n"
		"void illum win2 1 clear 0 3 1e4 1e4 1e4\n"
		"win2 polygon w2 0 0 12 2.995 -.005 2 2.995 .005 2 3.005 .005 2 "
		"3.005 -.005 2\n"
		"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
		"grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n", NULL);
	/* the floor under the windows: both light it (the other one at a
	 * slant, 3 away: E = L A cos^2 / d^2 with cos = h / d) */
	ray(&f, v3(0, 0, 1), v3(0, 0, -1), 0, rgb);
	assert_close(rgb[0], .5 / NUM_PI * (L * A / (h * h) +
		L * A * (h * h / 13) / 13), 0, 1e-4);
	/* the eye sees through the void one, and the glow through the glass
	 * one, with the floor in its mirror */
	ray(&f, v3(0, 0, 1), v3(0, 0, 1), 0, rgb);
	assert_close(rgb[0], 3, 0, 1e-12);
	sheet(1.52, .9, 1, &T, &R);
	{
		double fl[3];

		ray(&f, v3(3, 0, 1), v3(0, 0, -1), 0, fl);
		ray(&f, v3(3, 0, 1), v3(0, 0, 1), 0, rgb);
		assert_close(rgb[0], 3 * T + R * fl[0], 0, 1e-9);
	}
	trender_teardown(&f);
	/* a sun's shadow rays pass a void illum and meet a glass one (dark
	 * illums, so that only the sun lights the floor) */
	trender_setup(&f,
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 0 1 0.5\n"
		"void illum win 0 0 3 0 0 0\n"
		"win polygon w 0 0 12 -1 -1 1 -1 1 1 1 1 1 1 -1 1\n"
		"void glass clear 0 0 3 .9 .9 .9\n"
		"void illum win2 1 clear 0 3 0 0 0\n"
		"win2 polygon w2 0 0 12 2 -1 1 2 1 1 4 1 1 4 -1 1\n"
		"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
		"grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n", NULL);
	ray(&f, v3(0, 0, .5), v3(0, 0.01, -1), 0, rgb);
	assert_close(rgb[0], .5 / NUM_PI * 1000 * omega, 0, 1e-9);
	ray(&f, v3(3, 0, .5), v3(0, 0.01, -1), 0, rgb);
	assert_close(rgb[0], .5 / NUM_PI * 1000 * omega * T, 0, 1e-9);
	trender_teardown(&f);
	refused("void illum i 1 nothing 0 3 1 1 1\n", 1, "no modifier 'nothing'");
}

/* ---- mixfunc -------------------------------------------------------------- */

/*
 * A mixfunc of two plastics reads k L_fore + (1 - k) L_back with the
 * coefficient clamped to [0, 1] (each Lambertian under the sun: rho E /
 * pi); of two patterns, the material with the mixed pattern colour; with
 * a void side, that share of a shadow ray passes it.
 */
static void
test_mixfunc(void **state)
{
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	double E = 1000 * omega, rgb[3];
	static const double xs[] = { -0.5, 0.25, 0.6, 1.5 };
	trender f;
	size_t i;

	(void)state;
	trender_setup(&f,
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 0 1 0.5\n"
		"void plastic red 0 0 5 .7 .1 .1 0 0\n"
		"void plastic blue 0 0 5 .1 .2 .8 0 0\n"
		"void mixfunc ramp 4 red blue Px . 0 0\n"
		"ramp polygon floor 0 0 12 -3 -3 0 3 -3 0 3 3 0 -3 3 0\n"
		"void colorfunc c1 4 1 .5 .25 . 0 0\n"
		"void colorfunc c2 4 .2 1 1 . 0 0\n"
		"void mixfunc pmix 4 c1 c2 .3 . 0 0\n"
		"pmix plastic grey 0 0 5 .6 .6 .6 0 0\n"
		"grey polygon floor2 0 0 12 5 -3 0 9 -3 0 9 3 0 5 3 0\n"
		"void mixfunc holes 4 void red .4 . 0 0\n"
		"holes polygon roof 0 0 12 5 -1 1 7 -1 1 7 1 1 5 1 1\n", NULL);
	for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
		double k = xs[i] < 0 ? 0 : xs[i] > 1 ? 1 : xs[i];

		ray(&f, v3(xs[i], 0, 3), v3(0, 0.001, -1), 0, rgb);
		assert_close(rgb[0], (k * .7 + (1 - k) * .1) * E / NUM_PI, 0, 1e-9);
		assert_close(rgb[2], (k * .1 + (1 - k) * .8) * E / NUM_PI, 0, 1e-9);
	}
	/* the pattern mixture, in the open and under the holed roof */
	ray(&f, v3(8, 0, 3), v3(0, 0.001, -1), 0, rgb);
	assert_close(rgb[1], .6 * (.3 * .5 + .7 * 1) * E / NUM_PI, 0, 1e-9);
	ray(&f, v3(6, 0, .5), v3(0, 0.001, -1), 0, rgb);
	assert_close(rgb[0], .6 * (.3 + .7 * .2) * E / NUM_PI * .4, 0, 1e-9);
	trender_teardown(&f);
	refused("void mixfunc m 4 a void .5 .\n0\n0\n", 1, "no modifier 'a'");
	refused("void texfunc t 4 0 0 0 . 0 0\nvoid plastic p 0 0 5 1 1 1 0 0\n"
		"t mixfunc m 4 p void .5 . 0 0\n", 3, "takes no modifier");
}

/* ---- data patterns ---------------------------------------------------------- */

static char data_dir[64];

static void
write_file(const char *name, const char *text)
{
	char path[128];
	FILE *fp;

	snprintf(path, sizeof path, "%s/%s", data_dir, name);
	fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	fclose(fp);
}

static void
remove_file(const char *name)
{
	char path[128];

	snprintf(path, sizeof path, "%s/%s", data_dir, name);
	unlink(path);
}

/* Lambertian floor under a 0.5 degree sun at 45 degrees from the zenith:
 * rho E / pi with E = L omega cos. */
static double
floor_value(double rho)
{
	double half = 0.25 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));

	return rho / NUM_PI * 1000 * omega * cos(45 * NUM_DEGREE);
}

/*
 * brightdata: the sun's light through a 1-D table over the angle from
 * the zenith (0, 30, 60, 90 degrees: 1 .8 .4 .1), at 45 degrees the mean
 * of .8 and .4; colordata: a floor's colour from a 2-D table with listed
 * points along y, interpolated bilinearly by hand, and beyond the table
 * extrapolated one interval, then tapering as 1 / distance (data.c):
 * at x = 7 (grid index 3.5 of 0..2, the last interval i = 1),
 * c0 = 1 / (i - 1 - 3.5), c1 = -2 c0.
 */
static void
test_data_patterns(void **state)
{
	static const double v[3][4] = {
		{ 1, .5, .8, .2 }, { .3, .9, .1, .6 }, { .7, .7, .7, .1 },
	};
	double rgb[3], E = floor_value(1), b = .6;
	char text[2048];
	render_opts o;
	trender f;

	(void)state;
	strcpy(data_dir, "/tmp/test_scenetypesXXXXXX");
	assert_non_null(mkdtemp(data_dir));
	write_file("p.cal", "one(v) = v;\nrr(r, g, b) = r;\ngg(g) = 2*g;\n"
		"bb(r, g, b) = b;\nang = acos(Dz)*180/PI;\n");
	write_file("lamp.dat", "# from the zenith\n1\n0 90 4\n1 .8 .4 .1\n");
	write_file("tint.dat", "2\n0 4 3\n0 0 4 -1 1 2.5 4\n"
		"1 .5 .8 .2\n.3 .9 .1 .6\n.7 .7 .7 .1\n");
	write_file("bad.dat", "2\n0 4 3\n0 0 4 -1 1 2.5 4\n1 .5\n");
	render_opts_default(&o);
	o.raypath = data_dir;
	snprintf(text, sizeof text,
		"void brightdata lampd 4 one lamp.dat p.cal ang 0 0\n"
		"lampd light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 %.17g 0 %.17g 0.5\n"
		"void colordata tint 9 rr gg bb tint.dat tint.dat tint.dat p.cal "
		"Px Py 0 0\n"
		"tint plastic floorm 0 0 5 1 1 1 0 0\n"
		"floorm polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n",
		sin(45 * NUM_DEGREE), cos(45 * NUM_DEGREE));
	trender_setup(&f, text, &o);
	{
		/* x = 1 (grid index 0.5), y = 1.75 (halfway 1 .. 2.5) */
		double tx = 0.5, ty = 0.5, want = 0;
		int i, j;

		for (i = 0; i < 2; i++)
			for (j = 1; j < 3; j++)
				want += (i ? tx : 1 - tx) * (j == 2 ? ty : 1 - ty) * v[i][j];
		ray(&f, v3(1, 1.75, 3), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], b * want * E, 0, 1e-9);
		assert_close(rgb[1], b * 2 * want * E, 0, 1e-9);
	}
	{
		/* x = 7, y = -1: the first column, tapered beyond x's end */
		double c0 = 1 / (1 - 1 - 3.5), c1 = -2 * c0;

		ray(&f, v3(7, -1, 3), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[2], b * (c0 * v[1][0] + c1 * v[2][0]) * E, 0,
			1e-9);
	}
	trender_teardown(&f);

	/* colorpict: a 3 x 2 picture; the shorter side runs 0 .. 1 (up),
	 * the longer 0 .. 1.5 (across), pixel centres at the grid points */
	{
		img_image im;
		char path[128];
		err_rec e;
		int k;

		assert_int_equal(img_alloc(&im, 3, 2, &e), ERR_OK);
		for (k = 0; k < 18; k++)
			im.rgb[k] = (float)(0.125 * (k + 1));
		snprintf(path, sizeof path, "%s/p.hdr", data_dir);
		assert_int_equal(img_write(path, &im, NULL, &e), ERR_OK);
		trender_setup(&f,
			"void light sun 0 0 3 1000 1000 1000\n"
			"sun source s 0 0 4 .70710678118654752 0 .70710678118654752 "
			"0.5\n"
			"void colorpict pict 7 rr gg bb p.hdr p.cal Px Py 0 0\n"
			"pict plastic floorm 0 0 5 1 1 1 0 0\n"
			"floorm polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n",
			&o);
		/* the bottom left pixel (row 1 of the file, top down) at (0, 0),
		 * the top right at (1.5, 1), halfway between the bottom middle
		 * and right pixels at (1.125, 0) */
		ray(&f, v3(0, 0, 3), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[0], (double)im.rgb[9] * E, 0, 1e-2);
		ray(&f, v3(1.5, 1, 3), v3(0, 0, -1), 0, rgb);
		assert_close(rgb[2], (double)im.rgb[8] * E, 0, 1e-2);
		ray(&f, v3(1.125, 0, 3), v3(0, 0, -1), 0, rgb);
		/* gg doubles its own channel */
		assert_close(rgb[1], ((double)im.rgb[13] + (double)im.rgb[16]) *
			E, 0, 1e-2);
		trender_teardown(&f);
		img_free(&im);
		remove_file("p.hdr");
	}
	{
		scene sc;
		render_ctx *c;
		err_rec e;
		const char *bad =
			"void colordata tint 9 rr gg bb bad.dat bad.dat bad.dat p.cal "
			"Px Py 0 0\n"
			"tint plastic floorm 0 0 5 1 1 1 0 0\n"
			"floorm polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n";

		scene_init(&sc);
		assert_int_equal(scene_read_text(&sc, bad, strlen(bad), "t.rad",
			NULL, &e), ERR_OK);
		assert_int_equal(render_new(&c, &sc, &o, &e), ERR_INPUT);
		assert_int_equal(e.line, 1);
		assert_non_null(strstr(e.msg, "ends before its value"));
		scene_free(&sc);
	}
	remove_file("p.cal");
	remove_file("lamp.dat");
	remove_file("tint.dat");
	remove_file("bad.dat");
	rmdir(data_dir);
}

/* ---- quoted words ----------------------------------------------------------- */

/* Quotes enclose any part of a word and are not part of it (ies2rad
 * writes 'void' brightdata 'lamp_dist'); an open quote is an error at
 * its line. */
static void
test_quoted_words(void **state)
{
	static const char text[] =
		"'void' \"plastic\" 'a b'c 0 0 5 .5 .5 .5 0 0\n"
		"'a bc' sphere s 0 0 4 0 0 0 1\n";
	scene s;
	err_rec e;

	(void)state;
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, text, strlen(text), "t.rad", NULL,
		&e), ERR_OK);
	assert_int_equal(s.nmat, 1);
	assert_string_equal(s.mat[0].name, "a bc");
	assert_int_equal(s.surf[0].modifier, 0);
	scene_free(&s);
	refused("void plastic 'open 0 0 5 .5 .5 .5 0 0\n", 1, "closing '");
	refused("void plastic m 0 0 5 .5 .5 .5 0 0\nm sphere '' 0 0 4 0 0 0 1\n",
		2, "empty quoted word");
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
		cmocka_unit_test(test_colorfunc),
		cmocka_unit_test(test_brightfunc),
		cmocka_unit_test(test_spotlight),
		cmocka_unit_test(test_illum),
		cmocka_unit_test(test_mixfunc),
		cmocka_unit_test(test_data_patterns),
		cmocka_unit_test(test_quoted_words),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
