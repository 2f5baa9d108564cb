/*
 * Tests of the renderer against closed forms: Lambertian surfaces under
 * distant and spherical sources, the plastic highlight formula of
 * radiance.md section 2, mirrors, sky light, views, geometry, and the
 * independence of pictures from the thread count.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "render/render_int.h"
#include "scene/scene.h"
#include "testutil_render.h"

/* Mean of n rays with different seeds. */
static void
trace_mean(trender *f, vec3 org, vec3 dir, int n, double rgb[3])
{
	int i, k;

	rgb[0] = rgb[1] = rgb[2] = 0;
	for (i = 0; i < n; i++) {
		double v[3];
		err_rec e;

		assert_int_equal(render_ray(f->c, org, dir, (unsigned long)i, v, &e),
			ERR_OK);
		for (k = 0; k < 3; k++)
			rgb[k] += v[k] / n;
	}
}

static const char floor_src[] =
	"void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
	"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n";

/* E = L omega cos(theta) for a distant source sampled at its centre, and a
 * Lambertian surface reflects rho E / pi. */
static void
test_lambert_distant(void **state)
{
	static const double theta_deg[] = { 0, 30, 60, 85 };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof theta_deg / sizeof theta_deg[0]; i++) {
		double th = theta_deg[i] * NUM_DEGREE, half = 0.5 / 2 * NUM_DEGREE;
		double omega = 2 * NUM_PI * (1 - cos(half)), L = 1000, rgb[3];
		double rho[3] = { 0.6, 0.5, 0.4 };
		char text[1024];
		trender f;
		render_stats st;
		int k;

		snprintf(text, sizeof text, "%s"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 %.17g 0 %.17g 0.5\n", floor_src,
			L, L, L, sin(th), cos(th));
		trender_setup(&f, text, NULL);
		trace_mean(&f, v3(1, 2, 5), v3(-0.1, 0.2, -1), 1, rgb);
		for (k = 0; k < 3; k++)
			assert_close(rgb[k], rho[k] / NUM_PI * L * omega * cos(th),
				0, 1e-12);
		/* the floor is the only possible occluder and is planar */
		render_get_stats(f.c, &st);
		assert_true(st.shadow == 0 && st.shadow_skipped == 1);
		trender_teardown(&f);
	}
}

/* The same floor with a ball in the way is in shadow; one beside it is
 * not, and shadow rays are now traced. */
static void
test_shadow(void **state)
{
	trender f;
	render_stats st;
	double rgb[3];

	(void)state;
	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 0 1 0.5\n"
		"grey sphere ball 0 0 4 0 0 2 1\n", NULL);
	trace_mean(&f, v3(0.1, 0, 5), v3(0, -1, -1), 1, rgb); /* beside */
	assert_true(rgb[0] > 0);
	/* a grazing ray under the ball onto its shadow */
	trace_mean(&f, v3(3, 0, 0.1), v3(-1, 0, -0.03), 1, rgb);
	assert_close(rgb[0], 0, 0, 0);
	render_get_stats(f.c, &st);
	assert_true(st.shadow >= 2);
	trender_teardown(&f);
}

/* A sphere of radius R at distance D on the normal of a point gives
 * E = pi L (R/D)^2; off the normal by theta (sphere above the horizon)
 * E = pi L (R/D)^2 cos(theta). */
static void
test_sphere_light(void **state)
{
	static const double theta_deg[] = { 0, 40, 70 };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof theta_deg / sizeof theta_deg[0]; i++) {
		double th = theta_deg[i] * NUM_DEGREE, R = 0.5, D = 3, L = 100;
		double E = NUM_PI * L * R * R / (D * D) * cos(th), rgb[3];
		render_opts o;
		char text[1024];
		trender f;

		render_opts_default(&o);
		o.light_samples = 256;
		snprintf(text, sizeof text, "%s"
			"void light bulb 0 0 3 %g %g %g\n"
			"bulb sphere lamp 0 0 4 %.17g 0 %.17g %g\n", floor_src,
			L, L, L, D * sin(th), D * cos(th), R);
		trender_setup(&f, text, &o);
		/* look at the origin from the side away from the lamp */
		trace_mean(&f, v3(-1, -1, 1), v3(1, 1, -1), 16, rgb);
		assert_close(rgb[0], 0.6 / NUM_PI * E, 0, 2e-3);
		assert_close(rgb[2], 0.4 / NUM_PI * E, 0, 2e-3);
		trender_teardown(&f);
	}
}

/* radiance.md section 2, written out independently of the model code. */
static double
gmd_formula(vec3 l, vec3 v, vec3 n, double a2)
{
	vec3 h = v3_add(l, v);
	double hn = v3_dot(h, n), hh = v3_dot(h, h);

	return exp(-(hh - hn * hn) / (hn * hn * a2)) * hh /
		(NUM_PI * a2 * hn * hn * hn * hn);
}

/* Plastic and metal under a distant source: the pixel equals
 * L omega cos_l [C (1 - s)/pi + S f_s], with alpha^2 widened by
 * omega/(4 pi) on the flat floor but not on the ball. */
static void
test_plastic_highlight(void **state)
{
	static const struct {
		const char *type;
		double spec, rough;
		int flat;
	} cases[] = {
		{ "plastic", 0.05, 0.05, 1 }, { "plastic", 0.05, 0.05, 0 },
		{ "plastic", 0.3, 0.1, 1 },   /* glossy ray traced, sees black */
		{ "metal", 0.8, 0.08, 0 },    { "metal", 0.1, 0.02, 1 },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double C[3] = { 0.7, 0.5, 0.3 }, L = 5000, s = cases[i].spec;
		double half = 1.0 / 2 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
		double a2 = cases[i].rough * cases[i].rough, rgb[3], fs;
		vec3 l = v3(0, -0.6, 0.8), org, dir, p, n, v;
		char text[1024];
		trender f;
		int k;

		if (cases[i].flat) {
			p = v3(0.3, 0.4, 0);
			n = v3(0, 0, 1);
			a2 += omega / (4 * NUM_PI);
		} else {
			p = v3_add(v3(5, 5, 1), v3_scale(v3(0.1, -0.2, 1),
				1 / v3_len(v3(0.1, -0.2, 1))));
			n = v3_sub(p, v3(5, 5, 1));
		}
		/* view from the mirror direction, a little off */
		dir = v3(0.05, -0.6, -0.75);
		v3_normalize(&dir);
		org = v3_sub(p, v3_scale(dir, 4));
		v = v3_scale(dir, -1);
		fs = gmd_formula(l, v, n, a2);
		snprintf(text, sizeof text,
			"void %s mat 0 0 5 %g %g %g %g %g\n"
			"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
			"mat sphere ball 0 0 4 5 5 1 1\n"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 0 -0.6 0.8 1\n", cases[i].type,
			C[0], C[1], C[2], s, cases[i].rough, L, L, L);
		trender_setup(&f, text, NULL);
		trace_mean(&f, org, dir, 1, rgb);
		for (k = 0; k < 3; k++) {
			double S = strcmp(cases[i].type, "metal") == 0 ? C[k] * s : s;
			double want = L * omega * v3_dot(l, n) *
				(C[k] * (1 - s) / NUM_PI + S * fs);

			assert_close(rgb[k], want, 0, 1e-9);
		}
		trender_teardown(&f);
	}
}

/*
 * Smooth plastic and metal with a specularity of at least 0.017999: the
 * mirror takes s + F(cos_v)(1 - s) with F(c) = exp(-5.85 c) - 0.00287989916,
 * and each light's diffuse part is further reduced by 1 - F(cos_l) at its
 * own angle (normal.c's dirnorm), giving
 *	L omega cos_l C (1 - s_v) (1 - F(cos_l)) / pi.
 * Below the threshold neither happens: L omega cos_l C (1 - s) / pi.  The
 * first case is the tile that read 1.545e-3 before (rtrace: 8.717948e-4,
 * red, with the light at cosine 0.142 and L = 1000).
 */
static void
test_smooth_fresnel(void **state)
{
	static const struct {
		const char *type;
		double spec, cl;
	} cases[] = {
		{ "plastic", 0.05, 0.142 }, { "metal", 0.5, 0.6 },
		{ "plastic", 0.017999, 0.3 }, { "plastic", 0.0179, 0.3 },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double C[3] = { 0.6, 0.5, 0.4 }, L = 1000, s = cases[i].spec;
		double cl = cases[i].cl, sl = sqrt(1 - cl * cl);
		double omega = 2 * NUM_PI * (1 - cos(0.25 * NUM_DEGREE));
		vec3 dir = v3(0, 0.5, -1), org = v3(0, -0.5, 1);
		double cv = 1 / v3_len(dir), rgb[3], sv = s, fl = 0;
		char text[1024];
		trender f;
		int k;

		if (s >= 0.017999) {
			sv = s + (exp(-5.85 * cv) - 0.00287989916) * (1 - s);
			fl = exp(-5.85 * cl) - 0.00287989916;
		}
		snprintf(text, sizeof text,
			"void %s tile 0 0 5 %g %g %g %.17g 0\n"
			"tile polygon t 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 %.17g 0 %.17g 0.5\n", cases[i].type,
			C[0], C[1], C[2], s, L, L, L, sl, cl);
		trender_setup(&f, text, NULL);
		trace_mean(&f, org, dir, 1, rgb);
		for (k = 0; k < 3; k++) {
			double want = L * omega * cl * C[k] * (1 - sv) * (1 - fl) /
				NUM_PI;

			assert_close(rgb[k], want, 0, 1e-9);
		}
		if (i == 0)
			assert_close(rgb[0], 8.717948e-4, 0, 1e-6);
		trender_teardown(&f);
	}
}

/* Radiance's aniso.c lobe, written out from its documentation: h = l + v,
 * exp(-[(h.u)^2/au2 + (h.v)^2/av2] / (h.n)^2) h.h / (pi (h.n)^4
 * sqrt(au2 av2)), u the orientation projected onto the surface. */
static double
aniso_formula(vec3 l, vec3 v, vec3 n, vec3 u, double au2, double av2)
{
	vec3 h = v3_add(l, v), w = v3_cross(n, u);
	double hn = v3_dot(h, n), hu, hw;

	v3_normalize(&w);
	u = v3_cross(w, n);
	hu = v3_dot(h, u);
	hw = v3_dot(h, w);
	return exp(-(hu * hu / au2 + hw * hw / av2) / (hn * hn)) * v3_dot(h, h) /
		(NUM_PI * hn * hn * hn * hn * sqrt(au2 * av2));
}

/*
 * plastic2 and metal2 under a 1 degree sun: the pixel is
 * L omega cos_l [C (1 - s)/pi + S f] with f the anisotropic lobe, both
 * roughnesses widened by omega/(4 pi) on the floor (not on the ball), S = s
 * or C s, and no Fresnel estimate.  The orientation comes from constants,
 * from expressions of the ray (Py in the function's own coordinates after
 * "-t 0 5 0"), through a rotation ("-rz 90" turns y into -x, the same
 * axis as "1 0 0"); one along the normal cannot orient the lobe, which
 * becomes isotropic with the mean square roughness.
 */
static void
test_aniso(void **state)
{
	static const struct {
		const char *type, *orient;
		int ball, punt;
		double ux, uy;          /* expected u at the floor point */
	} cases[] = {
		{ "plastic2", "4 1 0 0 .", 0, 0, 1, 0 },
		{ "metal2", "6 0 1 0 . -rz 90", 0, 0, 1, 0 },
		{ "plastic2", "4 0 1 0 .", 0, 0, 0, 1 },
		{ "plastic2", "8 Py 1 0 . -t 0 5 0", 0, 0, 0.4 - 5, 1 },
		{ "metal2", "4 1 0 0 .", 1, 0, 1, 0 },
		{ "plastic2", "4 0 0 1 .", 0, 1, 1, 0 },
	};
	double C[3] = { 0.7, 0.5, 0.3 }, L = 5000, s = 0.08, au = 0.05, av = 0.2;
	double omega = 2 * NUM_PI * (1 - cos(0.5 * NUM_DEGREE));
	vec3 l = v3(0, -0.6, 0.8);
	double first = 0;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double au2 = au * au, av2 = av * av, rgb[3], f;
		vec3 p, n, dir, v, u = v3(cases[i].ux, cases[i].uy, 0);
		char text[1024];
		trender f_;
		int k, metal = strcmp(cases[i].type, "metal2") == 0;

		if (cases[i].ball) {
			n = v3(0.1, -0.2, 1);
			v3_normalize(&n);
			p = v3_add(v3(5, 5, 1), n);
		} else {
			p = v3(0.3, 0.4, 0);
			n = v3(0, 0, 1);
			au2 += omega / (4 * NUM_PI);
			av2 += omega / (4 * NUM_PI);
		}
		if (cases[i].punt)
			au2 = av2 = 0.5 * (au2 + av2);
		dir = v3(0.08, -0.6, -0.75);
		v3_normalize(&dir);
		v = v3_scale(dir, -1);
		f = aniso_formula(l, v, n, u, au2, av2);
		snprintf(text, sizeof text,
			"void %s mat %s 0 6 %g %g %g %g %g %g\n"
			"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
			"mat sphere ball 0 0 4 5 5 1 1\n"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 0 -0.6 0.8 1\n", cases[i].type,
			cases[i].orient, C[0], C[1], C[2], s, au, av, L, L, L);
		trender_setup(&f_, text, NULL);
		trace_mean(&f_, v3_sub(p, v3_scale(dir, 4)), dir, 1, rgb);
		for (k = 0; k < 3; k++) {
			double S = metal ? C[k] * s : s;
			double want = L * omega * v3_dot(l, n) *
				(C[k] * (1 - s) / NUM_PI + S * f);

			assert_close(rgb[k], want, 0, 1e-9);
		}
		/* the orientation matters here: u along y reads otherwise */
		if (i == 0)
			first = rgb[0];
		if (i == 2)
			assert_true(fabs(rgb[0] - first) > 0.05 * first);
		trender_teardown(&f_);
	}
}

/* Bad orientations and transforms are refused with the material's
 * location; roughness 0 is refused when read. */
static void
test_aniso_errors(void **state)
{
	static const struct {
		const char *text, *msg;
	} cases[] = {
		{ "void plastic2 m 5 1 0 0 . -q 0 6 .5 .5 .5 .05 .05 .2\n",
		  "unknown argument '-q'" },
		{ "void plastic2 m 5 1 0 0 . -rx 0 6 .5 .5 .5 .05 .05 .2\n",
		  "-rx needs a number" },
		{ "void plastic2 m 6 1 0 0 . -s 0 0 6 .5 .5 .5 .05 .05 .2\n",
		  "-s 0" },
		{ "void plastic2 m 4 1 0 0 nofile.cal 0 6 .5 .5 .5 .05 .05 .2\n",
		  "nofile.cal" },
		{ "void plastic2 m 4 1 0 zz . 0 6 .5 .5 .5 .05 .05 .2\n",
		  "zz" },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		char text[512];
		render_opts o;
		render_ctx *c = NULL;
		scene s;
		err_rec e;

		render_opts_default(&o);
		snprintf(text, sizeof text, "%s"
			"m sphere b 0 0 4 0 0 0 1\n", cases[i].text);
		scene_init(&s);
		assert_int_equal(scene_read_text(&s, text, strlen(text), "a.rad",
			NULL, &e), ERR_OK);
		assert_int_not_equal(render_new(&c, &s, &o, &e), ERR_OK);
		if (strstr(e.msg, cases[i].msg) == NULL)
			fail_msg("'%s' lacks '%s'", e.msg, cases[i].msg);
		assert_int_equal(strncmp(e.file, "a.rad", 5), 0);
		assert_null(c);
		scene_free(&s);
	}
}

/* A mirror shows the light behind the eye in its own colour, and its
 * back is black. */
static void
test_mirror(void **state)
{
	trender f;
	double rgb[3];

	(void)state;
	trender_setup(&f, "void mirror m 0 0 3 0.5 0.6 0.7\n"
		"m polygon glass 0 0 12 -1 5 -1 1 5 -1 1 5 1 -1 5 1\n"
		"void light bulb 0 0 3 1 2 3\n"
		"bulb sphere lamp 0 0 4 0 -5 0 1\n", NULL);
	/* the polygon's vertices run counter-clockwise seen from -y */
	trace_mean(&f, v3(0, 0, 0), v3(0, 1, 0), 1, rgb);
	assert_close(rgb[0], 0.5 * 1, 0, 1e-15);
	assert_close(rgb[1], 0.6 * 2, 0, 1e-15);
	assert_close(rgb[2], 0.7 * 3, 0, 1e-15);
	trace_mean(&f, v3(0, 10, 0), v3(0, -1, 0), 1, rgb);
	assert_close(rgb[0] + rgb[1] + rgb[2], 0, 0, 0);
	trender_teardown(&f);
}

/* Under a uniform glow sky of radiance Ls a Lambertian floor with one
 * bounce reflects rho Ls: every cosine-weighted ambient ray sees the sky.
 * A light source is black to ambient rays (counted in the direct term):
 * -ab 1 adds nothing under the sun alone. */
static void
test_sky_and_ambient(void **state)
{
	render_opts o;
	trender f;
	double rgb[3], rgb0[3];

	(void)state;
	render_opts_default(&o);
	o.ab = 1;
	o.ad = 16;
	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void glow skyglow 0 0 4 2 3 4 0\n"
		"skyglow source sky 0 0 4 0 0 1 180\n", &o);
	trace_mean(&f, v3(0, 0, 1), v3(0.1, 0.2, -1), 1, rgb);
	assert_close(rgb[0], 0.6 * 2, 0, 1e-12);
	assert_close(rgb[2], 0.4 * 4, 0, 1e-12);
	/* the sky itself is seen by an eye ray */
	trace_mean(&f, v3(0, 0, 1), v3(0, 0, 1), 1, rgb);
	assert_close(rgb[1], 3, 0, 0);
	trender_teardown(&f);

	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void light sun 0 0 3 1e6 1e6 1e6\n"
		"sun source s 0 0 4 0 0 1 30\n", &o);
	trace_mean(&f, v3(0, 0, 1), v3(0.1, 0.2, -1), 1, rgb);
	trender_teardown(&f);
	o.ab = 0;
	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void light sun 0 0 3 1e6 1e6 1e6\n"
		"sun source s 0 0 4 0 0 1 30\n", &o);
	trace_mean(&f, v3(0, 0, 1), v3(0.1, 0.2, -1), 1, rgb0);
	trender_teardown(&f);
	/* the 30 degree sun is sampled over its cone: same seeds, same
	 * direct samples only if ambient rays used no random numbers, so
	 * compare statistically */
	assert_true(rgb[0] > 0);
	assert_close(rgb[0], rgb0[0], 0, 0.05);
}

/* rpict's resolution rule and the view geometry. */
static void
test_view(void **state)
{
	render_view v;
	vec3 o, d;
	int x = 512, y = 512;
	char w0[] = "-vh", w1[] = "60", w2[] = "-vv", w3[] = "45", w4[] = "-vd",
		w5[] = "1", w6[] = "0", w7[] = "0", w8[] = "-vtl";
	char *args[] = { w0, w1, w2, w3, w4, w5, w6, w7 };
	err_rec e;

	(void)state;
	render_view_default(&v);
	assert_int_equal(render_view_option(&v, 2, args, &e), 2);
	assert_int_equal(render_view_option(&v, 2, args + 2, &e), 2);
	assert_int_equal(render_view_option(&v, 4, args + 4, &e), 4);
	assert_int_equal(render_view_check(&v, &e), ERR_OK);
	render_view_resolution(&v, &x, &y);
	assert_int_equal(x, 512);
	assert_int_equal(y, (int)(512 * tan(22.5 * NUM_DEGREE) /
		tan(30 * NUM_DEGREE) + 0.5));
	render_view_ray(&v, 0.5, 0.5, &o, &d);
	assert_close(d.x, 1, 0, 1e-15);
	/* the right edge is at tan(30 deg) along -y (vd x vu = x x z = -y) */
	render_view_ray(&v, 1, 0.5, &o, &d);
	assert_close(-d.y / d.x, tan(30 * NUM_DEGREE), 0, 1e-14);
	render_view_ray(&v, 0.5, 1, &o, &d);
	assert_close(d.z / d.x, tan(22.5 * NUM_DEGREE), 0, 1e-14);
	/* refusals */
	args[0] = w8;
	assert_true(render_view_option(&v, 1, args, &e) < 0);
	assert_non_null(strstr(e.msg, "-vtv"));
	v.vu = v3(2, 0, 0);
	assert_int_equal(render_view_check(&v, &e), ERR_INPUT);
}

static void
test_view_file(void **state)
{
	char path[] = "/tmp/test_viewXXXXXX";
	FILE *fp;
	render_view v;
	err_rec e;
	char buf[512];
	int fd = mkstemp(path);

	(void)state;
	assert_true(fd >= 0);
	fp = fdopen(fd, "w");
	fputs("#?RADIANCE\nVIEW= -vtv -vp 1 2 3 -vd 0 0 -1 -vu 0 1 0 -vh 20 "
		"-vv 10\n\n-Y 1 +X 1\n", fp);
	fclose(fp);
	render_view_default(&v);
	assert_int_equal(render_view_file(&v, path, &e), ERR_OK);
	assert_close(v.vp.z, 3, 0, 0);
	assert_close(v.vd.z, -1, 0, 0);
	assert_close(v.vv, 10, 0, 0);
	render_view_format(&v, buf, sizeof buf);
	assert_non_null(strstr(buf, "-vp 1 2 3 -vd 0 0 -1"));
	fp = fopen(path, "w");
	fputs("rview -vtv -vp 0 0 0\n-vh bad\n", fp);
	fclose(fp);
	assert_int_equal(render_view_file(&v, path, &e), ERR_INPUT);
	assert_int_equal(e.line, 2);
	unlink(path);
}

/* Geometry: a concave (L-shaped) polygon, a cylinder and a ring against
 * hand-computed intersections. */
static void
test_geometry(void **state)
{
	static const char text[] =
		"void plastic m 0 0 5 1 1 1 0 0\n"
		"m polygon L 0 0 18  0 0 0  2 0 0  2 1 0  1 1 0  1 2 0  0 2 0\n"
		"m cylinder c 0 0 7  10 0 0  10 0 4  1\n"
		"m ring r 0 0 8  20 0 0  0 0 1  1 2\n"
		"m cone k 0 0 8  30 0 0  30 0 2  1 0\n";
	trender f;
	double t;
	const rt_prim *p;

	(void)state;
	trender_setup(&f, text, NULL);
	p = &f.c->prims[0];
	/* inside the L, in its notch, and in the bounding box only */
	assert_true(rt_prim_intersect(p, f.c->pv, v3(0.5, 1.5, 1), v3(0, 0, -1),
		0, 10, &t));
	assert_close(t, 1, 0, 1e-15);
	assert_false(rt_prim_intersect(p, f.c->pv, v3(1.5, 1.5, 1),
		v3(0, 0, -1), 0, 10, &t));
	assert_true(rt_prim_intersect(p, f.c->pv, v3(1.5, 0.5, 1),
		v3(0, 0, -1), 0, 10, &t));
	/* cylinder from the side at height 2: hits at x = 9 */
	p = &f.c->prims[1];
	assert_true(rt_prim_intersect(p, f.c->pv, v3(0, 0, 2), v3(1, 0, 0), 0,
		100, &t));
	assert_close(t, 9, 0, 1e-12);
	assert_false(rt_prim_intersect(p, f.c->pv, v3(0, 0, 5), v3(1, 0, 0), 0,
		100, &t));
	/* ring: hole and annulus */
	p = &f.c->prims[2];
	assert_false(rt_prim_intersect(p, f.c->pv, v3(20.5, 0, 1), v3(0, 0, -1),
		0, 10, &t));
	assert_true(rt_prim_intersect(p, f.c->pv, v3(21.5, 0, 1), v3(0, 0, -1),
		0, 10, &t));
	/* cone of radius 1 - z/2: at z = 1 the radius is 1/2 */
	p = &f.c->prims[3];
	assert_true(rt_prim_intersect(p, f.c->pv, v3(20, 0, 1), v3(1, 0, 0), 0,
		100, &t));
	assert_close(t, 9.5, 0, 1e-12);
	/* its outward normal leans up by atan(1/2) */
	{
		vec3 n = rt_prim_outward(p, v3(29.5, 0, 1));

		assert_close(n.z / -n.x, 0.5, 0, 1e-12);
	}
	/* the BVH finds the same nearest hits as a loop over everything */
	{
		rt_hit h;
		int i, j;
		unsigned long x = 1;

		for (i = 0; i < 2000; i++) {
			vec3 o, d;
			double best = HUGE_VAL, tt;
			int bi = -1;

			x = x * 6364136223846793005UL + 1;
			o = v3(-5 + 40 * (double)(x >> 40) / (1 << 24), -3, 1);
			x = x * 6364136223846793005UL + 1;
			d = v3((double)(x >> 40) / (1 << 24) - 0.5, 1,
				(double)((x >> 20) & 0xfffff) / (1 << 20) - 0.6);
			v3_normalize(&d);
			for (j = 0; j < f.c->nprims; j++)
				if (rt_prim_intersect(&f.c->prims[j], f.c->pv, o, d, 0,
					best, &tt)) {
					best = tt;
					bi = j;
				}
			if (bi < 0)
				assert_false(rt_bvh_closest(&f.c->bvh, f.c->prims,
					f.c->pv, o, d, 0, HUGE_VAL, -1, &h));
			else {
				assert_true(rt_bvh_closest(&f.c->bvh, f.c->prims,
					f.c->pv, o, d, 0, HUGE_VAL, -1, &h));
				assert_int_equal(h.prim, bi);
			}
		}
	}
	trender_teardown(&f);
}

static int
bvh_depth(const rt_bvh *b, int node)
{
	const rt_bvh_node *nd = &b->nodes[node];
	int l, r;

	if (nd->count > 0)
		return 1;
	l = bvh_depth(b, nd->first);
	r = bvh_depth(b, nd->first + 1);
	return 1 + (l > r ? l : r);
}

/* Many primitives of very different sizes (where the surface area
 * heuristic shapes the tree): the BVH's nearest and any hits are those
 * of a loop over every primitive, and so are those of a row of nested
 * spheres deep enough to reach the median-split fallback. */
static void
test_bvh_many(void **state)
{
	static const int nsph[2] = { 600, 300 };
	unsigned long x = 7;
	int scene_k;

	(void)state;
	for (scene_k = 0; scene_k < 2; scene_k++) {
		size_t cap = 64 * 1024, len = 0;
		char *text = malloc(cap);
		trender f;
		int i, j;

		assert_non_null(text);
		len += (size_t)snprintf(text + len, cap - len,
			"void plastic m 0 0 5 1 1 1 0 0\n"
			"m polygon floor 0 0 12 -30 -30 -1 30 -30 -1 30 30 -1 -30 30 -1\n"
			"m polygon wall 0 0 12 -30 12 -1 30 12 -1 30 12 20 -30 12 20\n");
		for (i = 0; i < nsph[scene_k]; i++) {
			double u[4], r;

			for (j = 0; j < 4; j++) {
				x = x * 6364136223846793005UL + 1442695040888963407UL;
				u[j] = (double)(x >> 11) / 9007199254740992.0;
			}
			if (scene_k == 0) {     /* scattered, radii 1e-3 .. 3 */
				r = 1e-3 * pow(3e3, u[3]);
				len += (size_t)snprintf(text + len, cap - len,
					"m sphere s%d 0 0 4 %.9g %.9g %.9g %.9g\n", i,
					-10 + 20 * u[0], -10 + 20 * u[1], 10 * u[2], r);
			} else {                /* a row halving toward x = 0 */
				r = 3 * pow(0.5, i);
				len += (size_t)snprintf(text + len, cap - len,
					"m sphere s%d 0 0 4 %.9g 0 2 %.9g\n", i, r,
					0.5 * r);
			}
			assert_true(len + 200 < cap);
		}
		trender_setup(&f, text, NULL);
		/* the row is peeled one sphere a level until the heuristic
		 * gives way to the median (48 levels), and stays within the
		 * traversal stack */
		j = bvh_depth(&f.c->bvh, 0);
		assert_true(j < 100);
		if (scene_k == 1)
			assert_true(j > 48);
		for (i = 0; i < 3000; i++) {
			double u[4], best = HUGE_VAL, tt;
			vec3 o, d;
			rt_hit h;
			int bi = -1;

			for (j = 0; j < 4; j++) {
				x = x * 6364136223846793005UL + 1442695040888963407UL;
				u[j] = (double)(x >> 11) / 9007199254740992.0;
			}
			o = v3(-12 + 24 * u[0], -15, 1 + 8 * u[1]);
			d = v3(u[2] - 0.5, 1, 0.6 * (u[3] - 0.5));
			v3_normalize(&d);
			for (j = 0; j < f.c->nprims; j++)
				if (rt_prim_intersect(&f.c->prims[j], f.c->pv, o, d, 0,
					best, &tt)) {
					best = tt;
					bi = j;
				}
			assert_int_equal(rt_bvh_closest(&f.c->bvh, f.c->prims,
				f.c->pv, o, d, 0, HUGE_VAL, -1, &h), bi >= 0);
			if (bi >= 0) {
				assert_close(h.t, best, 0, 1e-12);
				/* a hit before best exists, none before half of it
				 * unless the loop saw one there */
				assert_true(rt_bvh_any(&f.c->bvh, f.c->prims, f.c->pv,
					o, d, 0, best * (1 + 1e-9), -1, -1));
				assert_false(rt_bvh_any(&f.c->bvh, f.c->prims, f.c->pv,
					o, d, 0, best * (1 - 1e-9), -1, -1));
			}
		}
		trender_teardown(&f);
		free(text);
	}
}

/* The same picture, bit for bit, from 1 and 3 threads. */
static void
test_thread_independence(void **state)
{
	static const char text[] =
		"void plastic grey 0 0 5 0.6 0.5 0.4 0.2 0.1\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void metal gold 0 0 5 0.9 0.7 0.3 0.9 0.05\n"
		"gold sphere ball 0 0 4 0 0 1 1\n"
		"void light bulb 0 0 3 50 50 50\n"
		"bulb sphere lamp 0 0 4 2 -3 4 0.3\n";
	render_opts o;
	render_view v;
	float *a, *b;
	trender f1, f3;
	err_rec e;
	int w = 24, h = 16;

	(void)state;
	render_opts_default(&o);
	o.samples = 4;
	o.ab = 1;
	o.ad = 4;
	o.threads = 1;
	trender_setup(&f1, text, &o);
	o.threads = 3;
	trender_setup(&f3, text, &o);
	render_view_default(&v);
	v.vp = v3(0, -6, 2);
	a = malloc(3 * sizeof *a * (size_t)(w * h));
	b = malloc(3 * sizeof *b * (size_t)(w * h));
	assert_int_equal(render_image(f1.c, &v, w, h, a, NULL, NULL, &e), ERR_OK);
	assert_int_equal(render_image(f3.c, &v, w, h, b, NULL, NULL, &e), ERR_OK);
	assert_memory_equal(a, b, 3 * sizeof *a * (size_t)(w * h));
	/* and the picture is not trivially black */
	assert_true(a[3 * (w * h / 2 + w / 2)] > 0);
	free(a);
	free(b);
	trender_teardown(&f1);
	trender_teardown(&f3);
}


/* ---- function materials ---------------------------------------------- */

static char cal_dir[64];

static void
write_cal(void)
{
	static const char text[] =
		"{ test functions }\n"
		"konst(lx, ly, lz, om) = A5;\n"
		"tiny(lx, ly, lz, om) = 1e-7;\n"
		"bad(lx, ly, lz, om) = sqrt(-1 - lz);\n"
		"red(lx, ly, lz, om) = arg(10);\n"
		"nzgeom(lx, ly, lz, om) = Nz + 2;\n"
		"nzface(lx, ly, lz, om) = NzP + 2 + 0*Rdot;\n"
		"rdotf(lx, ly, lz, om) = Rdot + 2;\n"
		"green(lx, ly, lz, om) = arg(11);\n"
		"k01(lx, ly, lz, om) = 0.1;\n"
		"nxsq(lx, ly, lz, om) = 0.1 + 2*Nx*Nx + 3*(Rdot - Nz*Nz*(-Dz));\n"
		"nxpsq(lx, ly, lz, om) = 0.1 + 2*NxP*NxP;\n"
		"ndotl(lx,ly,lz) = lx*NxP + ly*NyP + lz*NzP;\n"
		"cos_asp(lx,ly,lz) = 2*ndotl(lx,ly,lz)*RdotP + (lx*Dx + ly*Dy + lz*Dz);\n"
		"aspec(lx,ly,lz,om) = exp(-0.5*sq(Acos(cos_asp(lx,ly,lz))/A5))\n"
		"	/ (2*PI*A5*A5);\n";
	char path[128];
	FILE *fp;

	strcpy(cal_dir, "/tmp/test_renderXXXXXX");
	assert_non_null(mkdtemp(cal_dir));
	snprintf(path, sizeof path, "%s/t.cal", cal_dir);
	fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	fclose(fp);
}

static void
remove_cal(void)
{
	char path[128];

	snprintf(path, sizeof path, "%s/t.cal", cal_dir);
	unlink(path);
	rmdir(cal_dir);
}

/* Floor of material text under a 1 degree sun: trace one pixel from the
 * view direction dir at point (0.3, 0.4, 0). */
static void
func_pixel(const char *mat, vec3 dir, double rgb[3], render_stats *st)
{
	render_opts o;
	char text[2048];
	trender f;

	render_opts_default(&o);
	o.raypath = cal_dir;
	snprintf(text, sizeof text, "%s\n"
		"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 -0.6 0.8 1\n", mat);
	trender_setup(&f, text, &o);
	trace_mean(&f, v3_sub(v3(0.3, 0.4, 0), v3_scale(dir, 3)), dir, 1, rgb);
	render_get_stats(f.c, st);
	trender_teardown(&f);
}

/* radiance.md section 3: L omega cos [C (1 - s)/pi + s f] (plasfunc),
 * the highlight times C (metfunc), values <= 1e-6 dropped, compute errors
 * skip the function's part of the sample. */
static void
test_plasfunc_metfunc(void **state)
{
	double L = 1000, omega = 2 * NUM_PI * (1 - cos(0.5 * NUM_DEGREE));
	double C[3] = { 0.6, 0.15, 0.1 }, s = 0.08, cosl = 0.8, rgb[3], want;
	vec3 dir = v3(0.1, -0.5, -0.8), v, l = v3(0, -0.6, 0.8), n = v3(0, 0, 1);
	render_stats st;
	double sigma = 0.12, cg, fa;
	int k;

	(void)state;
	write_cal();
	v3_normalize(&dir);
	func_pixel("void plasfunc mat 2 konst t.cal 0 5 .6 .15 .1 .08 2.5", dir,
		rgb, &st);
	for (k = 0; k < 3; k++)
		assert_close(rgb[k], L * omega * cosl *
			(C[k] * (1 - s) / NUM_PI + s * 2.5), 0, 1e-12);
	func_pixel("void metfunc mat 2 konst t.cal 0 5 .6 .15 .1 .08 2.5", dir,
		rgb, &st);
	for (k = 0; k < 3; k++)
		assert_close(rgb[k], L * omega * cosl *
			(C[k] * (1 - s) / NUM_PI + s * 2.5 * C[k]), 0, 1e-12);
	func_pixel("void plasfunc mat 2 tiny t.cal 0 4 .6 .15 .1 .08", dir, rgb,
		&st);
	assert_close(rgb[0], L * omega * cosl * C[0] * (1 - s) / NUM_PI, 0,
		1e-12);
	func_pixel("void plasfunc mat 2 bad t.cal 0 4 .6 .15 .1 .08", dir, rgb,
		&st);
	assert_close(rgb[0], L * omega * cosl * C[0] * (1 - s) / NUM_PI, 0,
		1e-12);
	assert_true(st.func_errors >= 1);
	/* the aspecular lobe of radiance-examples/aspecular.cal */
	func_pixel("void plasfunc mat 2 aspec t.cal 0 5 .6 .15 .1 .08 .12", dir,
		rgb, &st);
	v = v3_scale(dir, -1);
	cg = 2 * v3_dot(n, l) * v3_dot(n, v) - v3_dot(l, v);
	fa = exp(-0.5 * num_sq(num_safe_acos(cg) / sigma)) /
		(2 * NUM_PI * sigma * sigma);
	want = L * omega * cosl * (C[0] * (1 - s) / NUM_PI + s * fa);
	assert_true(fa > 1);    /* near the mirror direction: a real highlight */
	assert_close(rgb[0], want, 0, 1e-12);
	/* under a texture, N and Rdot stay the surface's own (Nx = 0 and
	 * Rdot = -Dz on the floor), only NxP and RdotP are bent */
	{
		double a[3], b[3], p[3];

		func_pixel("void plasfunc pf 2 k01 t.cal 0 4 .6 .15 .1 .08\n"
			"pf texfunc mat 4 0.5 0 0 . 0 0", dir, a, &st);
		func_pixel("void plasfunc pf 2 nxsq t.cal 0 4 .6 .15 .1 .08\n"
			"pf texfunc mat 4 0.5 0 0 . 0 0", dir, b, &st);
		func_pixel("void plasfunc pf 2 nxpsq t.cal 0 4 .6 .15 .1 .08\n"
			"pf texfunc mat 4 0.5 0 0 . 0 0", dir, p, &st);
		assert_close(b[0], a[0], 0, 1e-14);
		assert_true(p[0] > a[0] * 1.01);
	}
	/* seen from below the floor turns toward the ray: the sun is then
	 * behind it and only the back side would be lit (nothing) */
	remove_cal();
}

/* BRTDfunc: front and back diffuse, functions per channel with no spec
 * factor, mirror ray from the rrefl expressions, transmission to shadows. */
static void
test_brtdfunc(void **state)
{
	double L = 1000, omega = 2 * NUM_PI * (1 - cos(0.5 * NUM_DEGREE));
	double cosl = 0.8, rgb[3];
	vec3 dir = v3(0.1, -0.5, -0.8);
	render_stats st;
	render_opts o;
	trender f;

	(void)state;
	write_cal();
	v3_normalize(&dir);
	func_pixel("void BRTDfunc mat 10 0 0 0 0 0 0 red green 0 t.cal 0 "
		"11 .1 .2 .3 .4 .5 .6 0 0 0 7 9", dir, rgb, &st);
	assert_close(rgb[0], L * omega * cosl * (0.1 / NUM_PI + 7), 0, 1e-12);
	assert_close(rgb[1], L * omega * cosl * (0.2 / NUM_PI + 9), 0, 1e-12);
	assert_close(rgb[2], L * omega * cosl * (0.3 / NUM_PI), 0, 1e-12);

	/* seen from below, with the sun above: diffuse transmission and the
	 * functions times |cos|; Nz and Rdot stay as defined (Nz = 1,
	 * Rdot < 0), NzP faces the ray (-1) */
	{
		vec3 up = v3(0.1, -0.5, 0.8);
		double rdot;

		v3_normalize(&up);
		rdot = -up.z;
		func_pixel("void BRTDfunc mat 10 0 0 0 0 0 0 nzgeom nzface rdotf "
			"t.cal 0 9 .1 .2 .3 .4 .5 .6 .7 .8 .9", up, rgb, &st);
		assert_close(rgb[0], L * omega * cosl * (0.7 / NUM_PI + 3), 0,
			1e-12);
		assert_close(rgb[1], L * omega * cosl * (0.8 / NUM_PI + 1), 0,
			1e-12);
		assert_close(rgb[2], L * omega * cosl * (0.9 / NUM_PI + rdot + 2),
			0, 1e-12);
	}

	/* a BRTDfunc mirror shows a light in its rrefl.. colour */
	render_opts_default(&o);
	o.raypath = cal_dir;
	trender_setup(&f, "void BRTDfunc m 10 .5 .25 .125 0 0 0 0 0 0 . 0 "
		"9 0 0 0 0 0 0 0 0 0\n"
		"m polygon glass 0 0 12 -1 5 -1 1 5 -1 1 5 1 -1 5 1\n"
		"void light bulb 0 0 3 1 2 4\n"
		"bulb sphere lamp 0 0 4 0 -5 0 1\n", &o);
	trace_mean(&f, v3(0, 0, 0), v3(0, 1, 0), 1, rgb);
	assert_close(rgb[0], 0.5, 0, 1e-15);
	assert_close(rgb[1], 0.5, 0, 1e-15);
	assert_close(rgb[2], 0.5, 0, 1e-15);
	trender_teardown(&f);

	/* a half-transmitting sheet above a Lambertian floor halves its light */
	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0\n"
		"grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
		"void BRTDfunc sheet 10 0 0 0 .5 .5 .5 0 0 0 . 0 "
		"9 0 0 0 0 0 0 0 0 0\n"
		"sheet polygon roof 0 0 12 -5 -5 2 5 -5 2 5 5 2 -5 5 2\n"
		"void light sun 0 0 3 1000 1000 1000\n"
		"sun source s 0 0 4 0 0 1 0.5\n", &o);
	trace_mean(&f, v3(8, 0, 1), v3(-1, 0, -0.125), 1, rgb);
	assert_close(rgb[0], 0.5 * 0.6 / NUM_PI * L * 2 * NUM_PI *
		(1 - cos(0.25 * NUM_DEGREE)), 0, 1e-12);
	trender_teardown(&f);
	remove_cal();
}

/* Setup refusals name the primitive. */
static void
test_setup_errors(void **state)
{
	static const struct {
		const char *text;
		long line;
		const char *fragment;
	} cases[] = {
		{ "void light l 0 0 3 1 1 1\nl cone c 0 0 8 0 0 0 0 0 1 1 0\n", 2,
			"cannot be a light source" },
		{ "void plastic p 0 0 5 1 1 1 0 0\np source s 0 0 4 0 0 1 1\n", 2,
			"needs a light, glow or illum" },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		render_opts o;
		render_ctx *c;
		scene s;
		err_rec e;

		render_opts_default(&o);
		scene_init(&s);
		assert_int_equal(scene_read_text(&s, cases[i].text,
			strlen(cases[i].text), "t.rad", NULL, &e), ERR_OK);
		assert_int_equal(render_new(&c, &s, &o, &e), ERR_INPUT);
		assert_int_equal(e.line, cases[i].line);
		assert_non_null(strstr(e.msg, cases[i].fragment));
		scene_free(&s);
	}
}

/* ---- textures ------------------------------------------------------- */

/*
 * A texfunc bends the shading normal: the floor with a constant
 * perturbation p shades as radiance.md section 2 says a plastic does with
 * normal n' = (0, 0, 1) + p normalised (the flat floor's lobe still
 * widened by the source, as Radiance does for plastic), whether the
 * texture sits between the surface and its material, modifies the
 * material, or is split over a chain of two; a perturbation that would
 * turn the floor's face away from the viewer is mirrored across the plane
 * normal to the ray.  Without a texture the same floor shades with
 * (0, 0, 1).
 */
static void
test_texfunc(void **state)
{
	static const struct {
		const char *mods;       /* defines 'mat' for the floor */
		double px, py;          /* the whole perturbation */
	} cases[] = {
		{ "void plastic pl 0 0 5 0.7 0.5 0.3 0.05 0.05\n"
		  "pl texfunc mat 4 A1 A2 A3 . 0 3 0.2 -0.1 0\n", 0.2, -0.1 },
		{ "void texfunc tilt 4 A1 A2 0 . 0 2 0.2 -0.1\n"
		  "tilt plastic mat 0 0 5 0.7 0.5 0.3 0.05 0.05\n", 0.2, -0.1 },
		{ "void texfunc t2 4 0.05 -0.3 0 . 0 0\n"
		  "t2 plastic pl 0 0 5 0.7 0.5 0.3 0.05 0.05\n"
		  "pl texfunc t1 4 0.1 0.1 0 . 0 0\n"
		  "t1 texfunc mat 4 0.05 0.1 0 . 0 0\n", 0.2, -0.1 },
		{ "void plastic mat 0 0 5 0.7 0.5 0.3 0.05 0.05\n", 0, 0 },
		/* bent away from the viewer: the rule's mirror image */
		{ "void plastic pl 0 0 5 0.7 0.5 0.3 0.05 0.05\n"
		  "pl texfunc mat 4 A1 A2 A3 . 0 3 0 1.8 0\n", 0, 1.8 },
	};
	double C[3] = { 0.7, 0.5, 0.3 }, L = 5000, sp = 0.05;
	double half = 1.0 / 2 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	vec3 l = v3(0, -0.6, 0.8), p = v3(0.3, 0.4, 0), dir;
	size_t i;

	(void)state;
	dir = v3(0.05, -0.6, -0.75);
	v3_normalize(&dir);
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		vec3 n = v3(cases[i].px, cases[i].py, 1), v = v3_scale(dir, -1);
		int bent = cases[i].px != 0 || cases[i].py != 0;
		/* the lobe is widened by the source only where no texture
		 * bends the normal (normal.c: SP_FLAT without a texture) */
		double a2 = 0.05 * 0.05 + (bent ? 0 : omega / (4 * NUM_PI));
		double rgb[3], newdot, fs;
		char text[2048];
		trender f;
		int k;

		v3_normalize(&n);
		newdot = v3_dot(n, v);
		if (newdot <= 0) {      /* mirrored across the plane normal to d */
			n = v3_add(n, v3_scale(dir, 2 * newdot));
			assert_true(v3_dot(n, v) > 0);
		}
		fs = gmd_formula(l, v, n, a2);
		snprintf(text, sizeof text, "%s"
			"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 0 -0.6 0.8 1\n", cases[i].mods, L, L, L);
		trender_setup(&f, text, NULL);
		trace_mean(&f, v3_sub(p, v3_scale(dir, 4)), dir, 1, rgb);
		for (k = 0; k < 3; k++) {
			double want = L * omega * fmax(v3_dot(l, n), 0) *
				(C[k] * (1 - sp) / NUM_PI + sp * fs);

			assert_close(rgb[k], want, 1e-12, 1e-9);
		}
		trender_teardown(&f);
	}
}

/*
 * The widening of the lobe by the source's solid angle happens on flat
 * surfaces only when no texture bends the normal: under a 5 degree sun,
 * with alpha = 0.02, seen in the mirror direction of the (perturbed)
 * normal, alpha^2 + omega/(4 pi) nearly halves the peak.  A texture whose
 * perturbation is zero bends nothing, so it keeps the widening.
 */
static void
test_texture_no_widening(void **state)
{
	static const struct {
		const char *mods;
		double px;
		int widened;
	} cases[] = {
		{ "void plastic pl 0 0 5 0.5 0.5 0.5 0.05 0.02\n"
		  "pl texfunc mat 4 0.01 0 0 . 0 0\n", 0.01, 0 },
		{ "void plastic pl 0 0 5 0.5 0.5 0.5 0.05 0.02\n"
		  "pl texfunc mat 4 0 0 0 . 0 0\n", 0, 1 },
		{ "void plastic mat 0 0 5 0.5 0.5 0.5 0.05 0.02\n", 0, 1 },
	};
	double L = 1000, omega = 2 * NUM_PI * (1 - cos(2.5 * NUM_DEGREE));
	vec3 l = v3(0, -0.6, 0.8), p = v3(0.3, 0.4, 0);
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		vec3 n = v3(cases[i].px, 0, 1), v, dir;
		double a2 = 0.02 * 0.02, rgb[3], want, other;
		char text[2048];
		trender f;

		v3_normalize(&n);
		/* the eye in the mirror direction of l about n */
		v = v3_sub(v3_scale(n, 2 * v3_dot(l, n)), l);
		dir = v3_scale(v, -1);
		want = L * omega * v3_dot(l, n) * (0.5 * 0.95 / NUM_PI + 0.05 *
			gmd_formula(l, v, n, a2 + (cases[i].widened ?
			omega / (4 * NUM_PI) : 0)));
		other = L * omega * v3_dot(l, n) * (0.5 * 0.95 / NUM_PI + 0.05 *
			gmd_formula(l, v, n, a2 + (cases[i].widened ? 0 :
			omega / (4 * NUM_PI))));
		assert_true(fabs(want - other) > 0.1 * want);
		snprintf(text, sizeof text, "%s"
			"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
			"void light sun 0 0 3 %g %g %g\n"
			"sun source s 0 0 4 0 -0.6 0.8 5\n", cases[i].mods, L, L, L);
		trender_setup(&f, text, NULL);
		trace_mean(&f, v3_sub(p, v3_scale(dir, 4)), dir, 1, rgb);
		assert_close(rgb[0], want, 0, 1e-9);
		assert_close(rgb[2], want, 0, 1e-9);
		trender_teardown(&f);
	}
}

/* Textures that differ only in their reals share one program, yet each
 * surface gets its own perturbation: two halves of the floor, each
 * against the closed form with its own normal, traced in turn. */
static void
test_texfunc_shared(void **state)
{
	static const char text[] =
		"void plastic pl 0 0 5 0.7 0.5 0.3 0 0\n"
		"pl texfunc ta 4 A1 A2 0 . 0 2 0.2 -0.1\n"
		"pl texfunc tb 4 A1 A2 0 . 0 2 -0.3 0.25\n"
		"ta polygon left 0 0 12 -10 -10 0 0 -10 0 0 10 0 -10 10 0\n"
		"tb polygon right 0 0 12 0 -10 0 10 -10 0 10 10 0 0 10 0\n"
		"void light sun 0 0 3 5000 5000 5000\n"
		"sun source s 0 0 4 0 -0.6 0.8 1\n";
	static const double pert[2][2] = { { 0.2, -0.1 }, { -0.3, 0.25 } };
	double half = 1.0 / 2 * NUM_DEGREE, omega = 2 * NUM_PI * (1 - cos(half));
	vec3 l = v3(0, -0.6, 0.8), dir = v3(0, 0, -1);
	trender f;
	int rep, side;

	(void)state;
	trender_setup(&f, text, NULL);
	for (rep = 0; rep < 2; rep++)
		for (side = 0; side < 2; side++) {
			vec3 p = v3(side ? 0.3 : -0.3, 0.4, 0);
			vec3 n = v3(pert[side][0], pert[side][1], 1);
			double rgb[3];

			v3_normalize(&n);
			trace_mean(&f, v3_sub(p, v3_scale(dir, 4)), dir, 1, rgb);
			assert_close(rgb[0], 5000 * omega * v3_dot(l, n) * 0.7 /
				NUM_PI, 1e-12, 1e-9);
		}
	trender_teardown(&f);
}

/*
 * A function error other than a compute error stops render_image with the
 * definition's file:line; with keep_going the picture is made and every
 * pixel that met the error is counted (here all: the floor fills the view).
 */
static void
test_func_error_stops(void **state)
{
	static const char cal[] = "{ doubling recursion }\n"
		"g(n) = if(n, g(n - 1) + g(n - 1), 1);\n"
		"boom(lx, ly, lz, om) = 1e-3 * g(40);\n"
		"loop(lx, ly, lz, om) = loop(lx, ly, lz, om);\n";
	static const char *const fns[2] = { "boom", "loop" };
	static const char *const msgs[2] = { "evaluation budget exceeded in 'g'",
		"recursion too deep in 'loop'" };
	static const long lines[2] = { 2, 4 };
	char path[160], text[600];
	render_opts o;
	render_view v;
	render_stats st;
	float rgb[3 * 4 * 4];
	err_rec e;
	FILE *fp;
	int k, keep;

	(void)state;
	write_cal();
	snprintf(path, sizeof path, "%s/boom.cal", cal_dir);
	fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(cal, fp);
	fclose(fp);
	render_view_default(&v);
	v.vp = v3(0, 0, 3);
	v.vd = v3(0, 0, -1);
	v.vu = v3(0, 1, 0);
	for (k = 0; k < 2; k++)
		for (keep = 0; keep < 2; keep++) {
			trender f;
			int rc;

			render_opts_default(&o);
			o.raypath = cal_dir;
			o.threads = 2;
			o.keep_going = keep;
			snprintf(text, sizeof text, "void plasfunc mat 2 %s boom.cal "
				"0 4 .6 .15 .1 .08\n"
				"mat polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 "
				"-10 10 0\n"
				"void light sun 0 0 3 1000 1000 1000\n"
				"sun source s 0 0 4 0 -0.6 0.8 1\n", fns[k]);
			trender_setup(&f, text, &o);
			err_clear(&e);
			rc = render_image(f.c, &v, 4, 4, rgb, NULL, NULL, &e);
			render_get_stats(f.c, &st);
			if (!keep) {
				assert_int_equal(rc, ERR_LIMIT);
				assert_int_equal(e.line, lines[k]);
				assert_non_null(strstr(e.file, "boom.cal"));
				assert_non_null(strstr(e.msg, msgs[k]));
				assert_non_null(strstr(e.msg, "plasfunc 'mat'"));
				/* it stopped: at most a row per thread was started */
				assert_true(st.primary <= 2 * 4);
			} else {
				assert_int_equal(rc, ERR_OK);
				assert_int_equal(st.func_error_pixels, 16);
				assert_non_null(render_func_error(f.c));
				assert_int_equal(render_func_error(f.c)->line, lines[k]);
			}
			trender_teardown(&f);
		}
	unlink(path);
	remove_cal();
}

/* What a texture may and may not be, with file and line. */
static void
test_texfunc_errors(void **state)
{
	static const struct {
		const char *text;
		int render;             /* the error comes from render_new */
		long line;
		const char *fragment;
	} cases[] = {
		{ "void plastic a 0 0 5 1 1 1 0 0\na plastic b 0 0 5 1 1 1 0 0\n",
			0, 2, "only textures may modify a material" },
		{ "void texfunc t 4 0 0 0 . 0 0\nt polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n",
			0, 2, "its modifiers end in void" },
		{ "void texfunc t 3 0 0 0 0 0\n", 0, 1, "at least 4 string" },
		{ "void plastic a 0 0 5 1 1 1 0 0\n"
		  "a texfunc t 5 0 0 0 . rotz 0 0\n"
		  "t polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n", 1, 2, "transform" },
		{ "void plastic a 0 0 5 1 1 1 0 0\n"
		  "a texfunc t 4 nowhere 0 0 . 0 0\n"
		  "t polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n", 1, 2, "nowhere" },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		render_opts o;
		render_ctx *c = NULL;
		scene s;
		err_rec e;
		int rc;

		render_opts_default(&o);
		scene_init(&s);
		rc = scene_read_text(&s, cases[i].text, strlen(cases[i].text),
			"t.rad", NULL, &e);
		if (cases[i].render) {
			assert_int_equal(rc, ERR_OK);
			rc = render_new(&c, &s, &o, &e);
		}
		assert_int_equal(rc, ERR_INPUT);
		/* an expression's own errors are placed as file:line:column of
		 * the string, named after the texture's line */
		if (e.line != cases[i].line &&
		    !(strstr(e.file, ":2") != NULL && cases[i].line == 2))
			fail_msg("case %zu: at %s:%ld", i, e.file, e.line);
		if (strstr(e.msg, cases[i].fragment) == NULL)
			fail_msg("case %zu: '%s'", i, e.msg);
		render_free(c);
		scene_free(&s);
	}
}

/* What the analysis switches off. */
static void
test_plan(void **state)
{
	trender f;
	int i, n, found = 0;

	(void)state;
	trender_setup(&f, "void plastic grey 0 0 5 0.6 0.5 0.4 0 0.1\n"
		"grey sphere ball 0 0 4 0 0 0 1\n"
		"void light sun 0 0 3 1 1 1\n"
		"sun source s 0 0 4 0 0 1 0.5\n", NULL);
	n = render_plan_count(f.c);
	for (i = 0; i < n; i++) {
		const char *l = render_plan_line(f.c, i);

		found |= strstr(l, "glossy rays: off") ? 1 : 0;
		found |= strstr(l, "mirror rays: off") ? 2 : 0;
		found |= strstr(l, "ambient rays: off") ? 4 : 0;
		found |= strstr(l, "off from 'ball'") ? 8 : 0;
	}
	assert_int_equal(found, 15);
	trender_teardown(&f);
}

/* Without the analysis every skipped shadow ray is traced, and it finds
 * nothing in the way: the picture is the same bit for bit (the sources'
 * samples use the same random numbers), only the ray counts move. */
static void
test_simulate_all(void **state)
{
	static const char text[] =
		"void plastic grey 0 0 5 0.6 0.5 0.4 0.05 0.1\n"
		"grey sphere ball 0 0 4 0 0 0 1\n"
		"void light lamp 0 0 3 50 50 50\n"
		"lamp sphere bulb 0 0 4 2 -3 3 0.4\n"
		"void light sun 0 0 3 1 1 1\n"
		"sun source s 0 0 4 0 0 1 0.5\n";
	float pic[2][24 * 16 * 3];
	render_stats st[2];
	render_view v;
	int k;

	(void)state;
	render_view_default(&v);
	v.vp = v3(0, -5, 0.5);
	for (k = 0; k < 2; k++) {
		render_opts o;
		trender f;
		err_rec e;

		render_opts_default(&o);
		o.samples = 4;
		o.simulate_all = k;
		trender_setup(&f, text, &o);
		assert_int_equal(render_image(f.c, &v, 24, 16, pic[k], NULL, NULL,
			&e), ERR_OK);
		render_get_stats(f.c, &st[k]);
		trender_teardown(&f);
	}
	assert_memory_equal(pic[0], pic[1], sizeof pic[0]);
	assert_true(st[0].shadow_skipped > 0);
	assert_int_equal(st[1].shadow_skipped, 0);
	assert_true(st[1].shadow == st[0].shadow + st[0].shadow_skipped);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_lambert_distant),
		cmocka_unit_test(test_shadow),
		cmocka_unit_test(test_sphere_light),
		cmocka_unit_test(test_plastic_highlight),
		cmocka_unit_test(test_smooth_fresnel),
		cmocka_unit_test(test_aniso),
		cmocka_unit_test(test_aniso_errors),
		cmocka_unit_test(test_mirror),
		cmocka_unit_test(test_sky_and_ambient),
		cmocka_unit_test(test_view),
		cmocka_unit_test(test_view_file),
		cmocka_unit_test(test_geometry),
		cmocka_unit_test(test_bvh_many),
		cmocka_unit_test(test_thread_independence),
		cmocka_unit_test(test_plasfunc_metfunc),
		cmocka_unit_test(test_brtdfunc),
		cmocka_unit_test(test_texfunc),
		cmocka_unit_test(test_texture_no_widening),
		cmocka_unit_test(test_texfunc_shared),
		cmocka_unit_test(test_texfunc_errors),
		cmocka_unit_test(test_func_error_stops),
		cmocka_unit_test(test_setup_errors),
		cmocka_unit_test(test_plan),
		cmocka_unit_test(test_simulate_all),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
