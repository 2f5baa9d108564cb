/* Tests of the base module: error records, strict parsing, guards. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "base/err.h"
#include "base/num.h"
#include "base/parse.h"

static void
test_parse_real_strict(void **state)
{
	static const struct { const char *text; int ok; double value; } cases[] = {
		{ "0.5", 1, 0.5 }, { "1e-3", 1, 1e-3 }, { "-0", 1, 0.0 },
		{ "", 0, 0 }, { "abc", 0, 0 }, { "1.5x", 0, 0 }, { "nan", 0, 0 },
		{ "inf", 0, 0 }, { "1e999", 0, 0 }, { "2", 0, 0 }, { " 0.5 ", 0, 0 },
		{ ".5", 1, 0.5 }, { "-.25", 1, -0.25 }, { "5e-1", 1, 0.5 },
		{ "+0.5", 1, 0.5 }, { "1.", 1, 1.0 }, { "0.5e+0", 1, 0.5 },
		{ " 0.5", 0, 0 }, { "0.5 ", 0, 0 }, { "\t0.5", 0, 0 },
		{ "0x1p-2", 0, 0 }, { "0x0.8", 0, 0 }, { "infinity", 0, 0 },
		{ "NAN", 0, 0 }, { ".", 0, 0 }, { "e5", 0, 0 }, { "1e", 0, 0 },
		{ "1e+", 0, 0 }, { "--1", 0, 0 }, { "1..2", 0, 0 }, { "1,5", 0, 0 },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		err_rec e;
		double v = -1;
		int rc;

		err_clear(&e);
		rc = parse_real(cases[i].text, "-s", -1.0, 1.0, &v, &e);
		if (cases[i].ok) {
			assert_int_equal(rc, ERR_OK);
			assert_close(v, cases[i].value, 0, 0);
		} else {
			assert_int_equal(rc, ERR_INPUT);
			assert_non_null(strstr(e.msg, "-s"));
			assert_close(v, -1.0, 0, 0);    /* output untouched */
		}
	}
}

/* What a refusal says: each reason named, the text as given. */
static void
test_parse_messages(void **state)
{
	static const struct { const char *text; const char *msg; } cases[] = {
		{ "1e-400", "-s: '1e-400' is too small (underflows)" },
		{ "-1e-320", "-s: '-1e-320' is too small (underflows)" },
		{ "1e400", "-s: '1e400' is too large (overflows)" },
		{ "0x32", "-s: '0x32' is not a number" },
		{ " 0.5", "-s: ' 0.5' is not a number" },
		{ "7", "-s: 7 is out of range [-1, 1]" },
		{ "", "-s: missing number" },
	};
	long n = 0;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		err_rec e;
		double v;

		err_clear(&e);
		assert_int_equal(parse_real(cases[i].text, "-s", -1, 1, &v, &e),
			ERR_INPUT);
		assert_string_equal(e.msg, cases[i].msg);
	}
	/* 0 itself does not underflow, nor does the smallest normal number */
	{
		double v = 1;
		err_rec e;

		assert_int_equal(parse_real("0e-400", "x", -1, 1, &v, &e), ERR_OK);
		assert_close(v, 0, 0, 0);
		assert_int_equal(parse_real("2.2250738585072014e-308", "x", -1, 1,
			&v, &e), ERR_OK);
	}
	{
		err_rec e;

		assert_int_equal(parse_long(" 5", "-n", 0, 9, &n, &e), ERR_INPUT);
		assert_int_equal(parse_long("0x5", "-n", 0, 9, &n, &e), ERR_INPUT);
		assert_int_equal(parse_long("5 ", "-n", 0, 9, &n, &e), ERR_INPUT);
		assert_int_equal(parse_long("+5", "-n", 0, 9, &n, &e), ERR_OK);
		assert_int_equal(n, 5);
		assert_int_equal(parse_long("99999999999999999999", "-n", 0, 9, &n,
			&e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "out of range"));
	}
}

static void
test_parse_list(void **state)
{
	double v[4];
	int n = 0;
	err_rec e;

	(void)state;
	assert_int_equal(parse_real_list("1,2.5,3", "x", 0, 10, v, 4, &n, &e), ERR_OK);
	assert_int_equal(n, 3);
	assert_close(v[1], 2.5, 0, 0);
	assert_int_equal(parse_real_list("1,,3", "x", 0, 10, v, 4, &n, &e), ERR_INPUT);
	assert_int_equal(parse_real_list("1,2,3,4,5", "x", 0, 10, v, 4, &n, &e), ERR_INPUT);
}

static void
test_fresnel_oracle(void **state)
{
	/* standards.md §3: n = 1.567 */
	static const double deg[] = { 0, 20, 30, 45, 60, 75, 85 };
	static const double f[] = { 0.048788, 0.049078, 0.050436, 0.059708,
		0.100056, 0.264574, 0.619148 };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof deg / sizeof deg[0]; i++)
		assert_close(num_fresnel_dielectric(1.567, cos(deg[i] * NUM_DEGREE)),
			f[i], 1e-6, 0);
	/* normal incidence closed form ((n-1)/(n+1))^2 */
	assert_close(num_fresnel_dielectric(1.5, 1.0), 0.04, 1e-15, 0);
	assert_close(num_fresnel_dielectric(1.5, 0.0), 1.0, 0, 0);
}

static void
test_exit_status(void **state)
{
	(void)state;
	assert_int_equal(err_exit_status(ERR_OK), 0);
	assert_int_equal(err_exit_status(ERR_INPUT), 1);
	assert_int_equal(err_exit_status(ERR_SYSTEM), 2);
	assert_int_equal(err_exit_status(ERR_NOMEM), 2);
}

static void
test_normalize_zero(void **state)
{
	vec3 z = v3(0, 0, 0), a = v3(3, 0, 4);

	(void)state;
	assert_int_equal(v3_normalize(&z), -1);
	assert_int_equal(v3_normalize(&a), 0);
	assert_close(a.x, 0.6, 1e-15, 0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_parse_real_strict),
		cmocka_unit_test(test_parse_list),
		cmocka_unit_test(test_parse_messages),
		cmocka_unit_test(test_fresnel_oracle),
		cmocka_unit_test(test_exit_status),
		cmocka_unit_test(test_normalize_zero),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
