/*
 * Tests of the fit plan and its reports (flop_plan_, flop_report_): what
 * each output needs, the setters and their messages, the choice of
 * samples and of the white, how a fit is scored, and the pooled errors
 * against a computation of their own; the material names read back as
 * Radiance words.
 */
#include "testutil.h"
#include "testutil_paints.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "colour/flop_plan.h"
#include "radout/radw.h"

static int
read_text(const char *text, flop_set *set, err_rec *e)
{
	FILE *fp = fmemopen((void *)(size_t)text, strlen(text), "r");
	int rc;

	assert_non_null(fp);
	flop_set_init(set);
	rc = flop_read(fp, "t.csv", 0, set, e);
	fclose(fp);
	return rc;
}

/* The report of p for r as text (malloc'ed). */
static char *
report(const flop_plan *p, const flop_result *r, int n)
{
	char *text = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&text, &len);
	err_rec e;

	assert_non_null(fp);
	err_clear(&e);
	assert_int_equal(flop_report_write(fp, p, r, n, "test", &e), ERR_OK);
	fclose(fp);
	return text;
}

static void
test_outputs(void **state)
{
	flop_plan p;
	err_rec e;

	(void)state;
	flop_plan_init(&p);
	/* the default beside the paper's, with the albedo */
	assert_int_equal(p.nkinds, 2);
	assert_int_equal(p.kinds[0], FLOP_PCHIP);
	assert_int_equal(p.kinds[1], FLOP_QUAD);
	assert_int_equal(p.output, FLOP_OUT_TABLE);
	assert_true(p.energy);
	assert_int_equal(p.norm, FLOP_NORM_WHITE);
	flop_plan_output(&p, FLOP_OUT_SUMMARY);
	assert_int_equal(p.nkinds, 2);
	assert_false(p.energy);
	/* a table for plotting shows the default alone ... */
	flop_plan_init(&p);
	flop_plan_output(&p, FLOP_OUT_CURVES);
	assert_int_equal(p.nkinds, 1);
	assert_int_equal(p.kinds[0], FLOP_PCHIP);
	assert_false(p.energy);
	flop_plan_init(&p);
	flop_plan_output(&p, FLOP_OUT_POLAR);
	assert_int_equal(p.nkinds, 1);
	assert_true(p.energy);
	/* ... or every one named; a material the first named */
	flop_plan_init(&p);
	err_clear(&e);
	assert_int_equal(flop_plan_interp(&p, "-i", "quad,lngamma", &e), ERR_OK);
	flop_plan_output(&p, FLOP_OUT_CURVES);
	assert_int_equal(p.nkinds, 2);
	flop_plan_output(&p, FLOP_OUT_RAD);
	assert_int_equal(p.nkinds, 1);
	assert_int_equal(p.kinds[0], FLOP_QUAD);
	assert_true(p.energy);
}

static void
test_setters(void **state)
{
	flop_plan p;
	err_rec e;

	(void)state;
	flop_plan_init(&p);
	err_clear(&e);
	/* refused values name the setting and leave the plan as it was */
	assert_int_equal(flop_plan_interp(&p, "-interp", "cubic", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-interp: unknown interpolant 'cubic'"));
	assert_int_equal(p.nkinds, 2);
	assert_false(p.kinds_named);
	assert_int_equal(flop_plan_angles(&p, "-angles", "15", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-angles: at least 2 angles"));
	assert_int_equal(flop_plan_angles(&p, "-angles", "15,x", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-angles: 'x' is not a number"));
	assert_int_equal(p.nangles, 0);
	assert_int_equal(flop_plan_angles(&p, "-angles", "15,45,110", &e), ERR_OK);
	assert_int_equal(p.nangles, 3);
	assert_close(p.angles[2], 110, 0, 0);
	assert_int_equal(flop_plan_angles(&p, "-angles", "all", &e), ERR_OK);
	assert_int_equal(p.nangles, 0);
	assert_int_equal(flop_plan_white(&p, "-white", "d75/2", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-white: unknown white 'd75/2'"));
	assert_false(p.white_named);
	assert_int_equal(flop_plan_white(&p, "-white", "d50/10", &e), ERR_OK);
	assert_string_equal(p.white, "d50/10");
	assert_true(p.white_named);
	assert_int_equal(flop_plan_primaries(&p, "-p", "adobe", &e), ERR_INPUT);
	assert_string_equal(p.primaries, "srgb");
	assert_int_equal(flop_plan_base(&p, "-base", "bare", &e), ERR_OK);
	assert_int_equal(p.ss, COAT_SS_BARE);
	assert_int_equal(flop_plan_illums(&p, "-illum", "15,45", &e), ERR_OK);
	assert_int_equal(flop_plan_illums(&p, "-illum", "95", &e), ERR_INPUT);
	assert_int_equal(p.nillums, 2);
	/* one clear coat: a mirror twice is one coat, a second form is not */
	assert_int_equal(flop_plan_mirror(&p, "-C", "glossy", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "unknown coat 'glossy'"));
	assert_int_equal(flop_plan_mirror(&p, "-C", "mirror", &e), ERR_OK);
	assert_int_equal(flop_plan_mirror(&p, "-C", "mirror", &e), ERR_OK);
	assert_int_equal(flop_plan_alpha(&p, "-r", "0.1", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-r: one clear coat only"));
	assert_int_equal(p.coat, FLOP_COAT_MIRROR);
	flop_plan_init(&p);
	assert_int_equal(flop_plan_alpha(&p, "-r", "0.00001", &e), ERR_INPUT);
	assert_int_equal(p.coat, FLOP_COAT_NONE);
	assert_int_equal(flop_plan_alpha(&p, "-r", "0.05", &e), ERR_OK);
	assert_int_equal(p.coat, FLOP_COAT_GLOSSY);
	assert_close(p.alpha, 0.05, 0, 0);
	/* the name is one Radiance word */
	assert_int_equal(flop_plan_name(&p, "-M", "a b", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "-M: material name 'a b'"));
	assert_int_equal(flop_plan_name(&p, "-M", "#x", &e), ERR_INPUT);
	assert_null(p.name);
	assert_int_equal(flop_plan_name(&p, "-M", "gold", &e), ERR_OK);
	assert_string_equal(p.name, "gold");
}

static void
test_select(void **state)
{
	const char *text = "sample,illum,aspecular,L,a,b\n"
		"gold A,45,15,90,1,2\ngold A,45,45,50,3,4\ngold A,45,110,20,5,6\n"
		"gold A,15,15,91,1,2\ngold A,15,45,51,3,4\ngold A,15,80,21,5,6\n"
		"silver,45,15,92,1,2\nsilver,45,45,52,3,4\nsilver,45,110,22,5,6\n";
	flop_set set;
	flop_plan p;
	err_rec e;

	(void)state;
	err_clear(&e);
	assert_int_equal(read_text(text, &set, &e), ERR_OK);
	assert_int_equal(set.n, 3);
	flop_plan_init(&p);
	assert_true(flop_plan_selects(&p, test_sample_named(&set, "silver")));
	/* a pattern matches the panel's name or the sample's */
	p.include[p.ninclude++] = "gold*";
	assert_true(flop_plan_selects(&p, test_sample_named(&set, "gold A @15")));
	assert_true(flop_plan_selects(&p, test_sample_named(&set, "gold A @45")));
	assert_false(flop_plan_selects(&p, test_sample_named(&set, "silver")));
	p.exclude[p.nexclude++] = "* @15";
	assert_false(flop_plan_selects(&p, test_sample_named(&set, "gold A @15")));
	assert_true(flop_plan_selects(&p, test_sample_named(&set, "gold A @45")));
	flop_plan_init(&p);
	assert_int_equal(flop_plan_illums(&p, "-illum", "45", &e), ERR_OK);
	assert_false(flop_plan_selects(&p, test_sample_named(&set, "gold A @15")));
	/* select keeps the chosen ones in order */
	assert_int_equal(flop_plan_select(&p, &set), 2);
	assert_int_equal(set.n, 2);
	assert_close(set.s[0].illumination, 45, 0, 0);
	assert_string_equal(set.s[1].name, "silver");
	flop_set_free(&set);
}

static void
test_white(void **state)
{
	const char *text = "sample,illum,aspecular,L* (D65/10),a* (D65/10),"
		"b* (D65/10)\np,45,15,90,1,2\np,45,45,50,3,4\np,45,110,20,5,6\n";
	enum flop_white_from how;
	flop_set set;
	flop_plan p;
	err_rec e;

	(void)state;
	err_clear(&e);
	assert_int_equal(read_text(text, &set, &e), ERR_OK);
	flop_plan_init(&p);
	assert_int_equal(flop_plan_resolve_white(&p, &set, &how, &e), ERR_OK);
	assert_int_equal(how, FLOP_WHITE_HEADERS);
	assert_string_equal(p.white, "d65/10");
	flop_plan_init(&p);
	assert_int_equal(flop_plan_white(&p, "-white", "d65/10", &e), ERR_OK);
	assert_int_equal(flop_plan_resolve_white(&p, &set, &how, &e), ERR_OK);
	assert_int_equal(how, FLOP_WHITE_PLAN);
	assert_int_equal(flop_plan_white(&p, "-white", "d50/2", &e), ERR_OK);
	assert_int_equal(flop_plan_resolve_white(&p, &set, &how, &e), ERR_OK);
	assert_int_equal(how, FLOP_WHITE_CONTRADICTED);
	assert_string_equal(p.white, "d50/2");
	/* a white the headers name but no table has: located at the header */
	snprintf(set.white, sizeof set.white, "d55/10");
	flop_plan_init(&p);
	assert_int_equal(flop_plan_resolve_white(&p, &set, &how, &e), ERR_INPUT);
	assert_string_equal(e.file, "t.csv");
	assert_int_equal(e.line, 1);
	assert_non_null(strstr(e.msg, "white d55/10 is not known"));
	/* no white in the headers: the default */
	set.white[0] = '\0';
	assert_int_equal(flop_plan_resolve_white(&p, &set, &how, &e), ERR_OK);
	assert_int_equal(how, FLOP_WHITE_PLAN);
	assert_string_equal(p.white, "d65/2");
	flop_set_free(&set);
}

/* The reading of s at angle g (which it has). */
static const double *
reading(const flop_sample *s, double g)
{
	int i;

	for (i = 0; i < s->n; i++)
		if (s->r[i].aspecular == g)
			return s->r[i].lab;
	fail_msg("no reading at %g", g);
	return NULL;
}

static void
test_fit_scoring(void **state)
{
	const flop_sample *s;
	flop_result r;
	flop_plan p;
	flop_set set;
	lab_space sp;
	double lab[3], fi;
	err_rec e;
	int k;

	(void)state;
	test_read_paints(&set);
	s = test_sample_named(&set, "silver-metallic-paint");
	err_clear(&e);
	assert_int_equal(lab_space_init(&sp, "d65/2", "srgb", &e), ERR_OK);
	/* every positive angle: leave out 25, 45 and 75 in turn (not the
	 * ends, not -15) */
	flop_plan_init(&p);
	assert_int_equal(flop_plan_fit(&p, &sp, s, FLOP_PCHIP, &r, &e), ERR_OK);
	assert_true(r.loo);
	assert_int_equal(r.hold.n, 3);
	assert_close(r.hold.angle[0], 25, 0, 0);
	assert_close(r.hold.angle[2], 75, 0, 0);
	/* the flop index from the readings, by its formula */
	fi = 2.69 * pow(reading(s, 15)[0] - reading(s, 110)[0], 1.11) /
		pow(reading(s, 45)[0], 0.86);
	assert_true(r.fi_measured);
	assert_close(r.fi, fi, 1e-12, 1e-12);
	assert_close(r.fi, 18.3150, 5e-5, 0);
	/* the paper's scheme: fitted at 15, 45, 110, scored at 25 and 75 by
	 * the curve, which passes through its three readings (without the
	 * clamp, which may hold a channel past its turn) */
	assert_int_equal(flop_plan_angles(&p, "-angles", "15,45,110", &e), ERR_OK);
	p.clamp = FLOP_CLAMP_NONE;
	assert_int_equal(flop_plan_fit(&p, &sp, s, FLOP_QUAD, &r, &e), ERR_OK);
	assert_false(r.loo);
	assert_int_equal(r.hold.n, 2);
	assert_close(r.hold.angle[0], 25, 0, 0);
	assert_close(r.hold.angle[1], 75, 0, 0);
	flop_eval(&r.curve, 45, lab);
	for (k = 0; k < 3; k++)
		assert_close(lab[k], reading(s, 45)[k], 1e-9, 0);
	/* albedo computed for the table, at most 1; none for the summary */
	assert_true(r.energy.max > 0 && r.energy.max <= 1);
	flop_plan_output(&p, FLOP_OUT_SUMMARY);
	assert_int_equal(flop_plan_fit(&p, &sp, s, FLOP_QUAD, &r, &e), ERR_OK);
	assert_close(r.energy.max, 0, 0, 0);
	/* a fit angle the sample lacks: an error without a file (the plan's) */
	assert_int_equal(flop_plan_angles(&p, "-angles", "15,45,100", &e), ERR_OK);
	err_clear(&e);
	assert_int_equal(flop_plan_fit(&p, &sp, s, FLOP_QUAD, &r, &e), ERR_INPUT);
	flop_set_free(&set);
}

static void
test_holdout_angles(void **state)
{
	flop_result r[2];
	double a[FLOP_MAX_ANGLES];

	(void)state;
	memset(r, 0, sizeof r);
	r[0].hold.n = 2;
	r[0].hold.angle[0] = 75;
	r[0].hold.angle[1] = 25;
	r[1].hold.n = 3;
	r[1].hold.angle[0] = 45;
	r[1].hold.angle[1] = 25;
	r[1].hold.angle[2] = 110;
	assert_int_equal(flop_plan_holdout_angles(r, 2, a), 4);
	assert_close(a[0], 25, 0, 0);
	assert_close(a[1], 45, 0, 0);
	assert_close(a[2], 75, 0, 0);
	assert_close(a[3], 110, 0, 0);
	assert_int_equal(flop_plan_holdout_angles(r, 0, a), 0);
}

static int
by_value(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* The pooled row "pchip all" of the summary against the hold-out errors
 * of the results, pooled, sorted and ranked here. */
static void
test_summary(void **state)
{
	flop_result *r;
	flop_plan p;
	flop_set set;
	err_rec e;
	double d00[64 * FLOP_MAX_ANGLES], sum = 0, got[6];
	int n, i, k, m = 0, count;
	char *text, *row;

	(void)state;
	test_read_paints(&set);
	flop_plan_init(&p);
	flop_plan_output(&p, FLOP_OUT_SUMMARY);
	err_clear(&e);
	assert_int_equal(flop_plan_run(&p, &set, &r, &n, &e), ERR_OK);
	assert_int_equal(n, 2 * 17);
	for (i = 0; i < n; i++)
		for (k = 0; k < r[i].hold.n && r[i].curve.kind == FLOP_PCHIP; k++) {
			d00[m] = r[i].hold.de00[k];
			sum += d00[m++];
		}
	assert_int_equal(m, 51);     /* 17 paints x 25, 45, 75 */
	qsort(d00, (size_t)m, sizeof *d00, by_value);
	text = report(&p, r, n);
	assert_non_null(strstr(text, "fit\tangle\tn\tdE00_mean"));
	row = strstr(text, "\npchip\tall\t");
	assert_non_null(row);
	assert_int_equal(sscanf(row, "\npchip\tall\t%d\t%lf\t%lf\t%lf\t%lf\t%lf"
		"\t%lf", &count, &got[0], &got[1], &got[2], &got[3], &got[4],
		&got[5]), 7);
	assert_int_equal(count, m);
	assert_close(got[0], sum / m, 5e-5, 0);
	/* nearest rank: the ceil(0.95 m)-th smallest */
	assert_close(got[1], d00[(int)ceil(0.95 * m) - 1], 5e-5, 0);
	assert_close(got[2], d00[m - 1], 5e-5, 0);
	/* the figures of flopfit(1) and tests/data/paints/README.md */
	assert_close(got[0], 1.05, 0.005, 0);
	assert_close(got[1], 2.80, 0.005, 0);
	assert_close(got[2], 3.35, 0.005, 0);
	free(text);
	free(r);
	flop_set_free(&set);
}

/* Material names read back as one Radiance word; -M's replaces them. */
static void
test_material_names(void **state)
{
	const char *text = "sample,illum,aspecular,L,a,b\n"
		"\"Panel \"\"A\"\" #1\",45,15,90,1,2\n\"Panel \"\"A\"\" #1\",45,45,50,3,4\n"
		"\"Panel \"\"A\"\" #1\",45,110,20,5,6\n"
		"#x,45,15,90,1,2\n";
	flop_result *r;
	flop_plan p;
	flop_set set;
	err_rec e;
	char name[FLOP_NAME_MAX], *rad;
	int n;

	(void)state;
	err_clear(&e);
	/* "#x" starts a comment line: only the first panel is read */
	assert_int_equal(read_text(text, &set, &e), ERR_OK);
	assert_int_equal(set.n, 1);
	flop_plan_init(&p);
	assert_int_equal(flop_plan_mirror(&p, "-C", "mirror", &e), ERR_OK);
	flop_plan_output(&p, FLOP_OUT_RAD);
	assert_int_equal(flop_plan_run(&p, &set, &r, &n, &e), ERR_OK);
	assert_int_equal(n, 1);
	flop_report_material_name(&p, &r[0], name, sizeof name);
	assert_true(radw_word_ok(name));
	rad = report(&p, r, n);
	assert_non_null(strstr(rad, "# test: sample 'Panel \"A\" #1' (t.csv:2)"));
	assert_non_null(strstr(rad, "void BRTDfunc "));
	assert_non_null(strstr(rad, name));
	free(rad);
	assert_int_equal(flop_plan_name(&p, "-M", "panel_a", &e), ERR_OK);
	flop_report_material_name(&p, &r[0], name, sizeof name);
	assert_string_equal(name, "panel_a");
	free(r);
	flop_set_free(&set);
}

/* A stream that fails: the report says so. */
static void
test_write_error(void **state)
{
	flop_result *r;
	flop_plan p;
	flop_set set;
	err_rec e;
	FILE *fp;
	int n;

	(void)state;
	test_read_paints(&set);
	flop_plan_init(&p);
	flop_plan_output(&p, FLOP_OUT_CURVES);
	p.curve_step = 5;
	err_clear(&e);
	assert_int_equal(flop_plan_run(&p, &set, &r, &n, &e), ERR_OK);
	fp = test_unwritable_stream();
	assert_int_equal(flop_report_write(fp, &p, r, n, "test", &e), ERR_SYSTEM);
	fclose(fp);
	free(r);
	flop_set_free(&set);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_outputs),
		cmocka_unit_test(test_setters),
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_white),
		cmocka_unit_test(test_fit_scoring),
		cmocka_unit_test(test_holdout_angles),
		cmocka_unit_test(test_summary),
		cmocka_unit_test(test_material_names),
		cmocka_unit_test(test_write_error),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
