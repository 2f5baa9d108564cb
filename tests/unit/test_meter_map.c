/*
 * The meter's axis maps, an internal of src/meter tested directly: the
 * odd maps of a sample symmetric about the plane of incidence map
 * mirrored points to exactly mirrored points, and agree with the
 * ordinary map on the positive half.
 */
#include "testutil.h"

#include "meter/meter_int.h"

static void
test_odd_maps(void **state)
{
	map_feature f[2] = { { 0.3, 0.02, 0.1, }, { -0.3, 0.02, 0.1 } };
	double cuts[3] = { 0.3, -0.3, 0.0 }, u[MAP_MAX_EDGES], d;
	axis_map m, plain;
	int n, i;

	(void)state;
	/* no feature: one linear cell across 0, the identity */
	axis_map_build_odd(&m, 0.5, NULL, 0, NULL, 0);
	n = axis_map_edges(&m, u);
	assert_int_equal(n, 2);
	assert_close(u[0], -0.5, 0, 0);
	assert_close(u[1], 0.5, 0, 0);
	/* steps at +-0.3: cells split at 0 and at the steps, mirrored, and
	 * the map agrees with the ordinary one on the positive half */
	axis_map_build_odd(&m, 0.5, cuts, 3, f, 2);
	axis_map_build(&plain, -0.5, 0.5, cuts, 3, f, 2);
	n = axis_map_edges(&m, u);
	assert_int_equal(n, 5);
	for (i = 0; i < n; i++)
		assert_true(u[i] == -u[n - 1 - i]);
	for (i = 0; i <= 100; i++) {
		double a = u[n - 1] * i / 100.0, d1, d2, d3;
		double x = axis_map_x(&m, a, &d1), y = axis_map_x(&m, -a, &d2);
		double p = axis_map_x(&plain, plain.seg[plain.n / 2].u0 +
		    (a - m.seg[0].u0), &d3);

		assert_true(y == -x && d1 == d2);
		assert_true(x >= 0.0 && x <= 0.5 && d1 > 0.0);
		assert_close(p, x, 1e-14, 1e-12);
		assert_close(d3, d1, 0, 1e-12);
	}
	assert_close(axis_map_x(&m, u[n - 1], &d), 0.5, 0, 1e-15);
	assert_close(axis_map_x(&m, u[0], &d), -0.5, 0, 1e-15);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_odd_maps),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
