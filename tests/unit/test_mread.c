/*
 * Materials read from files: Radiance's plastic and metal are the
 * registry's ward-gmd (the same readings, bit for bit); a function
 * material, integrated through the .cal evaluator, reads what a closed
 * form of the same BRDF reads (a constant lobe is a Lambertian surface;
 * phong.cal is the registry's phong); an asymmetric function is
 * integrated whole; BRTDfunc's luminance and diffuse part; plastic2's
 * orientation expressions; located refusals.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "matread/mread.h"
#include "meter/meter.h"

static char dir[64];

static int
setup(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "/tmp/test_mread.XXXXXX");
	return mkdtemp(dir) == NULL ? -1 : 0;
}

static int
teardown(void **state)
{
	char cmd[128];

	(void)state;
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	return system(cmd) == 0 ? 0 : -1;
}

/* Write text to dir/name; the path. */
static const char *
put(const char *name, const char *text)
{
	static char path[4][128];
	static int k;
	FILE *fp;

	k = (k + 1) % 4;
	snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
	fp = fopen(path[k], "w");
	assert_non_null(fp);
	assert_true(fputs(text, fp) >= 0);
	assert_int_equal(fclose(fp), 0);
	return path[k];
}

static mread_mat *
load(const char *path, const char *name)
{
	mread_opts o;
	mread_mat *m = NULL;
	err_rec e;
	char raypath[300];

	mread_opts_init(&o);
	snprintf(raypath, sizeof raypath, "%s:%s", dir, test_path("cal"));
	o.raypath = raypath;
	err_clear(&e);
	if (mread_load(path, name, &o, &m, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	return m;
}

static int
load_fails(const char *path, const char *name, const char *what, long line)
{
	mread_opts o;
	mread_mat *m = NULL;
	err_rec e;

	mread_opts_init(&o);
	o.raypath = dir;
	err_clear(&e);
	if (mread_load(path, name, &o, &m, &e) == ERR_OK) {
		mread_free(m);
		return 0;
	}
	assert_null(m);
	if (strstr(e.msg, what) == NULL)
		fail_msg("'%s' not in '%s'", what, e.msg);
	assert_int_equal(e.line, line);
	return 1;
}

static meter_reading
reading(const char *id, const brdf_inst *b)
{
	const meter_instrument *ins = meter_instrument_find(id);
	meter_opts o;
	meter_work w;
	meter_reading r;
	err_rec e;

	meter_opts_init(&o);
	meter_work_init(&w);
	err_clear(&e);
	assert_int_equal(meter_read(ins, &ins->geom, b, &o, &w, &r, &e), ERR_OK);
	meter_work_free(&w);
	assert_int_equal(r.status, METER_CONVERGED);
	return r;
}

/* Two readings agree within their error estimates (and a hair). */
static void
agree(meter_reading a, meter_reading b)
{
	assert_close(a.value, b.value, 3.0 * (a.err + b.err) + 1e-4, 0.0);
}

static void
test_plastic_is_ward_gmd(void **state)
{
	mread_mat *m;
	brdf_inst b;
	err_rec e;

	(void)state;
	m = load(put("a.rad", "# a tile\nvoid plastic tile\n0\n0\n"
	    "5 0.4 0.1 0.1 0.05 0.03\n"), NULL);
	brdf_inst_init(&b, brdf_find("ward-gmd"));
	b.colour[0] = 0.4;
	b.colour[1] = b.colour[2] = 0.1;
	b.spec = 0.05;
	brdf_inst_set(&b, 0, 0.03);
	err_clear(&e);
	assert_int_equal(brdf_inst_finish(&b, &e), ERR_OK);
	assert_ptr_equal(mread_inst(m)->model, b.model);
	assert_true(mread_inst(m)->p[1] == 0.03 && !mread_inst(m)->metal);
	assert_true(reading("d523-60", mread_inst(m)).value ==
	    reading("d523-60", &b).value);
	assert_non_null(strstr(mread_title(m), "plastic 'tile'"));
	assert_non_null(strstr(mread_title(m), "a.rad:2"));
	mread_free(m);

	m = load(put("m.rad", "void metal gold 0 0 5 0.9 0.7 0.3 0.9 0.1\n"),
	    "gold");
	assert_true(mread_inst(m)->metal && mread_inst(m)->spec == 0.9);
	mread_free(m);
}

/* A constant lobe k: the surface is Lambertian with albedo
 * C (1 - s) + pi s k. */
static void
test_constant_function_is_lambert(void **state)
{
	mread_mat *m;
	brdf_inst b;
	meter_reading r;

	(void)state;
	put("k.cal", "k(lx, ly, lz) = A5;\n");
	m = load(put("k.rad", "void plasfunc kf 2 k k.cal 0 5 .2 .2 .2 .5 "
	    "0.1\n"), NULL);
	assert_true(mread_inst(m)->model->asymmetric);
	brdf_inst_init(&b, brdf_find("lambert"));
	b.colour[0] = b.colour[1] = b.colour[2] = 0.2 * 0.5 + NUM_PI * 0.5 * 0.1;
	r = reading("d523-60", mread_inst(m));
	agree(r, reading("d523-60", &b));
	r = reading("e430-h2", mread_inst(m));
	agree(r, reading("e430-h2", &b));
	mread_free(m);
}

/* phong.cal through the evaluator against the registry's phong. */
static void
test_phong_cal_is_phong(void **state)
{
	mread_mat *m;
	brdf_inst b;
	err_rec e;

	(void)state;
	m = load(put("p.rad", "void plasfunc ph 2 phong phong.cal 0 5 .5 .5 .5 "
	    ".05 800\n"), NULL);
	brdf_inst_init(&b, brdf_find("phong"));
	b.spec = 0.05;
	brdf_inst_set(&b, 0, 800);
	err_clear(&e);
	assert_int_equal(brdf_inst_finish(&b, &e), ERR_OK);
	agree(reading("d523-20", mread_inst(m)), reading("d523-20", &b));
	agree(reading("d523-60", mread_inst(m)), reading("d523-60", &b));
	assert_int_equal(mread_check(m, &e), ERR_OK);
	mread_free(m);
}

/* A lobe with a part odd across the plane of incidence and not
 * reciprocal, 1 + 2 (v_y - l_y) (positive over the apertures): over
 * apertures symmetric about that plane the odd part adds nothing, which
 * a meter halving its work on the symmetry would get wrong (by 2 % at
 * 60 degrees). */
static void
test_asymmetric_function(void **state)
{
	mread_mat *m, *full;

	(void)state;
	put("h.cal", "side(lx, ly, lz) = 1 + 2 * (-Dy - ly);\n"
	    "all(lx, ly, lz) = 1;\n");
	m = load(put("h.rad", "void plasfunc hf 2 side h.cal 0 4 0 0 0 1\n"),
	    NULL);
	full = load(put("f.rad", "void plasfunc af 2 all h.cal 0 4 0 0 0 1\n"),
	    NULL);
	agree(reading("d523-60", mread_inst(m)),
	    reading("d523-60", mread_inst(full)));
	agree(reading("e430-h2", mread_inst(m)),
	    reading("e430-h2", mread_inst(full)));
	mread_free(m);
	mread_free(full);
}

/* BRTDfunc: front diffuse / pi plus the luminance of the three lobes. */
static void
test_brtdfunc(void **state)
{
	mread_mat *m;
	brdf_inst b;

	(void)state;
	put("b.cal", "kr(lx, ly, lz) = 0.3; kg(lx, ly, lz) = 0.1;\n");
	m = load(put("b.rad", "void BRTDfunc bf 10 0 0 0 0 0 0 kr kg kg b.cal "
	    "0 9 .3 .1 .1 0 0 0 0 0 0\n"), NULL);
	brdf_inst_init(&b, brdf_find("lambert"));
	b.colour[0] = 0.3 + NUM_PI * 0.3;
	b.colour[1] = b.colour[2] = 0.1 + NUM_PI * 0.1;
	agree(reading("d523-60", mread_inst(m)), reading("d523-60", &b));
	mread_free(m);
}

/* The orientation vector: read, evaluated, turned into a rotation. */
static void
test_plastic2_orientation(void **state)
{
	mread_mat *m;

	(void)state;
	put("u.cal", "ux = 0; uy = 1 + Pz;\n");
	m = load(put("u.rad", "void plastic2 br 4 ux uy 0 u.cal 0 6 .5 .5 .5 "
	    ".05 .02 .1\n"), NULL);
	assert_close(mread_rotation(m), 90.0, 1e-12, 0.0);
	assert_true(mread_inst(m)->p[0] == 0.02 && mread_inst(m)->p[1] == 0.1);
	mread_free(m);
}

static void
test_refusals(void **state)
{
	(void)state;
	assert_true(load_fails(put("l.rad", "void light l 0 0 3 1 1 1\n"),
	    NULL, "no material the meter reads", 0));
	assert_true(load_fails(put("l2.rad", "void light l 0 0 3 1 1 1\n"),
	    "l", "is no material the meter reads", 1));
	assert_true(load_fails(put("two.rad", "void plastic a 0 0 5 1 1 1 0 0\n"
	    "void plastic b 0 0 5 1 1 1 0 0\n"), NULL, "2 materials (a, b)", 0));
	assert_true(load_fails(put("two2.rad", "void plastic a 0 0 5 1 1 1 0 0\n"),
	    "c", "no material 'c'", 0));
	put("mir.cal", "m = 0.04 + 0*Rdot;\nz(lx, ly, lz) = 0;\n");
	assert_true(load_fails(put("mir.rad", "\nvoid BRTDfunc bm 10 m m m 0 0 0 "
	    "z z z mir.cal 0 9 0 0 0 0 0 0 0 0 0\n"), NULL, "mirror", 2));
	assert_true(load_fails(put("nof.rad", "void plasfunc p 2 nosuch h.cal 0 "
	    "4 1 1 1 .5\n"), NULL, "nosuch", 1));
	assert_true(load_fails(put("up.rad", "void plastic2 p 4 0 0 1 . 0 6 "
	    ".5 .5 .5 .05 .1 .1\n"), NULL, "along the normal", 1));
	assert_true(load_fails(put("bad.rad", "void plastik p 0 0 5 1 1 1 0 0\n"),
	    NULL, "plastik", 1));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_plastic_is_ward_gmd),
		cmocka_unit_test(test_constant_function_is_lambert),
		cmocka_unit_test(test_phong_cal_is_phong),
		cmocka_unit_test(test_asymmetric_function),
		cmocka_unit_test(test_brtdfunc),
		cmocka_unit_test(test_plastic2_orientation),
		cmocka_unit_test(test_refusals),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
