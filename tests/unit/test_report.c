/*
 * What glossmeter reports: geometry options reshape the instruments (the
 * haze index keeps its D523 angles), a side offset makes a gloss
 * instrument a haze one, bad geometry names the instrument; sweep values
 * from their closed forms; the Fresnel factor of the table.
 */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "report/report.h"

static void
test_select(void **state)
{
	const meter_instrument *mi[3];
	report_geom g;
	report_sel sel;
	err_rec e;

	(void)state;
	memset(&g, 0, sizeof g);
	err_clear(&e);
	assert_int_equal(report_select(NULL, 0, &g, &sel, &e), ERR_OK);
	assert_int_equal(sel.n, meter_instrument_count());
	assert_false(report_geom_any(&g));
	mi[0] = meter_instrument_find("d523-60");
	mi[1] = meter_instrument_find("d4039");
	mi[2] = NULL;
	g.theta = 45;
	g.have_theta = 1;
	g.rotation = 30;
	g.have_rot = 1;
	assert_true(report_geom_any(&g));
	assert_int_equal(report_select(mi, 3, &g, &sel, &e), ERR_OK);
	assert_true(sel.ins[0].geom.theta == 45 && sel.ins[0].geom.rotation == 30);
	assert_true(sel.ins[1].geom.theta == mi[1]->geom.theta);
	assert_true(sel.ins[1].geom.rotation == 30);
	assert_int_equal(sel.ins[2].kind, METER_GLOSS);
	g.offset = 2;
	g.have_offset = 1;
	assert_int_equal(report_select(mi, 1, &g, &sel, &e), ERR_OK);
	assert_int_equal(sel.ins[0].kind, METER_HAZE);
	g.theta = 95;
	assert_int_equal(report_select(mi, 1, &g, &sel, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "d523-60: "));
}

static void
test_sweep(void **state)
{
	const brdf_model *m = brdf_find("ward-gmd");
	brdf_inst b;
	int which, log_scale;
	err_rec e;

	(void)state;
	assert_close(report_sweep_value(0.001, 0.3, 4, 1, 1),
	    0.001 * pow(300.0, 1.0 / 3.0), 0, 1e-15);
	assert_close(report_sweep_value(1, 4, 4, 2, 0), 3, 0, 1e-15);
	assert_true(report_sweep_value(1, 4, 1, 0, 1) == 1);
	brdf_inst_init(&b, m);
	err_clear(&e);
	assert_int_equal(report_sweep_plan(&b, "rough", 0.001, 0.3, 0, &which,
	    &log_scale, &e), ERR_OK);
	assert_true(which == m->roughness && log_scale);
	assert_int_equal(report_sweep_plan(&b, "spec", 0, 1, 0, &which,
	    &log_scale, &e), ERR_OK);
	assert_false(log_scale);
	assert_int_equal(report_sweep_plan(&b, "rough", 0, 0.3, 2, &which,
	    &log_scale, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "positive bounds"));
	assert_int_equal(report_sweep_plan(&b, "rough", 0.001, 3, 1, &which,
	    &log_scale, &e), ERR_INPUT);
}

static void
test_fresnel(void **state)
{
	const meter_instrument *g60 = meter_instrument_find("d523-60");
	brdf_inst b;
	meter_opts o;

	(void)state;
	brdf_inst_init(&b, brdf_find("phong"));
	meter_opts_init(&o);
	assert_true(report_fresnel(g60, &b, &o) == 1.0);
	o.fresnel_scale = 1;
	/* the standard (n = 1.567) at 60 degrees, unpolarised Fresnel */
	assert_close(report_fresnel(g60, &b, &o), 0.1000560322, 1e-9, 0);
	assert_true(isnan(report_fresnel(meter_instrument_find("d4039"), &b, &o)));
	brdf_inst_init(&b, brdf_find("cook-torrance"));
	assert_true(report_fresnel(g60, &b, &o) == 1.0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_sweep),
		cmocka_unit_test(test_fresnel),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
