/*
 * Tests of the irradiance cache against closed forms: a Lambertian floor
 * under a uniform glow sky beside a long black wall (its sky fraction,
 * and the derivative of it, are known exactly), a tilted surface above a
 * black ground, the cache's search against a brute-force one, and
 * pictures that do not depend on the thread count.
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_int.h"
#include "scene/scene.h"
#include "testutil_render.h"

/* Sky radiance 2, a wall of height 1 along the y axis (x = 0), a grey
 * floor of reflectance .5: at distance d from the wall the floor sees
 * the sky fraction (1 + d / sqrt(d^2 + 1)) / 2 of its hemisphere. */
static const char wall_scene[] =
	"void plastic black 0 0 5 0 0 0 0 0\n"
	"black polygon wall 0 0 12 0 -1e4 0 0 1e4 0 0 1e4 1 0 -1e4 1\n"
	"void plastic grey 0 0 5 .5 .5 .5 0 0\n"
	"grey polygon floor 0 0 12 -1e4 -1e4 0 1e4 -1e4 0 1e4 1e4 0 "
	"-1e4 1e4 0\n"
	"void glow skyglow 0 0 4 2 2 2 0\n"
	"skyglow source sky 0 0 4 0 0 1 180\n";

static double
wall_mean(double d)
{
	return 2 * 0.5 * (1 + d / sqrt(d * d + 1));
}

static double
wall_slope(double d)
{
	return 2 * 0.5 / pow(d * d + 1, 1.5);
}

static void
thread_init(rt_thread *t, const render_ctx *c, unsigned long seed)
{
	memset(t, 0, sizeof *t);
	t->c = c;
	rt_rng_seed(&t->rng, 7, seed);
}

/* A record's value and gradients against the closed forms. */
static void
test_record_gradients(void **state)
{
	static const char ground[] =
		"void plastic black 0 0 5 0 0 0 0 0\n"
		"black polygon ground 0 0 12 -1e4 -1e4 0 1e4 -1e4 0 1e4 1e4 0 "
		"-1e4 1e4 0\n"
		"void glow skyglow 0 0 4 2 2 2 0\n"
		"skyglow source sky 0 0 4 0 0 1 180\n";
	render_opts o;
	trender f;
	rt_thread t;
	rt_amb_rec r;
	double d, beta = 60 * NUM_DEGREE, mean = 0, gpos = 0, grot = 0;
	int i, n = 8;

	(void)state;
	render_opts_default(&o);
	o.ab = 1;
	o.ar = 0;
	trender_setup(&f, wall_scene, &o);
	for (i = 0; i < n; i++) {
		d = 1;
		thread_init(&t, f.c, (unsigned long)i);
		assert_int_equal(rt_amb_record(&t, v3(d, 0, 0), v3(0, 0, 1), 0,
			2048, 0, 1, 0, 1, &r), 0);
		/* the floor is prim 1: the rays skip it */
		assert_close(r.val[0], wall_mean(d), 0, 0.01);
		mean += r.val[1] / n;
		gpos += r.gpos[1].x / n;
		/* no change along the wall or up the normal */
		assert_close(r.gpos[0].y, 0, 0.02, 0);
		/* the rays see the wall at distances 1 to sqrt(2) and beyond */
		assert_true(r.rad > 1 && r.rad < 100);
	}
	assert_close(mean, wall_mean(1), 0, 0.003);
	assert_close(gpos, wall_slope(1), 0, 0.1);
	trender_teardown(&f);

	/* a surface tilted by beta above a black ground sees the sky
	 * fraction (1 + cos beta) / 2: turning it about y changes that by
	 * -sin(beta) / 2 a radian */
	trender_setup(&f, ground, &o);
	for (i = 0; i < n; i++) {
		thread_init(&t, f.c, (unsigned long)i);
		assert_int_equal(rt_amb_record(&t, v3(0, 0, 1e-3),
			v3(sin(beta), 0, cos(beta)), 0, 2048, 0, 1, 0, -1, &r), 0);
		assert_close(r.val[2], 2 * (1 + cos(beta)) / 2, 0, 0.01);
		grot += r.grot[2].y / n;
		assert_close(r.grot[2].x, 0, 0.03, 0);
	}
	assert_close(grot, -2 * sin(beta) / 2, 0, 0.05);
	trender_teardown(&f);
}

/* The floor's radiance along a line away from the wall, ray by ray, with
 * the cache and without: both near the closed form, the cache with far
 * fewer ambient rays.  Without the cache each value has the noise of 1024
 * rays stratified in theta only (the wall covers half the azimuths: about
 * 1.5 % rms); a record has that of 1024 rays over cells in theta and phi,
 * and interpolation adds what the gradients miss: measured here, 3.5 %
 * rms with them and 5.1 % without (the position gradient comes out too
 * steep near the wall, twice the closed form's at 0.05 wall heights, as
 * the nearer hit of two cells stands for the wall's edge). */
static void
test_cache_wall(void **state)
{
	render_opts o;
	trender f;
	render_stats st;
	double rms[2] = { 0, 0 }, emax[2] = { 0, 0 };
	unsigned long long rays[2];
	int pass, i, n = 300;

	(void)state;
	for (pass = 0; pass < 2; pass++) {
		render_opts_default(&o);
		o.ab = 1;
		o.ad = 1024;
		o.aa = pass == 0 ? 0 : 0.1;
		o.ar = 0;       /* the scene is 2e4 wide: no radius floor */
		trender_setup(&f, wall_scene, &o);
		for (i = 0; i < n; i++) {
			double x = 0.05 + 3.0 * i / n, y = 0.37 * (i % 7), rgb[3], rel;
			err_rec e;

			assert_int_equal(render_ray(f.c, v3(x, y, 0.5), v3(0, 0, -1),
				(unsigned long)i, rgb, &e), ERR_OK);
			rel = fabs(rgb[1] / (0.5 * wall_mean(x)) - 1);
			rms[pass] += rel * rel / n;
			if (rel > emax[pass])
				emax[pass] = rel;
		}
		rms[pass] = sqrt(rms[pass]);
		render_get_stats(f.c, &st);
		rays[pass] = st.ambient;
		if (pass == 1) {
			assert_true(st.amb_records > 0);
			assert_int_equal(st.amb_records + st.amb_reused, n);
		}
		trender_teardown(&f);
	}
	print_message("wall: relative error rms %.4f max %.4f without the "
		"cache (%llu rays), rms %.4f max %.4f with -aa .1 (%llu rays)\n",
		rms[0], emax[0], rays[0], rms[1], emax[1], rays[1]);
	assert_true(rms[0] < 0.02 && emax[0] < 0.06);
	assert_true(rms[1] < 0.045 && emax[1] < 0.1);
	assert_true(rays[1] * 5 < rays[0]);
}

/* The octree finds exactly the records a search of all of them finds
 * (every record at the root of a second cache: inserted as if it reached
 * everywhere). */
static void
test_lookup_brute(void **state)
{
	rt_amb_cache *a = rt_amb_new(v3(-1, -1, -1), 2);
	rt_amb_cache *all = rt_amb_new(v3(-1, -1, -1), 2);
	rt_rng rng;
	double acc = 0.3;
	int n = 400, i, k, found = 0;

	(void)state;
	assert_non_null(a);
	assert_non_null(all);
	rt_rng_seed(&rng, 1, 2);
	for (i = 0; i < n; i++) {
		rt_amb_rec r;

		memset(&r, 0, sizeof r);
		r.p = v3(2 * rt_rand(&rng) - 1, 2 * rt_rand(&rng) - 1,
			2 * rt_rand(&rng) - 1);
		r.n = i % 3 == 0 ? v3(0.6, 0, 0.8) : v3(0, 0, 1);
		/* radii over three decades */
		r.rad = 0.002 * pow(1000, rt_rand(&rng));
		r.val[0] = r.val[1] = r.val[2] = 1 + i;
		assert_int_equal(rt_amb_insert(a, &r, acc), 0);
		assert_int_equal(rt_amb_insert(all, &r, 1e6), 0);
	}
	for (k = 0; k < 4000; k++) {
		vec3 x = v3(2 * rt_rand(&rng) - 1, 2 * rt_rand(&rng) - 1,
			2 * rt_rand(&rng) - 1), n0 = v3(0, 0, 1);
		double s1[3] = { 0, 0, 0 }, w1 = 0, s2[3] = { 0, 0, 0 }, w2 = 0;

		rt_amb_lookup(a, x, n0, 0, acc, s1, &w1);
		rt_amb_lookup(all, x, n0, 0, acc, s2, &w2);
		assert_close(w1, w2, 0, 1e-12);
		assert_close(s1[0], s2[0], 0, 1e-12);
		found += w1 > 0;
	}
	/* the test means something: many points have records */
	assert_true(found > 400);
	rt_amb_free(a);
	rt_amb_free(all);
}

/* The records, and so the picture, do not depend on the thread count. */
static void
test_threads(void **state)
{
	render_opts o;
	render_view v;
	trender f[3];
	float *img[3];
	err_rec e;
	int w = 56, h = 40, i;
	render_stats st[3];

	(void)state;
	render_view_default(&v);
	v.vp = v3(3, -4, 1.5);
	v.vd = v3(-0.6, 0.8, -0.4);
	for (i = 0; i < 3; i++) {
		render_opts_default(&o);
		o.ab = 2;
		o.ad = 64;
		o.ar = 0;
		o.samples = 2;
		o.threads = i + 1;
		trender_setup(&f[i], wall_scene, &o);
		img[i] = malloc(3 * sizeof *img[i] * (size_t)(w * h));
		assert_non_null(img[i]);
		assert_int_equal(render_image(f[i].c, &v, w, h, img[i], NULL, NULL,
			&e), ERR_OK);
		render_get_stats(f[i].c, &st[i]);
	}
	assert_true(st[0].amb_records > 0);
	for (i = 1; i < 3; i++) {
		assert_memory_equal(img[0], img[i], 3 * sizeof *img[0] *
			(size_t)(w * h));
		assert_int_equal(st[0].amb_records, st[i].amb_records);
	}
	for (i = 0; i < 3; i++) {
		free(img[i]);
		trender_teardown(&f[i]);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_record_gradients),
		cmocka_unit_test(test_cache_wall),
		cmocka_unit_test(test_lookup_brute),
		cmocka_unit_test(test_threads),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
