/*
 * Tests of the colorimetry module (lab_): conversions against published
 * test vectors and matrices, round trips, and CIEDE2000 against the test
 * data of Sharma, Wu & Dalal (2005).
 */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "base/err.h"
#include "colour/lab.h"

static void
assert_vec_close(const double *a, const double *b, int n, double tol)
{
	int i;

	for (i = 0; i < n; i++)
		assert_close(a[i], b[i], tol, 0);
}

/* standards.md §6: D65 white from xy (0.3127, 0.3290), Y scaled to 1. */
static void
test_reference_vectors(void **state)
{
	static const struct {
		double lab[3], xyz[3], rgb[3];
	} cases[] = {
		{ { 50, 0, 0 }, { 0.1750612, 0.1841865, 0.2005898 },
			{ 0.1841865, 0.1841865, 0.1841865 } },
		{ { 50, 20, -30 }, { 0.2146397, 0.1841865, 0.4047390 },
			{ 0.2106684, 0.1543087, 0.4021683 } },
	};
	lab_space s;
	err_rec e;
	size_t i;

	(void)state;
	assert_int_equal(lab_space_init(&s, "d65/2", "srgb", &e), ERR_OK);
	assert_close(s.white[0], 0.950456, 1e-6, 0);
	assert_close(s.white[2], 1.089058, 1e-6, 0);
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double xyz[3], rgb[3], back[3];

		lab_to_xyz(cases[i].lab, s.white, xyz);
		assert_vec_close(xyz, cases[i].xyz, 3, 5e-8);
		lab_to_rgb(&s, cases[i].lab, rgb);
		assert_vec_close(rgb, cases[i].rgb, 3, 5e-8);
		lab_from_rgb(&s, rgb, back);
		assert_vec_close(back, cases[i].lab, 3, 1e-10);
	}
}

/* IEC 61966-2-1 sRGB matrices as published (4 decimals). */
static const lab_mat3 srgb_to_xyz_pub = { {
	{ 0.4124, 0.3576, 0.1805 },
	{ 0.2126, 0.7152, 0.0722 },
	{ 0.0193, 0.1192, 0.9505 },
} };
static const lab_mat3 xyz_to_srgb_pub = { {
	{ 3.2406, -1.5372, -0.4986 },
	{ -0.9689, 1.8758, 0.0415 },
	{ 0.0557, -0.2040, 1.0570 },
} };

static void
test_srgb_matrix_derived(void **state)
{
	const lab_primaries *p;
	lab_mat3 m, inv, pub_inv;
	double w[3];
	err_rec e;
	int i, j;

	(void)state;
	assert_int_equal(lab_primaries_lookup("srgb", &p, &e), ERR_OK);
	assert_int_equal(lab_rgb_matrix(p, &m, &e), ERR_OK);
	assert_int_equal(lab_mat3_invert(&m, &inv), ERR_OK);
	assert_int_equal(lab_mat3_invert(&srgb_to_xyz_pub, &pub_inv), ERR_OK);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			/* forward matrix: agrees to 4 decimals */
			assert_close(m.m[i][j], srgb_to_xyz_pub.m[i][j], 5e-5, 0);
			/* The published inverse is the inverse of the rounded
			 * forward matrix (checked here to 4 decimals), so the
			 * exact inverse differs from it by up to 4e-4. */
			assert_close(pub_inv.m[i][j], xyz_to_srgb_pub.m[i][j], 5e-5, 0);
			assert_close(inv.m[i][j], xyz_to_srgb_pub.m[i][j], 4e-4, 0);
		}
	/* rows of the forward matrix sum to the white */
	lab_white_from_xy(0.3127, 0.3290, w);
	for (i = 0; i < 3; i++)
		assert_close(m.m[i][0] + m.m[i][1] + m.m[i][2], w[i], 1e-14, 0);
}

static void
test_radiance_primaries(void **state)
{
	lab_space s;
	double rgb[3], lab[3] = { 100, 0, 0 };
	err_rec e;

	(void)state;
	assert_int_equal(lab_space_init(&s, "d65/2", "radiance", &e), ERR_OK);
	/* Radiance's bright(): 0.265 R + 0.670 G + 0.065 B (3 decimals) */
	assert_close(s.luminance[0], 0.265, 5e-4, 0);
	assert_close(s.luminance[1], 0.670, 5e-4, 0);
	assert_close(s.luminance[2], 0.065, 5e-4, 0);
	/* equal-energy white: XYZ (1, 1, 1) */
	assert_vec_close(s.rgb_white, (const double[]){ 1, 1, 1 }, 3, 1e-15);
	/* the CIELAB white (D65) is adapted onto Radiance's white */
	lab_to_rgb(&s, lab, rgb);
	assert_vec_close(rgb, (const double[]){ 1, 1, 1 }, 3, 1e-12);
}

/* standards.md §6 whites, Y = 100: D65/2 as derived there from xy, the
 * others as tabulated (ASTM E308), which the chromaticities match to 3e-3. */
static void
test_whites(void **state)
{
	static const struct {
		const char *name;
		double xyz[3];
	} cases[] = {
		{ "d65/2", { 95.0456, 100, 108.9058 } },
		{ "D65", { 95.0456, 100, 108.9058 } },
		{ "d65/10", { 94.811, 100, 107.304 } },
		{ "d50/2", { 96.422, 100, 82.521 } },
		{ "d50/10", { 96.720, 100, 81.427 } },  /* ASTM E308 */
	};
	size_t i;
	err_rec e;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double w[3];

		assert_int_equal(lab_white_lookup(cases[i].name, w, &e), ERR_OK);
		assert_close(100 * w[0], cases[i].xyz[0], 2e-3, 0);
		assert_close(100 * w[1], cases[i].xyz[1], 0, 0);
		assert_close(100 * w[2], cases[i].xyz[2], 3e-3, 0);
	}
	err_clear(&e);
	assert_int_equal(lab_white_lookup("d75/2", (double[3]){ 0 }, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "'d75/2'"));
	/* an illuminant alone is its 2 degree observer, by name and by value */
	assert_string_equal(lab_white_canonical("D65"), "d65/2");
	assert_string_equal(lab_white_canonical("d50"), "d50/2");
	assert_string_equal(lab_white_canonical("D65/10"), "d65/10");
	assert_null(lab_white_canonical("d75"));
	{
		double a[3], b[3];

		assert_int_equal(lab_white_lookup("d65", a, &e), ERR_OK);
		assert_int_equal(lab_white_lookup("d65/2", b, &e), ERR_OK);
		assert_memory_equal(a, b, sizeof a);
	}
}

/* Bradford D65 -> D50 as published by B. Lindbloom (computed with the
 * ASTM E308 whites, which we pass in). */
static void
test_bradford(void **state)
{
	static const lab_mat3 pub = { {
		{ 1.0478112, 0.0228866, -0.0501270 },
		{ 0.0295424, 0.9904844, -0.0170491 },
		{ -0.0092345, 0.0150436, 0.7521316 },
	} };
	const double d65[3] = { 0.95047, 1.0, 1.08883 };
	const double d50[3] = { 0.96422, 1.0, 0.82521 };
	lab_mat3 m, id;
	double w[3];
	int i, j;

	(void)state;
	lab_bradford(d65, d50, &m);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			assert_close(m.m[i][j], pub.m[i][j], 6e-8, 0);
	lab_mat3_apply(&m, d65, w);
	assert_vec_close(w, d50, 3, 1e-14);
	lab_bradford(d50, d50, &id);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			assert_close(id.m[i][j], i == j, 1e-14, 0);
}

static void
test_round_trips(void **state)
{
	static const char *const wnames[] = { "d65/2", "d65/10", "d50/2", "d50/10" };
	static const char *const pnames[] = { "srgb", "radiance" };
	size_t w, p;
	int li, ai, bi;

	(void)state;
	for (w = 0; w < 4; w++)
		for (p = 0; p < 2; p++) {
			lab_space s;
			err_rec e;
			double rgb[3];

			assert_int_equal(lab_space_init(&s, wnames[w], pnames[p], &e),
				ERR_OK);
			/* the CIELAB white is RGB (1,1,1) in every space */
			lab_to_rgb(&s, (const double[]){ 100, 0, 0 }, rgb);
			assert_vec_close(rgb, (const double[]){ 1, 1, 1 }, 3, 1e-12);
			/* L* below 8 uses the linear branch: cover it */
			for (li = 0; li <= 14; li++)
				for (ai = -2; ai <= 2; ai++)
					for (bi = -2; bi <= 2; bi++) {
						double lab[3] = { li * 10.0 + 0.5,
							ai * 40.0, bi * 40.0 };
						double xyz[3], back[3];

						lab_to_xyz(lab, s.white, xyz);
						lab_from_xyz(xyz, s.white, back);
						assert_vec_close(back, lab, 3, 1e-9);
						lab_to_rgb(&s, lab, rgb);
						lab_from_rgb(&s, rgb, back);
						assert_vec_close(back, lab, 3, 1e-9);
					}
		}
}

/* The two branches of the L* function meet at L* = 8 (kappa eps = 8). */
static void
test_lstar_continuity(void **state)
{
	double white[3] = { 1, 1, 1 }, xyz[3], lab[3];

	(void)state;
	assert_close(LAB_KAPPA * LAB_EPSILON, 8.0, 1e-15, 0);
	lab_to_xyz((const double[]){ 8.0, 0, 0 }, white, xyz);
	assert_close(xyz[1], pow(24.0 / 116.0, 3.0), 1e-16, 0);
	assert_close(xyz[1], 8.0 / LAB_KAPPA, 1e-16, 0);
	lab_from_xyz((const double[]){ 0.5, 0.5, 0.5 }, white, lab);
	assert_close(lab[0], 116.0 * cbrt(0.5) - 16.0, 1e-12, 0);
	assert_close(lab[1], 0, 1e-12, 0);
}

/* Sharma, Wu & Dalal, Color Res. Appl. 30(1) 2005, Table 1: all 34 pairs. */
static const double sharma[34][7] = {
	{ 50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425 },
	{ 50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615 },
	{ 50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412 },
	{ 50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000 },
	{ 50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000 },
	{ 50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000 },
	{ 50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669 },
	{ 50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669 },
	{ 50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792 },
	{ 50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792 },
	{ 50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195 },
	{ 50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195 },
	{ 50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045 },
	{ 50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045 },
	{ 50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461 },
	{ 50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065 },
	{ 50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492 },
	{ 50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977 },
	{ 50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030 },
	{ 50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535 },
	{ 50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000 },
	{ 50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000 },
	{ 50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000 },
	{ 50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000 },
	{ 60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644 },
	{ 63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630 },
	{ 61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731 },
	{ 35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645 },
	{ 22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373 },
	{ 36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146 },
	{ 90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441 },
	{ 90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381 },
	{ 6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377 },
	{ 2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082 },
};

static void
test_de2000_sharma(void **state)
{
	int i;

	(void)state;
	for (i = 0; i < 34; i++) {
		const double *p = sharma[i];

		/* the table gives 4 decimals */
		assert_close(lab_de2000(p, p + 3), p[6], 5e-5, 0);
		assert_close(lab_de2000(p + 3, p), p[6], 5e-5, 0);
	}
	assert_close(lab_de2000(sharma[0], sharma[0]), 0, 0, 0);
	/* neutrals differing in lightness only: dE00 = dL / S_L with
	 * S_L = 1 + 0.015 (Lbar - 50)^2 / sqrt(20 + (Lbar - 50)^2), Lbar = 51 */
	assert_close(lab_de2000((const double[]){ 50, 0, 0 },
		(const double[]){ 52, 0, 0 }), 2.0 / (1.0 + 0.015 / sqrt(21.0)),
		1e-14, 0);
}

static void
test_de76(void **state)
{
	(void)state;
	assert_close(lab_de76((const double[]){ 50, 1, 2 },
		(const double[]){ 53, 5, 2 }), 5.0, 1e-15, 0);
}

static void
test_srgb_encode(void **state)
{
	(void)state;
	assert_close(lab_srgb_encode(0.0031308), 0.04045, 1e-6, 0);
	assert_close(lab_srgb_encode(1.0), 1.0, 1e-12, 0);
	assert_close(lab_srgb_encode(-0.5), 0.0, 0, 0);
	assert_close(lab_srgb_encode(NAN), 0.0, 0, 0);
	assert_close(lab_srgb_encode(0.5), 1.055 * pow(0.5, 1 / 2.4) - 0.055,
		1e-15, 0);
}

static void
test_bad_names(void **state)
{
	lab_space s;
	const lab_primaries *p;
	lab_primaries bad = { "bad", { { 0.2, 0.2 }, { 0.4, 0.4 }, { 0.6, 0.3 },
		{ 0.3, 0.3 } } };
	lab_mat3 m;
	err_rec e;

	(void)state;
	assert_int_equal(lab_space_init(&s, "d65/2", "adobe", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "'adobe'"));
	assert_int_equal(lab_primaries_lookup("nope", &p, &e), ERR_INPUT);
	/* three primaries on the line x = y cannot span XYZ */
	bad.xy[2][0] = 0.6;
	bad.xy[2][1] = 0.6;
	assert_int_equal(lab_rgb_matrix(&bad, &m, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "collinear"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reference_vectors),
		cmocka_unit_test(test_srgb_matrix_derived),
		cmocka_unit_test(test_radiance_primaries),
		cmocka_unit_test(test_whites),
		cmocka_unit_test(test_bradford),
		cmocka_unit_test(test_round_trips),
		cmocka_unit_test(test_lstar_continuity),
		cmocka_unit_test(test_de2000_sharma),
		cmocka_unit_test(test_de76),
		cmocka_unit_test(test_srgb_encode),
		cmocka_unit_test(test_bad_names),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
