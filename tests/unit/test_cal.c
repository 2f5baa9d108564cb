/*
 * Tests of the .cal language.  Expected values come from C: libm, closed
 * forms, hand-parenthesised C expressions and C re-implementations of the
 * test .cal files -- never from the evaluator itself.
 */
#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "base/num.h"
#include "cal/cal.h"

#define DATA "tests/data/cal/"

/* A linked program from text (ray variables and x, y, z declared). */
static cal_prog *
build(const char *text, err_rec *e)
{
	cal_prog *p = cal_prog_new(NULL, e);

	assert_non_null(p);
	assert_int_equal(cal_prog_add_ray_vars(p, e), ERR_OK);
	assert_true(cal_prog_external(p, "x", e) >= 0);
	assert_true(cal_prog_external(p, "y", e) >= 0);
	assert_true(cal_prog_external(p, "z", e) >= 0);
	if (cal_prog_load_string(p, "test.cal", text, e) < 0 ||
	    cal_prog_link(p, e) < 0) {
		print_error("%s:%ld: %s\n", e->file, e->line, e->msg);
		fail();
	}
	return p;
}

static double
eval_ok(cal_prog *p, cal_state *s, const char *text)
{
	err_rec e;
	double v = NAN;

	err_clear(&e);
	if (cal_eval_expr(p, s, text, &v, &e) != ERR_OK) {
		print_error("'%s': %s:%ld: %s\n", text, e.file, e.line, e.msg);
		fail();
	}
	return v;
}

static int
eval_status(cal_prog *p, cal_state *s, const char *text, err_rec *e)
{
	double v = 0;

	err_clear(e);
	return cal_eval_expr(p, s, text, &v, e);
}

typedef struct { const char *text; double want; } expr_case;

/* Every case of a table in s, to 1e-14 relative. */
static void
check_table(cal_prog *p, cal_state *s, const expr_case *c, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++) {
		double v = eval_ok(p, s, c[i].text);

		if (!(fabs(v - c[i].want) <= 1e-14 * fmax(1.0, fabs(c[i].want)))) {
			print_error("'%s' = %.17g, want %.17g\n", c[i].text, v, c[i].want);
			fail();
		}
	}
}

static void
run_table(const expr_case *c, size_t n, const char *defs)
{
	err_rec e;
	cal_prog *p = build(defs, &e);
	cal_state *s = cal_state_new(p, &e);

	assert_non_null(s);
	cal_state_set(s, cal_prog_external(p, "x", &e), 3);
	cal_state_set(s, cal_prog_external(p, "y", &e), 2);
	cal_state_set(s, cal_prog_external(p, "z", &e), 4);
	check_table(p, s, c, n);
	cal_state_free(s);
	cal_prog_free(p);
}

#define N(a) (sizeof (a) / sizeof (a)[0])

/* ---- arithmetic and precedence -------------------------------------- */

static void
test_arithmetic(void **unused)
{
	static const expr_case c[] = {
		{ "1", 1 }, { ".5", 0.5 }, { "1e-3", 1e-3 }, { "2.5E+2", 250 },
		{ "2.5e2", 250 }, { "3.", 3 }, { "1E3", 1000 }, { "0.125e-1", 0.0125 },
		{ "1+2", 3 }, { "7-10", -3 }, { "6*7", 42 }, { "1/4", 0.25 },
		{ "2^10", 1024 }, { "2^0.5", 1.4142135623730951 }, { "4^-0.5", 0.5 },
		{ "(1+2)*(3+4)", 21 }, { "((((5))))", 5 }, { "-(-(3))", 3 },
		{ "--3", 3 }, { "+3", 3 }, { "2*-3", -6 }, { "2--3", 5 },
		{ "1 + 2 * 3 - 4 / 8", 6.5 },
		{ "{ comment } 1 { another { nested } } + 1", 2 },
		{ "x*y+z", 3.0 * 2 + 4 }, { "-x^2", 9 }, { "-x^y^2", 81 },
		{ "(-x)^2", 9 }, { "-(x^2)", -9 }, { "0-x^2", -9 },
		{ "2^3^2", 512 }, { "-2^2", 4 }, { "x/y/z", 3.0 / 2 / 4 },
		{ "x-y-z", 3.0 - 2 - 4 }, { "0^0", 1 }, { "(-8)^(1/1)", -8 },
		{ "(-2)^3", -8 },
	};
	(void)unused;
	run_table(c, N(c), "dummy = 0;");
}


/* Numbers and externals (x = 3, y = 2, z = 4) in every operator pairing. */
static void
test_precedence_table(void **unused)
{
	/* expectations: the same expressions parenthesised by hand, in C */
	const expr_case precedence[] = {
		{ "3+2+4", ((3.0 + 2.0) + 4.0) },
		{ "-3+2+4", (((-3.0) + 2.0) + 4.0) },
		{ "3+-2+4", ((3.0 + (-2.0)) + 4.0) },
		{ "3+2+-4", ((3.0 + 2.0) + (-4.0)) },
		{ "3+2-4", ((3.0 + 2.0) - 4.0) },
		{ "-3+2-4", (((-3.0) + 2.0) - 4.0) },
		{ "3+-2-4", ((3.0 + (-2.0)) - 4.0) },
		{ "3+2--4", ((3.0 + 2.0) - (-4.0)) },
		{ "3+2*4", (3.0 + (2.0 * 4.0)) },
		{ "-3+2*4", ((-3.0) + (2.0 * 4.0)) },
		{ "3+-2*4", (3.0 + ((-2.0) * 4.0)) },
		{ "3+2*-4", (3.0 + (2.0 * (-4.0))) },
		{ "3+2/4", (3.0 + (2.0 / 4.0)) },
		{ "-3+2/4", ((-3.0) + (2.0 / 4.0)) },
		{ "3+-2/4", (3.0 + ((-2.0) / 4.0)) },
		{ "3+2/-4", (3.0 + (2.0 / (-4.0))) },
		{ "3+2^4", (3.0 + pow(2.0, 4.0)) },
		{ "-3+2^4", ((-3.0) + pow(2.0, 4.0)) },
		{ "3+-2^4", (3.0 + pow((-2.0), 4.0)) },
		{ "3+2^-4", (3.0 + pow(2.0, (-4.0))) },
		{ "3-2+4", ((3.0 - 2.0) + 4.0) },
		{ "-3-2+4", (((-3.0) - 2.0) + 4.0) },
		{ "3--2+4", ((3.0 - (-2.0)) + 4.0) },
		{ "3-2+-4", ((3.0 - 2.0) + (-4.0)) },
		{ "3-2-4", ((3.0 - 2.0) - 4.0) },
		{ "-3-2-4", (((-3.0) - 2.0) - 4.0) },
		{ "3--2-4", ((3.0 - (-2.0)) - 4.0) },
		{ "3-2--4", ((3.0 - 2.0) - (-4.0)) },
		{ "3-2*4", (3.0 - (2.0 * 4.0)) },
		{ "-3-2*4", ((-3.0) - (2.0 * 4.0)) },
		{ "3--2*4", (3.0 - ((-2.0) * 4.0)) },
		{ "3-2*-4", (3.0 - (2.0 * (-4.0))) },
		{ "3-2/4", (3.0 - (2.0 / 4.0)) },
		{ "-3-2/4", ((-3.0) - (2.0 / 4.0)) },
		{ "3--2/4", (3.0 - ((-2.0) / 4.0)) },
		{ "3-2/-4", (3.0 - (2.0 / (-4.0))) },
		{ "3-2^4", (3.0 - pow(2.0, 4.0)) },
		{ "-3-2^4", ((-3.0) - pow(2.0, 4.0)) },
		{ "3--2^4", (3.0 - pow((-2.0), 4.0)) },
		{ "3-2^-4", (3.0 - pow(2.0, (-4.0))) },
		{ "3*2+4", ((3.0 * 2.0) + 4.0) },
		{ "-3*2+4", (((-3.0) * 2.0) + 4.0) },
		{ "3*-2+4", ((3.0 * (-2.0)) + 4.0) },
		{ "3*2+-4", ((3.0 * 2.0) + (-4.0)) },
		{ "3*2-4", ((3.0 * 2.0) - 4.0) },
		{ "-3*2-4", (((-3.0) * 2.0) - 4.0) },
		{ "3*-2-4", ((3.0 * (-2.0)) - 4.0) },
		{ "3*2--4", ((3.0 * 2.0) - (-4.0)) },
		{ "3*2*4", ((3.0 * 2.0) * 4.0) },
		{ "-3*2*4", (((-3.0) * 2.0) * 4.0) },
		{ "3*-2*4", ((3.0 * (-2.0)) * 4.0) },
		{ "3*2*-4", ((3.0 * 2.0) * (-4.0)) },
		{ "3*2/4", ((3.0 * 2.0) / 4.0) },
		{ "-3*2/4", (((-3.0) * 2.0) / 4.0) },
		{ "3*-2/4", ((3.0 * (-2.0)) / 4.0) },
		{ "3*2/-4", ((3.0 * 2.0) / (-4.0)) },
		{ "3*2^4", (3.0 * pow(2.0, 4.0)) },
		{ "-3*2^4", ((-3.0) * pow(2.0, 4.0)) },
		{ "3*-2^4", (3.0 * pow((-2.0), 4.0)) },
		{ "3*2^-4", (3.0 * pow(2.0, (-4.0))) },
		{ "3/2+4", ((3.0 / 2.0) + 4.0) },
		{ "-3/2+4", (((-3.0) / 2.0) + 4.0) },
		{ "3/-2+4", ((3.0 / (-2.0)) + 4.0) },
		{ "3/2+-4", ((3.0 / 2.0) + (-4.0)) },
		{ "3/2-4", ((3.0 / 2.0) - 4.0) },
		{ "-3/2-4", (((-3.0) / 2.0) - 4.0) },
		{ "3/-2-4", ((3.0 / (-2.0)) - 4.0) },
		{ "3/2--4", ((3.0 / 2.0) - (-4.0)) },
		{ "3/2*4", ((3.0 / 2.0) * 4.0) },
		{ "-3/2*4", (((-3.0) / 2.0) * 4.0) },
		{ "3/-2*4", ((3.0 / (-2.0)) * 4.0) },
		{ "3/2*-4", ((3.0 / 2.0) * (-4.0)) },
		{ "3/2/4", ((3.0 / 2.0) / 4.0) },
		{ "-3/2/4", (((-3.0) / 2.0) / 4.0) },
		{ "3/-2/4", ((3.0 / (-2.0)) / 4.0) },
		{ "3/2/-4", ((3.0 / 2.0) / (-4.0)) },
		{ "3/2^4", (3.0 / pow(2.0, 4.0)) },
		{ "-3/2^4", ((-3.0) / pow(2.0, 4.0)) },
		{ "3/-2^4", (3.0 / pow((-2.0), 4.0)) },
		{ "3/2^-4", (3.0 / pow(2.0, (-4.0))) },
		{ "3^2+4", (pow(3.0, 2.0) + 4.0) },
		{ "-3^2+4", (pow((-3.0), 2.0) + 4.0) },
		{ "3^-2+4", (pow(3.0, (-2.0)) + 4.0) },
		{ "3^2+-4", (pow(3.0, 2.0) + (-4.0)) },
		{ "3^2-4", (pow(3.0, 2.0) - 4.0) },
		{ "-3^2-4", (pow((-3.0), 2.0) - 4.0) },
		{ "3^-2-4", (pow(3.0, (-2.0)) - 4.0) },
		{ "3^2--4", (pow(3.0, 2.0) - (-4.0)) },
		{ "3^2*4", (pow(3.0, 2.0) * 4.0) },
		{ "-3^2*4", (pow((-3.0), 2.0) * 4.0) },
		{ "3^-2*4", (pow(3.0, (-2.0)) * 4.0) },
		{ "3^2*-4", (pow(3.0, 2.0) * (-4.0)) },
		{ "3^2/4", (pow(3.0, 2.0) / 4.0) },
		{ "-3^2/4", (pow((-3.0), 2.0) / 4.0) },
		{ "3^-2/4", (pow(3.0, (-2.0)) / 4.0) },
		{ "3^2/-4", (pow(3.0, 2.0) / (-4.0)) },
		{ "3^2^4", pow(3.0, pow(2.0, 4.0)) },
		{ "-3^2^4", pow((-3.0), pow(2.0, 4.0)) },
		{ "3^-2^4", pow(3.0, pow((-2.0), 4.0)) },
		{ "3^2^-4", pow(3.0, pow(2.0, (-4.0))) },
		{ "(3+2)+4", ((3.0 + 2.0) + 4.0) },
		{ "3+(2+4)", (3.0 + (2.0 + 4.0)) },
		{ "(3+2)-4", ((3.0 + 2.0) - 4.0) },
		{ "3+(2-4)", (3.0 + (2.0 - 4.0)) },
		{ "(3+2)*4", ((3.0 + 2.0) * 4.0) },
		{ "3+(2*4)", (3.0 + (2.0 * 4.0)) },
		{ "(3+2)/4", ((3.0 + 2.0) / 4.0) },
		{ "3+(2/4)", (3.0 + (2.0 / 4.0)) },
		{ "(3+2)^4", pow((3.0 + 2.0), 4.0) },
		{ "3+(2^4)", (3.0 + pow(2.0, 4.0)) },
		{ "(3-2)+4", ((3.0 - 2.0) + 4.0) },
		{ "3-(2+4)", (3.0 - (2.0 + 4.0)) },
		{ "(3-2)-4", ((3.0 - 2.0) - 4.0) },
		{ "3-(2-4)", (3.0 - (2.0 - 4.0)) },
		{ "(3-2)*4", ((3.0 - 2.0) * 4.0) },
		{ "3-(2*4)", (3.0 - (2.0 * 4.0)) },
		{ "(3-2)/4", ((3.0 - 2.0) / 4.0) },
		{ "3-(2/4)", (3.0 - (2.0 / 4.0)) },
		{ "(3-2)^4", pow((3.0 - 2.0), 4.0) },
		{ "3-(2^4)", (3.0 - pow(2.0, 4.0)) },
		{ "(3*2)+4", ((3.0 * 2.0) + 4.0) },
		{ "3*(2+4)", (3.0 * (2.0 + 4.0)) },
		{ "(3*2)-4", ((3.0 * 2.0) - 4.0) },
		{ "3*(2-4)", (3.0 * (2.0 - 4.0)) },
		{ "(3*2)*4", ((3.0 * 2.0) * 4.0) },
		{ "3*(2*4)", (3.0 * (2.0 * 4.0)) },
		{ "(3*2)/4", ((3.0 * 2.0) / 4.0) },
		{ "3*(2/4)", (3.0 * (2.0 / 4.0)) },
		{ "(3*2)^4", pow((3.0 * 2.0), 4.0) },
		{ "3*(2^4)", (3.0 * pow(2.0, 4.0)) },
		{ "(3/2)+4", ((3.0 / 2.0) + 4.0) },
		{ "3/(2+4)", (3.0 / (2.0 + 4.0)) },
		{ "(3/2)-4", ((3.0 / 2.0) - 4.0) },
		{ "3/(2-4)", (3.0 / (2.0 - 4.0)) },
		{ "(3/2)*4", ((3.0 / 2.0) * 4.0) },
		{ "3/(2*4)", (3.0 / (2.0 * 4.0)) },
		{ "(3/2)/4", ((3.0 / 2.0) / 4.0) },
		{ "3/(2/4)", (3.0 / (2.0 / 4.0)) },
		{ "(3/2)^4", pow((3.0 / 2.0), 4.0) },
		{ "3/(2^4)", (3.0 / pow(2.0, 4.0)) },
		{ "(3^2)+4", (pow(3.0, 2.0) + 4.0) },
		{ "3^(2+4)", pow(3.0, (2.0 + 4.0)) },
		{ "(3^2)-4", (pow(3.0, 2.0) - 4.0) },
		{ "3^(2-4)", pow(3.0, (2.0 - 4.0)) },
		{ "(3^2)*4", (pow(3.0, 2.0) * 4.0) },
		{ "3^(2*4)", pow(3.0, (2.0 * 4.0)) },
		{ "(3^2)/4", (pow(3.0, 2.0) / 4.0) },
		{ "3^(2/4)", pow(3.0, (2.0 / 4.0)) },
		{ "(3^2)^4", pow(pow(3.0, 2.0), 4.0) },
		{ "3^(2^4)", pow(3.0, pow(2.0, 4.0)) },
	};
	err_rec e;
	cal_prog *p = build("dummy = 0;", &e);
	cal_state *s = cal_state_new(p, &e);
	size_t i, checked = 0, errors = 0;

	(void)unused;
	assert_non_null(s);
	cal_state_set(s, cal_prog_external(p, "x", &e), 3);
	cal_state_set(s, cal_prog_external(p, "y", &e), 2);
	cal_state_set(s, cal_prog_external(p, "z", &e), 4);
	for (i = 0; i < N(precedence); i++) {
		char named[64];
		const char *variant[2];
		size_t k;
		int j;

		/* the same text with the operands as externals: no folding */
		for (k = 0; precedence[i].text[k] && k < sizeof named - 1; k++) {
			char ch = precedence[i].text[k];

			named[k] = ch == '3' ? 'x' : ch == '2' ? 'y' : ch == '4' ? 'z' : ch;
		}
		named[k] = '\0';
		variant[0] = precedence[i].text;
		variant[1] = named;
		for (j = 0; j < 2; j++) {
			double v = 0;
			int rc;

			err_clear(&e);
			rc = cal_eval_expr(p, s, variant[j], &v, &e);
			if (isnan(precedence[i].want)) {
				/* negative base, fractional exponent */
				if (rc != CAL_ERR_COMPUTE) {
					print_error("'%s' should be a compute error\n",
						variant[j]);
					fail();
				}
				errors++;
				continue;
			}
			if (rc != ERR_OK || !(fabs(v - precedence[i].want) <=
			    1e-13 * fmax(1.0, fabs(precedence[i].want)))) {
				print_error("'%s' = %.17g (%s), want %.17g\n", variant[j],
					v, e.msg, precedence[i].want);
				fail();
			}
			checked++;
		}
	}
	assert_int_equal(checked + errors, 2 * N(precedence));
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- if, select, laziness ------------------------------------------- */

static void
test_if_lazy(void **unused)
{
	static const char *defs =
		"loop(n) = loop(n + 1);\n"            /* never returns */
		"bad = sqrt(-1);\n"
		"myif(c, a, b) = if(c, a, b);\n"      /* lazy arguments */
		"fact(n) = myif(n - 0.5, n*fact(n - 1), 1);\n"
		"first(a, b) = a;\n";
	static const expr_case c[] = {
		{ "if(1, 2, 3)", 2 }, { "if(-1, 2, 3)", 3 }, { "if(0, 2, 3)", 3 },
		{ "if(1e-300, 2, 3)", 2 }, { "if(x - 2, 10, 20)", 10 },
		{ "if(1, 5, sqrt(-1))", 5 }, { "if(-1, log(0), 6)", 6 },
		{ "if(1, 7, loop(0))", 7 }, { "if(0, loop(0), 8)", 8 },
		{ "if(1, 9, bad)", 9 }, { "myif(1, 4, loop(0))", 4 },
		{ "myif(-1, sqrt(-4), 3)", 3 }, { "fact(5)", 120 },
		{ "first(1, loop(0))", 1 }, { "first(2, 1/0)", 2 },
		{ "and(1, 2)", 2 }, { "and(-1, loop(0))", -1 },
		{ "or(3, loop(0))", 3 }, { "or(-1, 4)", 4 },
	};
	err_rec e;
	cal_prog *p;
	cal_state *s;

	(void)unused;
	run_table(c, N(c), defs);
	/* the taken branch's error is reported */
	p = build(defs, &e);
	s = cal_state_new(p, &e);
	cal_state_set(s, cal_prog_external(p, "x", &e), 3);
	assert_int_equal(eval_status(p, s, "if(1, bad, 2)", &e), CAL_ERR_COMPUTE);
	assert_non_null(strstr(e.msg, "sqrt"));
	assert_int_equal(e.line, 2);
	assert_int_equal(eval_status(p, s, "if(1, loop(0), 2)", &e), ERR_LIMIT);
	cal_state_free(s);
	cal_prog_free(p);

	/* an argument used twice is evaluated once: h runs once per d call */
	p = build("h(a) = 2*a + Dx;\nd(b) = b*b + b;\nq(c) = d(h(c));\n", &e);
	s = cal_state_new(p, &e);
	{
		cal_stats before, after;
		int hq = cal_prog_function(p, "q", 1, &e);
		double arg = 1.5, v = 0;

		assert_true(hq >= 0);
		cal_state_set(s, cal_prog_external(p, "Dx", &e), 0.25);
		cal_state_stats(s, &before);
		assert_int_equal(cal_call(s, hq, &arg, 1, &v, &e), ERR_OK);
		cal_state_stats(s, &after);
		assert_close(v, 3.25 * 3.25 + 3.25, 0, 1e-15);
		/* q itself, d, and h at most once (h may be inlined: 0 calls) */
		assert_in_range(after.calls - before.calls, 1, 3);
		assert_close(eval_ok(p, s, "d(h(1)) - d(h(1))"), 0, 0, 0);
		cal_state_stats(s, &before);
		eval_ok(p, s, "d(h(2))");
		cal_state_stats(s, &after);
		assert_in_range(after.calls - before.calls, 1, 2);
	}
	cal_state_free(s);
	cal_prog_free(p);
}

static void
test_select(void **unused)
{
	static const expr_case c[] = {
		{ "select(1, 10, 20, 30)", 10 }, { "select(2, 10, 20, 30)", 20 },
		{ "select(3, 10, 20, 30)", 30 }, { "select(0, 10, 20, 30)", 3 },
		{ "select(2.4, 10, 20, 30)", 20 }, { "select(2.6, 10, 20, 30)", 30 },
		{ "select(1, 5)", 5 }, { "select(1, 5, sqrt(-1))", 5 },
		{ "select(y, 1/0, 6, 1/0)", 6 },
	};
	err_rec e;
	cal_prog *p;
	cal_state *s;

	(void)unused;
	run_table(c, N(c), "dummy = 0;");
	p = build("dummy = 0;", &e);
	s = cal_state_new(p, &e);
	assert_int_equal(eval_status(p, s, "select(4, 1, 2, 3)", &e), CAL_ERR_COMPUTE);
	assert_int_equal(eval_status(p, s, "select(-1, 1, 2, 3)", &e), CAL_ERR_COMPUTE);
	assert_int_equal(eval_status(p, s, "select(1)", &e), ERR_INPUT);
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- built-ins and library ------------------------------------------ */

static void
test_builtins(void **unused)
{
	static const expr_case c[] = {
		{ "sqrt(2)", 1.4142135623730951 }, { "sqrt(0)", 0 },
		{ "exp(1.5)", 4.4816890703380645 }, { "log(10)", 2.302585092994046 },
		{ "log10(2)", 0.3010299956639812 }, { "sin(0.7)", 0.644217687237691 },
		{ "cos(0.7)", 0.7648421872844885 }, { "tan(0.7)", 0.8422883804630794 },
		{ "asin(0.3)", 0.3046926540153975 }, { "acos(0.3)", 1.2661036727794992 },
		{ "acos(-1)", 3.141592653589793 }, { "atan(2)", 1.1071487177940904 },
		{ "atan2(1, -1)", 2.356194490192345 }, { "atan2(-2, 0)", -1.5707963267948966 },
		{ "floor(-1.5)", -2 }, { "floor(2.5)", 2 }, { "ceil(-1.5)", -1 },
		{ "ceil(2.1)", 3 }, { "erf(0.5)", 0.5204998778130465 },
		{ "erfc(0.5)", 0.4795001221869535 }, { "erf(0)", 0 },
		{ "min(3, 1, 2)", 1 }, { "max(3, 1, 2)", 3 }, { "min(4)", 4 },
		{ "max(-1, -2)", -1 },
	};
	/* the same built-ins against libm over a range of arguments */
	static const struct { const char *name; double (*f)(double); double lo, hi; } fn[] = {
		{ "sqrt", sqrt, 0, 10 }, { "exp", exp, -20, 20 }, { "log", log, 0.01, 100 },
		{ "log10", log10, 0.01, 100 }, { "sin", sin, -7, 7 }, { "cos", cos, -7, 7 },
		{ "tan", tan, -1.5, 1.5 }, { "asin", asin, -1, 1 }, { "acos", acos, -1, 1 },
		{ "atan", atan, -50, 50 }, { "floor", floor, -5, 5 }, { "ceil", ceil, -5, 5 },
		{ "erf", erf, -3, 3 }, { "erfc", erfc, -3, 3 },
	};
	err_rec e;
	cal_prog *p;
	cal_state *s;
	size_t i;
	int k;

	(void)unused;
	run_table(c, N(c), "dummy = 0;");
	p = build("dummy = 0;", &e);
	s = cal_state_new(p, &e);
	for (i = 0; i < N(fn); i++) {
		char text[64];
		int f;

		snprintf(text, sizeof text, "%s(x)", fn[i].name);
		for (k = 0; k <= 40; k++) {
			double a = fn[i].lo + (fn[i].hi - fn[i].lo) * k / 40.0, v = 0;

			cal_state_set(s, cal_prog_external(p, "x", &e), a);
			f = cal_eval_expr(p, s, text, &v, &e);
			assert_int_equal(f, ERR_OK);
			assert_close(v, fn[i].f(a), 0, 0);
		}
	}
	cal_state_set(s, cal_prog_external(p, "x", &e), 0.37);
	cal_state_set(s, cal_prog_external(p, "y", &e), -1.9);
	assert_close(eval_ok(p, s, "atan2(x, y)"), atan2(0.37, -1.9), 0, 0);
	assert_close(eval_ok(p, s, "x^y"), pow(0.37, -1.9), 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

static void
test_domain_errors(void **unused)
{
	static const char *bad[] = {
		"sqrt(-1)", "log(0)", "log(-2)", "log10(0)", "acos(2)", "asin(-1.5)",
		"1/0", "x/(y-2)", "(-8)^(1/3)", "0^-1", "exp(1000)", "10^400",
		"arg(1)", "arg(-1)", "select(5, 1, 2)",
		"noise3(1e300, 0, 0)", "noise3x(0, 3e9, 0)", "fnoise3(0, 0, -3e9)",
		"1e300*1e300", "rand(1e300)", "Exp(710)",
	};
	err_rec e;
	cal_prog *p = build("dummy = 0;", &e);
	cal_state *s = cal_state_new(p, &e);
	size_t i;

	(void)unused;
	cal_state_set(s, cal_prog_external(p, "x", &e), 3);
	cal_state_set(s, cal_prog_external(p, "y", &e), 2);
	for (i = 0; i < N(bad); i++) {
		int rc = eval_status(p, s, bad[i], &e);

		if (rc != CAL_ERR_COMPUTE) {
			print_error("'%s' gave status %d, want a compute error\n", bad[i], rc);
			fail();
		}
		assert_non_null(strstr(e.msg, "compute error"));
	}
	/* the state is usable again after an error */
	assert_close(eval_ok(p, s, "sqrt(x*x)"), 3, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

static void
test_library(void **unused)
{
	static const expr_case c[] = {
		{ "PI", NUM_PI }, { "DEGREE", NUM_PI / 180 }, { "FTINY", 1e-7 },
		{ "abs(-2.5)", 2.5 }, { "abs(3)", 3 }, { "sgn(-0.1)", -1 },
		{ "sgn(4)", 1 }, { "sgn(0)", 0 }, { "sq(-3)", 9 },
		{ "bound(0, -1, 1)", 0 }, { "bound(0, 0.5, 1)", 0.5 },
		{ "bound(0, 2, 1)", 1 }, { "clip(1.5)", 1 },
		{ "if(inside(0, 0.5, 1), 1, -1)", 1 }, { "inside(0, 2, 1)", -1 },
		{ "if(inside(0, -0.5, 1), 1, -1)", -1 },
		{ "not(1)", -1 }, { "not(-1)", 1 }, { "and(1, -1)", -1 },
		{ "or(-1, -2)", -2 },
		{ "frac(2.75)", 0.75 }, { "frac(-0.25)", 0.75 },
		{ "mod(7, 3)", 1 }, { "mod(-1, 3)", 2 }, { "mod(7.5, 2)", 1.5 },
		{ "linterp(0.25, 2, 6)", 3 },
		{ "Acos(1.5)", 0 }, { "Acos(-7)", NUM_PI }, { "Acos(0.5)", 1.0471975511965979 },
		{ "Asin(2)", NUM_PI / 2 }, { "Sqrt(-4)", 0 }, { "Sqrt(9)", 3 },
		{ "Atan2(0, 0)", 0 }, { "Atan2(1, 1)", NUM_PI / 4 },
		{ "Exp(-1e6)", 0 }, { "Exp(-100.5)", 0 }, { "Exp(-99.5)", 5.5308437014783e-44 },
		{ "Exp(2)", 7.38905609893065 }, { "Exp(709)", 8.218407461554972e307 },
		{ "atan2(0, 0)", 0 }, { "atan2(-0.0, -1)", -NUM_PI },
	};
	(void)unused;
	run_table(c, N(c), "dummy = 0;");
}

/*
 * The rest of Radiance's rayinit.cal: values by hand and closed forms.
 * The ray variables: D = (0, -0.6, -0.8), N = (1, 0, 0), P = (2, 3, 4),
 * NP = (0, 0, 1), RdotP = 0.8, real arguments ending in the up vector
 * (0, 1, 0).
 */
static void
test_rayinit_names(void **unused)
{
	static const expr_case c[] = {
		{ "xor(1, -1)", 1 }, { "xor(1, 1)", -1 }, { "xor(-1, 2)", 2 },
		{ "xor(-1, -3)", -3 },
		{ "tri(0, 1)", 0 }, { "tri(1, 1)", 1 }, { "tri(2.5, 1)", 0.5 },
		{ "tri(-0.25, 1)", 0.25 }, { "tri(7, 2)", 1 },
		{ "noop(-3)", -3 }, { "noneg(-2)", 0 }, { "noneg(2)", 2 },
		{ "red(-1, 2, 3)", 0 }, { "red(.4, 2, 3)", .4 }, { "green(.1, .2, .3)", .2 },
		{ "blue(.1, .2, .3)", .3 }, { "grey(1, 1, 1)", 1 }, { "grey(-1, 0, 0)", 0 },
		{ "grey(0, 1, 0)", .670114631 }, { "clip_r(1.5, 0, 0)", 1 },
		{ "clip_g(0, -1, 0)", 0 }, { "clip_b(0, 0, .3)", .3 },
		{ "clipgrey(2, 2, 2)", 1 }, { "clipgrey(.5, .5, .5)", .5 },
		{ "fade(1, 3, 0)", 1 }, { "fade(1, 3, 2)", 2.6 }, { "fade(1, 3, 20)", 3 },
		/* cubic curves: end values, end slopes, mid points */
		{ "hermite(2, 5, 0, 0, 0)", 2 }, { "hermite(2, 5, 0, 0, 1)", 5 },
		{ "hermite(0, 0, 1, 0, .5)", .125 }, { "hermite(0, 0, 0, 1, .5)", -.125 },
		{ "hermite(1, 2, 3, 4, .3)", 1.405 },
		{ "bezier(1, 2, 3, 4, 0)", 1 }, { "bezier(1, 2, 3, 4, 1)", 4 },
		{ "bezier(1, 7, 3, 4, .5)", (1 + 21 + 9 + 4) / 8.0 },
		{ "bspline(1, 2, 3, 5, 0)", (1 + 8 + 3) / 6.0 },
		{ "bspline(1, 2, 3, 5, 1)", (2 + 12 + 5) / 6.0 },
		{ "bspline(1, 1, 1, 1, .37)", 1 },
		{ "D(2)", -0.6 }, { "N(1)", 1 }, { "P(3)", 4 },
		{ "dot(D, P)", -0.6 * 3 - 0.8 * 4 }, { "dot(N, N)", 1 },
		{ "cross(1, D, P)", -0.6 * 4 + 0.8 * 3 }, { "cross(2, D, P)", -0.8 * 2 },
		{ "cross(3, D, P)", 0.6 * 2 },
		/* U, V: N = x, so U = Py and V = Pz */
		{ "U", 3 }, { "V", 4 },
		/* the frame of up (0, 1, 0) about NP = z: x = (0, 1, 0), y = (1, 0, 0) */
		{ "Ldx(.1, .2, .3)", .2 }, { "Ldy(.1, .2, .3)", .1 }, { "Ldz(.1, .2, .3)", .3 },
		{ "Idx", 0.6 }, { "Idy", 0 }, { "Idz", 0.8 },

	};
	static const double args[] = { 0.5, 0.5, 0.5, 0, 1, 0 };
	static const struct { const char *name; double v; } ray[] = {
		{ "Dx", 0 }, { "Dy", -0.6 }, { "Dz", -0.8 }, { "Nx", 1 }, { "Ny", 0 },
		{ "Nz", 0 }, { "Px", 2 }, { "Py", 3 }, { "Pz", 4 }, { "NxP", 0 },
		{ "NyP", 0 }, { "NzP", 1 }, { "RdotP", 0.8 },
	};
	err_rec e;
	cal_prog *p = build("dummy = 0;", &e);
	cal_state *s = cal_state_new(p, &e);
	size_t i;

	(void)unused;
	for (i = 0; i < N(ray); i++)
		cal_state_set(s, cal_prog_external(p, ray[i].name, &e), ray[i].v);
	cal_state_set_args(s, args, 6);
	check_table(p, s, c, N(c));
	/* noise3a/b/c and noise3d are the partials; turbulence sums octaves */
	assert_close(eval_ok(p, s, "noise3a(.3, .6, .9)"),
		eval_ok(p, s, "noise3x(.3, .6, .9)"), 0, 0);
	assert_close(eval_ok(p, s, "noise3b(.3, .6, .9)"),
		eval_ok(p, s, "noise3y(.3, .6, .9)"), 0, 0);
	assert_close(eval_ok(p, s, "noise3d(3, .3, .6, .9)"),
		eval_ok(p, s, "noise3z(.3, .6, .9)"), 0, 0);
	assert_close(eval_ok(p, s, "turbulence(.3, .6, .9, 1)"),
		fabs(eval_ok(p, s, "noise3(.3, .6, .9)")), 0, 0);
	assert_close(eval_ok(p, s, "turbulence(.3, .6, .9, .5)"),
		fabs(eval_ok(p, s, "noise3(.3, .6, .9)")) +
		fabs(0.5 * eval_ok(p, s, "noise3(.6, 1.2, 1.8)")), 1e-15, 0);
	assert_close(eval_ok(p, s, "turbulencey(.3, .6, .9, 1)"),
		(eval_ok(p, s, "noise3(.3, .6, .9)") > 0 ? 1 : -1) *
		eval_ok(p, s, "noise3y(.3, .6, .9)"), 0, 0);
	/* the normal quantile: odd about 1/2, within A&S's 4.5e-4 of the
	   true 1.959964 and 1.281552 */
	assert_close(eval_ok(p, s, "unif2norm(.975)"), 1.959964, 4.5e-4, 0);
	assert_close(eval_ok(p, s, "unif2norm(.1)"), -1.281552, 4.5e-4, 0);
	assert_close(eval_ok(p, s, "unif2norm(.025) + unif2norm(.975)"), 0, 1e-15, 0);
	assert_close(eval_ok(p, s, "unif2norm(.5)"), 0, 4.5e-4, 0);
	assert_close(eval_ok(p, s, "nrand(3)"), eval_ok(p, s, "unif2norm(rand(3))"),
		0, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

/*
 * rand and the noise family against Radiance 6.1a's own values: rand from
 * rcalc (9 digits), the noise functions from rtrace through a colorfunc
 * glow (single-precision colours, so to 1e-7 of their size).
 */
static void
test_radiance_values(void **unused)
{
	static const struct { const char *text; double want, tol; } c[] = {
		{ "rand(0.5)", 0.234347013, 1e-9 }, { "rand(-3.7)", 0.0311368565, 1e-9 },
		{ "noise3(1.3, 2.7, 1.7)", 3.932051181793213 - 4, 1e-6 },
		{ "noise3x(1.3, 2.7, 1.7)", 3.017972230911255 - 4, 1e-6 },
		{ "fnoise3(1.3, 2.7, 1.7)", 4.329500675201416 - 4, 1e-6 },
		{ "noise3(-7, 4, 1.7)", 3.7489240169525146 - 4, 1e-6 },
		{ "noise3(0.37, 5.21, -2.6)", 0.23126789927482605, 1e-7 },
		{ "noise3x(0.37, 5.21, -2.6)", -0.19091030955314636, 1e-7 },
		{ "noise3y(0.37, 5.21, -2.6)", 0.2804130017757416, 1e-7 },
		{ "noise3z(0.37, 5.21, -2.6)", 0.03998580202460289, 1e-7 },
		{ "fnoise3(0.37, 5.21, -2.6)", 0.12471119314432144, 1e-7 },
		{ "turbulence(0.37, 5.21, -2.6, 0.05)", 0.1950325220823288, 1e-7 },
		{ "noise3(-11.45, 0.83, 7.09)", 0.24841834604740143, 1e-7 },
		{ "noise3y(-11.45, 0.83, 7.09)", -0.7908637523651123, 1e-7 },
		{ "noise3z(-11.45, 0.83, 7.09)", 0.8684021830558777, 1e-7 },
		{ "fnoise3(-11.45, 0.83, 7.09)", 0.18534612655639648, 1e-7 },
		{ "noise3(123.4, -56.7, 0.5)", 0.2903452515602112, 1e-7 },
		{ "noise3x(123.4, -56.7, 0.5)", -0.7499322891235352, 1e-7 },
		{ "fnoise3(123.4, -56.7, 0.5)", 0.13067784905433655, 1e-7 },
		{ "turbulence(123.4, -56.7, 0.5, 0.05)", 0.4752712547779083, 1e-7 },
		{ "atan2(0, 0)", 0, 0 }, { "Exp(-200)", 0, 0 },
	};
	err_rec e;
	cal_prog *p = build("dummy = 0;", &e);
	cal_state *s = cal_state_new(p, &e);
	size_t i;

	(void)unused;
	for (i = 0; i < N(c); i++) {
		double v = eval_ok(p, s, c[i].text);

		if (!(fabs(v - c[i].want) <= c[i].tol)) {
			print_error("'%s' = %.17g, Radiance %.17g\n", c[i].text, v, c[i].want);
			fail();
		}
	}
	cal_state_free(s);
	cal_prog_free(p);
}

/* Function arguments, context marks, a last definition without ';'. */
static void
test_function_args(void **unused)
{
	static const expr_case c[] = {
		{ "dot(va, vb)", 12 }, { "cross(1, va, vb)", 27 },
		{ "cross(2, va, vb)", 6 }, { "cross(3, va, vb)", -13 },
		{ "twice(square, 3)", 18 }, { "apply_twice(square, 3)", 18 },
		{ "twice(poly`ctx, 1)", 12 }, { "last", 34 },
		{ "tab_at(0.5)", 10 }, { "tab_at(1)", 10 }, { "tab_at(2.5)", 30 },
		{ "tab_at(3.25)", 0.75 * 40 + 0.25 * 80 }, { "tab_at(4)", 80 },
		{ "tab_at(7)", 80 }, { "tab`t12(0)", 4 },
		{ "scaled", 6 }, { "scale`ctx", 2 }, { "`scale`ctx`", 2 },
		{ "halve(3)", 1.5 }, { "halve`(3)", 1.5 },
		{ "dot(vn, va)", 0.3 + 0.8 + 3 * 0.866 },
	};
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	cal_state *s;

	(void)unused;
	assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, DATA "funcargs.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	s = cal_state_new(p, &e);
	cal_state_set(s, cal_prog_external(p, "Nx", &e), 0.3);
	cal_state_set(s, cal_prog_external(p, "Ny", &e), 0.4);
	cal_state_set(s, cal_prog_external(p, "Nz", &e), 0.866);
	check_table(p, s, c, N(c));
	/* a function that takes functions cannot be called with numbers */
	assert_int_equal(cal_prog_function(p, "twice", 2, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "takes functions as arguments"));
	/* a number where a function is wanted: a located reference error */
	assert_int_equal(eval_status(p, s, "dot(1, va)", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "argument 1 of 'dot' must be the name of a function"));
	assert_int_equal(eval_status(p, s, "dot(va, Nx)", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "argument 2 of 'dot'"));
	assert_int_equal(eval_status(p, s, "twice(square + 1, 2)", &e), ERR_INPUT);
	assert_int_equal(cal_prog_variable(p, "wrong_use", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "function 'square' used without arguments"));
	/* too few arguments for the function given: at run time, located */
	assert_int_equal(eval_status(p, s, "short_call", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "function 'two_args' takes 2 arguments, 1 given"));
	assert_int_equal(e.line, 10);
	/* recursion through a function argument keeps its budgets */
	cal_state_free(s);
	cal_prog_free(p);
	p = build("inc(x) = x + 1;\nid(x) = x;\n"
		"rec(f, n) = if(n, f(rec(f, n - 1)), 0);\n"
		"fan(f, n) = if(n, f(fan(f, n - 1)) + f(fan(f, n - 1)), 1);\n"
		"k : dot(inc, inc);\n", &e);
	s = cal_state_new(p, &e);
	assert_close(eval_ok(p, s, "rec(inc, 300)"), 300, 0, 0);
	assert_close(eval_ok(p, s, "fan(id, 10)"), 1024, 0, 0);
	assert_int_equal(eval_status(p, s, "rec(inc, 5000)", &e), ERR_LIMIT);
	assert_int_equal(eval_status(p, s, "fan(id, 40)", &e), ERR_LIMIT);
	assert_non_null(strstr(e.msg, "evaluation budget exceeded"));
	assert_close(eval_ok(p, s, "k"), 2 * 2 + 3 * 3 + 4 * 4, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
	/* a constant through a function of ray variables is refused */
	p = cal_prog_new(NULL, &e);
	assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
	assert_int_equal(cal_prog_load_string(p, "k.cal", "k : dot(N, N);", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "ray parameter used in constant expression 'k'"));
	cal_prog_free(p);
	/* the last definition needs no ';', in a file or a string */
	p = build("a = 1;\nb = a + 1", &e);
	s = cal_state_new(p, &e);
	assert_close(eval_ok(p, s, "b"), 2, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

/*
 * Input channels read as the ray variables ($1 = Dx .. $12 = S); output
 * channels are rcalc's and refused.  Folding a known if() drops the branch
 * not taken with any error in it.
 */
static void
test_channels_and_folding(void **unused)
{
	err_rec e;
	cal_prog *p = build("a = $1 + 10*$4 + 100*$12;\nfar = $13;\n"
		"flag : 1;\nx = if(flag, 2, nowhere);\ny = if(-flag, nothing(1), 3);\n"
		"z = if(flag, select(-0.5, 7, 8), 0);\n", &e);
	cal_state *s = cal_state_new(p, &e);

	(void)unused;
	cal_state_set(s, cal_prog_external(p, "Dx", &e), 0.5);
	cal_state_set(s, cal_prog_external(p, "Nx", &e), 2);
	cal_state_set(s, cal_prog_external(p, "S", &e), 3);
	assert_close(eval_ok(p, s, "a"), 0.5 + 20 + 300, 0, 0);
	assert_int_equal(eval_status(p, s, "far", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "undefined variable '$13'"));
	assert_close(eval_ok(p, s, "x"), 2, 0, 0);
	assert_close(eval_ok(p, s, "y"), 3, 0, 0);
	/* the only reference error left is far's, not the dropped branches' */
	assert_int_equal(cal_prog_check(p, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "'$13'"));
	/* select(-0.5, ..) rounds to 0, the count, as in Radiance */
	assert_close(eval_ok(p, s, "z"), 2, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
	p = cal_prog_new(NULL, &e);
	assert_int_equal(cal_prog_load_string(p, "out.cal", "\n$1 = 2;\n", &e),
		ERR_INPUT);
	assert_int_equal(e.line, 2);
	assert_non_null(strstr(e.msg, "output channel"));
	assert_int_equal(cal_prog_load_string(p, "par.cal", "f($1) = 2;\n", &e),
		ERR_INPUT);
	cal_prog_free(p);
}

/* A redefinition warns as in Radiance, unless it repeats itself or
 * replaces the library's. */
static void
test_redefinition_warning(void **unused)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	const err_rec *w;

	(void)unused;
	assert_int_equal(cal_prog_load_string(p, "a.cal",
		"c : 2;\nv = 3;\nsq(x) = x*x*1;\nsame : 4;\n", &e), ERR_OK);
	assert_int_equal(cal_prog_load_string(p, "b.cal",
		"\nc : 5;\nv = 3;\nsame : 4;\nv = 4;\nPI : 3;\n", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_warning_count(p), 2);
	w = cal_prog_warning(p, 0);
	assert_string_equal(w->file, "b.cal");
	assert_int_equal(w->line, 2);
	assert_non_null(strstr(w->msg, "constant 'c' redefined (was defined at a.cal:1)"));
	w = cal_prog_warning(p, 1);
	assert_int_equal(w->line, 5);
	assert_non_null(strstr(w->msg, "'v' redefined (was defined at b.cal:3)"));
	assert_null(strstr(w->msg, "constant"));
	cal_prog_free(p);
}

static void
test_rand_noise(void **unused)
{
	err_rec e;
	cal_prog *p = build("dummy = 0;", &e);
	cal_state *s = cal_state_new(p, &e);
	int hx = cal_prog_external(p, "x", &e), hy = cal_prog_external(p, "y", &e);
	int hz = cal_prog_external(p, "z", &e), i, below = 0;
	double sum = 0, sum2 = 0, nmax = 0;

	(void)unused;
	for (i = 0; i < 20000; i++) {
		double r;

		cal_state_set(s, hx, i * 0.001);
		r = eval_ok(p, s, "rand(x)");
		assert_true(r >= 0 && r < 1);
		assert_close(eval_ok(p, s, "rand(x)"), r, 0, 0);   /* a function of x */
		sum += r;
		sum2 += r * r;
		below += r < 0.25;
	}
	/* uniform: mean 1/2, variance 1/12, P(r < 1/4) = 1/4 (5 sigma bounds) */
	assert_close(sum / 20000, 0.5, 5 * sqrt(1.0 / 12 / 20000), 0);
	assert_close(sum2 / 20000 - num_sq(sum / 20000), 1.0 / 12, 0.003, 0);
	assert_close(below / 20000.0, 0.25, 5 * sqrt(0.25 * 0.75 / 20000), 0);
	assert_close(eval_ok(p, s, "rand(0)"), eval_ok(p, s, "rand(-0)"), 0, 0);
	assert_true(eval_ok(p, s, "rand(1)") != eval_ok(p, s, "rand(2)"));
	/* noise3: zero on the lattice, bounded, continuous */
	assert_close(eval_ok(p, s, "noise3(3, -7, 12)"), 0, 0, 0);
	for (i = 0; i < 3000; i++) {
		double a = 0.37 * i - 400, b = 0.91 * i * 0.1, c = -0.013 * i, v, w;

		cal_state_set(s, hx, a);
		cal_state_set(s, hy, b);
		cal_state_set(s, hz, c);
		v = eval_ok(p, s, "noise3(x, y, z)");
		w = eval_ok(p, s, "noise3(x + 1e-7, y, z)");
		assert_true(fabs(v) <= 1.1);
		assert_close(v, w, 1e-5, 0);
		nmax = fmax(nmax, fabs(v));
	}
	assert_true(nmax > 0.2);   /* not identically zero */
	cal_state_free(s);
	cal_prog_free(p);
}

static void
test_args(void **unused)
{
	static const double a[] = { 0.6, 0.15, 0.1, 0.08, 0.12 };
	err_rec e;
	cal_prog *p = build("w = if(AC - 9.5, arg(10), arg(5));", &e);
	cal_state *s = cal_state_new(p, &e);
	int hw = cal_prog_variable(p, "w", &e);
	double v = 0;

	(void)unused;
	assert_true(hw >= 0);
	assert_int_equal(eval_status(p, s, "AC", &e), ERR_OK);
	assert_close(eval_ok(p, s, "arg(0)"), 0, 0, 0);
	cal_state_set_args(s, a, 5);
	assert_close(eval_ok(p, s, "AC"), 5, 0, 0);
	assert_close(eval_ok(p, s, "arg(0)"), 5, 0, 0);
	assert_close(eval_ok(p, s, "A1 + A4"), 0.6 + 0.08, 0, 0);
	assert_close(eval_ok(p, s, "arg(2.2)"), 0.15, 0, 0);
	assert_int_equal(cal_eval_var(s, hw, &v, &e), ERR_OK);
	assert_close(v, 0.12, 0, 0);
	assert_int_equal(eval_status(p, s, "arg(6)", &e), CAL_ERR_COMPUTE);
	assert_int_equal(eval_status(p, s, "A6", &e), CAL_ERR_COMPUTE);
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- recursion ------------------------------------------------------- */

static void
test_recursion(void **unused)
{
	static const char *defs =
		"fact(n) = if(n - 0.5, n*fact(n - 1), 1);\n"
		"fib(n) = if(n - 1.5, fib(n - 1) + fib(n - 2), n);\n"
		"down(n) = down(n - 1);\n"
		"tree(n) = tree(n - 1) + tree(n - 2);\n"   /* exponential if unchecked */
		"self = self + 1;\n"
		"ping = pong * 2;\n"
		"pong = ping + 1;\n"
		"deep(n) = if(n, 1 + deep(n - 1), 0);\n";
	static const double fact[] = { 1, 1, 2, 6, 24, 120, 720, 5040, 40320 };
	err_rec e;
	cal_prog *p = build(defs, &e);
	cal_state *s = cal_state_new(p, &e);
	int f = cal_prog_function(p, "fact", 1, &e), i;
	double v = 0;

	(void)unused;
	assert_true(f >= 0);
	for (i = 0; i < (int)N(fact); i++) {
		double n = i;

		assert_int_equal(cal_call(s, f, &n, 1, &v, &e), ERR_OK);
		assert_close(v, fact[i], 0, 0);
	}
	assert_close(eval_ok(p, s, "fact(20)"), 2432902008176640000.0, 0, 1e-15);
	assert_close(eval_ok(p, s, "fib(15)"), 610, 0, 0);
	assert_close(eval_ok(p, s, "deep(500)"), 500, 0, 0);
	assert_int_equal(eval_status(p, s, "down(0)", &e), ERR_LIMIT);
	assert_non_null(strstr(e.msg, "recursion too deep in 'down'"));
	assert_int_equal(e.line, 3);
	assert_int_equal(eval_status(p, s, "tree(0)", &e), ERR_LIMIT);
	assert_int_equal(eval_status(p, s, "deep(5000)", &e), ERR_LIMIT);
	assert_int_equal(eval_status(p, s, "self", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "depends on itself"));
	assert_int_equal(eval_status(p, s, "ping", &e), ERR_INPUT);
	/* still usable */
	assert_close(eval_ok(p, s, "fact(3)"), 6, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

/* The evaluation budget stops deep recursion before the C stack runs out. */
static void *
deep_job(void *arg)
{
	int *status = arg;
	err_rec e;
	char *body = malloc(400), *text;
	cal_prog *p;
	cal_state *s;
	double v = 0;
	int i;

	/* each call nests 60 levels deep: the frame budget ends it, not depth */
	strcpy(body, "f(n) = if(n, ");
	for (i = 0; i < 60; i++)
		strcat(body, "(0+");
	text = malloc(strlen(body) + 200);
	sprintf(text, "%sf(n - 1)", body);
	for (i = 0; i < 60; i++)
		strcat(text, ")");
	strcat(text, ", 0);\n");
	p = cal_prog_new(NULL, &e);
	*status = -10;
	if (cal_prog_load_string(p, "deep.cal", text, &e) == ERR_OK &&
	    cal_prog_link(p, &e) == ERR_OK && (s = cal_state_new(p, &e)) != NULL) {
		*status = cal_eval_expr(p, s, "f(100)", &v, &e);   /* fits */
		if (*status == ERR_OK && v == 0)
			*status = cal_eval_expr(p, s, "f(900)", &v, &e);
		if (*status == ERR_LIMIT && strstr(e.msg, "nested too deeply") == NULL)
			*status = -11;
		cal_state_free(s);
	}
	cal_prog_free(p);
	free(body);
	free(text);
	return NULL;
}

static void
test_stack_budget(void **unused)
{
	pthread_attr_t attr;
	pthread_t t;
	int status = 0;

	(void)unused;
	assert_int_equal(pthread_attr_init(&attr), 0);
	assert_int_equal(pthread_attr_setstacksize(&attr, 4u << 20), 0);
	assert_int_equal(pthread_create(&t, &attr, deep_job, &status), 0);
	assert_int_equal(pthread_join(t, NULL), 0);
	pthread_attr_destroy(&attr);
	assert_int_equal(status, ERR_LIMIT);
}

/*
 * The work budget: each entered body counts its nodes.  f's body
 * if(n, f(n-1) + f(n-1), 1) has 12 nodes (if, n, +, twice f(n-1) of 4,
 * 1); f(k) makes 2^(k+1) - 1 calls and "f(k)" itself has 2 nodes, so it
 * needs exactly 2 + 12 (2^(k+1) - 1) visits.
 */
static void
test_work_budget(void **unused)
{
	const char *defs = "\n\nf(n) = if(n, f(n - 1) + f(n - 1), 1);\n";
	long need = 2 + 12 * ((1L << 11) - 1);
	cal_limits lim;
	struct timespec t0, t1;
	err_rec e;
	cal_prog *p = build(defs, &e);
	cal_state *s = cal_state_new(p, &e);
	double secs, v;
	int k;

	(void)unused;
	clock_gettime(CLOCK_MONOTONIC, &t0);
	assert_int_equal(eval_status(p, s, "f(40)", &e), ERR_LIMIT);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec -
		t0.tv_nsec);
	assert_true(secs < 2.0);
	assert_non_null(strstr(e.msg, "evaluation budget exceeded in 'f'"));
	assert_string_equal(e.file, "test.cal");
	assert_int_equal(e.line, 3);     /* the definition, not the call */
	assert_close(eval_ok(p, s, "f(10)"), 1024, 0, 0);
	cal_state_free(s);
	cal_prog_free(p);

	/* the closed form, at the budget and one below */
	for (k = 0; k < 2; k++) {
		cal_prog *q;
		cal_state *t;

		cal_limits_default(&lim);
		lim.max_eval_work = need - k;
		q = cal_prog_new(&lim, &e);
		assert_non_null(q);
		assert_int_equal(cal_prog_load_string(q, "w.cal", defs, &e), ERR_OK);
		assert_int_equal(cal_prog_link(q, &e), ERR_OK);
		t = cal_state_new(q, &e);
		v = 0;
		assert_int_equal(cal_eval_expr(q, t, "f(10)", &v, &e),
			k == 0 ? ERR_OK : ERR_LIMIT);
		if (k == 0)
			assert_close(v, 1024, 0, 0);
		/* the budget is per evaluation: the next one starts afresh */
		assert_int_equal(cal_eval_expr(q, t, "f(9)", &v, &e), ERR_OK);
		assert_close(v, 512, 0, 0);
		cal_state_free(t);
		cal_prog_free(q);
	}
}

/*
 * cal_stack_bytes is enough: programs of several shapes evaluated at the
 * deepest n the frame budget allows, in a thread whose stack is exactly
 * cal_stack_bytes (an overflow would hit the guard page and crash the
 * test).  The call depth limit is lifted so the frame budget decides.
 */
typedef struct stack_case {
	const char *defs;
	const char *fn;
	long deepest;          /* found by the job: the last n that worked */
	int status;
} stack_case;

static void *
stack_job(void *arg)
{
	stack_case *c = arg;
	cal_limits lim;
	err_rec e;
	cal_prog *p;
	cal_state *s;
	int fn, rc = ERR_OK;
	long n;

	cal_limits_default(&lim);
	lim.max_call_depth = 100000;
	c->status = -10;
	p = cal_prog_new(&lim, &e);
	if (p == NULL || cal_prog_load_string(p, "stack.cal", c->defs, &e) < 0 ||
	    cal_prog_link(p, &e) < 0 || (s = cal_state_new(p, &e)) == NULL) {
		cal_prog_free(p);
		return NULL;
	}
	fn = cal_prog_function(p, c->fn, 1, &e);
	/* grow n until the frame budget refuses it */
	for (n = 1; fn >= 0 && n < 100000; n += 1 + n / 64) {
		double x = (double)n, v;

		rc = cal_call(s, fn, &x, 1, &v, &e);
		if (rc != ERR_OK)
			break;
		c->deepest = n;
	}
	/* then every n up to the refused one, so the deepest legal one ran */
	for (n = c->deepest + 1; rc == ERR_LIMIT && n < 100000; n++) {
		double x = (double)n, v;

		if ((rc = cal_call(s, fn, &x, 1, &v, &e)) != ERR_OK)
			break;
		c->deepest = n;
		rc = ERR_LIMIT;
	}
	c->status = rc == ERR_LIMIT && strstr(e.msg, "nested too deeply") ?
		ERR_LIMIT : -11;
	cal_state_free(s);
	cal_prog_free(p);
	return NULL;
}

static void
test_stack_bound(void **unused)
{
	static char nest[800], builtin[800];
	stack_case cases[] = {
		{ nest, "f", 0, 0 },
		{ builtin, "g", 0, 0 },
		{ "h(n) = if(n, 1 + h(n - 1), 0);", "h", 0, 0 },
		/* a lazy argument forced through every level at the bottom */
		{ "l(n) = m(n, n);\nm(n, a) = if(n, m(n - 1, a), a);", "l", 0, 0 },
		{ "k(n) = if(n, sqrt(1 + k(n - 1)), 1);", "k", 0, 0 },
		/* through a function argument at every level */
		{ "pf(n) = pr(n, pinc);\npinc(x) = x + 1;\n"
		  "pr(n, f) = if(n, f(pr(n - 1, f)), 0);", "pf", 0, 0 },
	};
	size_t bytes = cal_stack_bytes(NULL);
	int i;

	(void)unused;
	strcpy(nest, "f(n) = if(n, ");
	strcpy(builtin, "g(n) = if(n, ");
	for (i = 0; i < 60; i++) {
		strcat(nest, "(1+");
		strcat(builtin, "max(1, ");
	}
	strcat(nest, "f(n - 1)");
	strcat(builtin, "g(n - 1)");
	for (i = 0; i < 60; i++) {
		strcat(nest, ")");
		strcat(builtin, ")");
	}
	strcat(nest, ", 0);");
	strcat(builtin, ", 0);");
	for (i = 0; i < (int)N(cases); i++) {
		pthread_attr_t attr;
		pthread_t t;

		assert_int_equal(pthread_attr_init(&attr), 0);
		assert_int_equal(pthread_attr_setstacksize(&attr, bytes), 0);
		assert_int_equal(pthread_create(&t, &attr, stack_job, &cases[i]), 0);
		assert_int_equal(pthread_join(t, NULL), 0);
		pthread_attr_destroy(&attr);
		assert_int_equal(cases[i].status, ERR_LIMIT);
		/* the frame budget, not something else, ended it */
		assert_true(cases[i].deepest > 100);
	}
}

/* ---- caching --------------------------------------------------------- */

static void
test_caching(void **unused)
{
	err_rec e;
	cal_prog *p = build("k : 2*PI;\n"
		"pure = 3*k;\n"
		"v = Dx*10;\n"
		"w = v + v + 1;\n"
		"g(a) = a*v;\n", &e);
	cal_state *s = cal_state_new(p, &e);
	int hv = cal_prog_variable(p, "v", &e), hk = cal_prog_variable(p, "k", &e);
	int hpure = cal_prog_variable(p, "pure", &e), hdx = cal_prog_external(p, "Dx", &e);
	int hg = cal_prog_function(p, "g", 1, &e);
	cal_stats st0, st1;
	double v = 0, a = 2;

	(void)unused;
	assert_true(hv >= 0 && hk >= 0 && hpure >= 0 && hdx >= 0 && hg >= 0);
	assert_int_equal(cal_prog_lookup(p, "k", NULL), CAL_CONSTANT);
	assert_int_equal(cal_prog_lookup(p, "v", NULL), CAL_VARIABLE);
	cal_state_set(s, hdx, 0.5);
	cal_state_stats(s, &st0);
	/* constants and ray-independent variables are folded: no evaluation */
	assert_int_equal(cal_eval_var(s, hk, &v, &e), ERR_OK);
	assert_close(v, 2 * NUM_PI, 0, 0);
	assert_int_equal(cal_eval_var(s, hpure, &v, &e), ERR_OK);
	assert_close(v, 6 * NUM_PI, 0, 0);
	cal_state_stats(s, &st1);
	assert_int_equal(st1.var_evals, st0.var_evals);
	/* w uses v twice, g uses it per call: v is computed once per ray */
	assert_close(eval_ok(p, s, "w"), 11, 0, 0);
	assert_int_equal(cal_call(s, hg, &a, 1, &v, &e), ERR_OK);
	assert_close(v, 10, 0, 0);
	assert_int_equal(cal_call(s, hg, &a, 1, &v, &e), ERR_OK);
	cal_state_stats(s, &st1);
	assert_int_equal(st1.var_evals - st0.var_evals, 2);   /* v and w */
	/* a new ray recomputes */
	cal_state_new_ray(s);
	assert_int_equal(cal_eval_var(s, hv, &v, &e), ERR_OK);
	assert_int_equal(cal_eval_var(s, hv, &v, &e), ERR_OK);
	cal_state_stats(s, &st0);
	assert_int_equal(st0.var_evals - st1.var_evals, 1);
	/* so does a new external value, and the value follows it */
	cal_state_set(s, hdx, -1);
	assert_int_equal(cal_eval_var(s, hv, &v, &e), ERR_OK);
	assert_close(v, -10, 0, 0);
	cal_state_stats(s, &st1);
	assert_int_equal(st1.var_evals - st0.var_evals, 1);
	cal_state_free(s);
	cal_prog_free(p);
}

static void
test_constant_ray_param(void **unused)
{
	static const char *bad[] = {
		"a = 1;\nk : Dx*2;\n", "k : 1 + v;\nv = Nz;\n", "k : arg(1);\n",
		"f(a) : a*Px;\n", "k : AC;\n",
	};
	static const int line[] = { 2, 1, 1, 1, 1 };
	size_t i;

	(void)unused;
	for (i = 0; i < N(bad); i++) {
		err_rec e;
		cal_prog *p = cal_prog_new(NULL, &e);

		assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
		assert_int_equal(cal_prog_load_string(p, "c.cal", bad[i], &e), ERR_OK);
		assert_int_equal(cal_prog_link(p, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "ray parameter used in constant expression"));
		assert_string_equal(e.file, "c.cal");
		assert_int_equal(e.line, line[i]);
		cal_prog_free(p);
	}
}

/* ---- warnings and errors -------------------------------------------- */

static void
test_extra_argument_warning(void **unused)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	cal_state *s;
	const err_rec *w;
	int h;
	double v = 0;

	(void)unused;
	assert_int_equal(cal_prog_load_file(p, DATA "warn.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_warning_count(p), 1);
	w = cal_prog_warning(p, 0);
	assert_string_equal(w->file, DATA "warn.cal");
	assert_int_equal(w->line, 5);
	assert_non_null(strstr(w->msg, "'twice' takes 1 argument, called with 2"));
	s = cal_state_new(p, &e);
	h = cal_prog_variable(p, "extra", &e);
	assert_int_equal(cal_eval_var(s, h, &v, &e), ERR_OK);
	assert_close(v, 6, 0, 0);
	/* asking for a handle with extra arguments warns too */
	assert_true(cal_prog_function(p, "twice", 3, &e) >= 0);
	assert_int_equal(cal_prog_warning_count(p), 2);
	assert_null(cal_prog_warning(p, 2));
	cal_state_free(s);
	cal_prog_free(p);
}

typedef struct {
	const char *text;
	int code;
	int line;
	const char *msg;
} bad_case;

static const bad_case malformed[] = {
	{ "x = (1 + 2;\n", ERR_INPUT, 1, "expected ')' to match '(' on line 1" },
	{ "x = 1 + 2);\n", ERR_INPUT, 1, "expected ';' after the definition of 'x'" },
	{ "x = );\n", ERR_INPUT, 1, "unbalanced parentheses" },
	{ "x = 1\ny = 2;\n", ERR_INPUT, 2, "expected ';' after the definition of 'x', found 'y'" },
	{ "x = 1 +", ERR_INPUT, 1, "found end of input" },
	{ "\n\nf(a, b = a;\n", ERR_INPUT, 3, "expected ',' or ')' after a parameter" },
	{ "f(a, 1) = a;\n", ERR_INPUT, 1, "expected a parameter name" },
	{ "f(a, a) = a;\n", ERR_INPUT, 1, "parameter 'a' appears twice" },
	{ "x = max(1, 2;\n", ERR_INPUT, 1, "expected ')' after function arguments" },
	{ "x = max(1,);\n", ERR_INPUT, 1, "expected an expression" },
	{ "x = 1e;\n", ERR_INPUT, 1, "bad number '1e'" },
	{ "x = 1e+;\n", ERR_INPUT, 1, "bad number '1e+'" },
	{ "x = 2x;\n", ERR_INPUT, 1, "bad number '2x'" },
	{ "x = 1.5.2;\n", ERR_INPUT, 1, "bad number '1.5.2'" },
	{ "x = 1e999;\n", ERR_INPUT, 1, "number out of range" },
	{ "x = 1;\n{ open\n { nested }\n", ERR_INPUT, 2, "unterminated comment" },
	{ "x = 1; }\n", ERR_INPUT, 1, "'}' without a '{'" },
	{ "x = 1 $ 2;\n", ERR_INPUT, 1, "unexpected character '$'" },
	{ "x = 1;\n\n\ty = 2 < 3;\n", ERR_INPUT, 3, "unexpected character '<'" },
	{ "x = 1\001;\n", ERR_INPUT, 1, "unexpected byte '\\x01'" },
	{ "x = (1)\002;\n", ERR_INPUT, 1, "unexpected byte '\\x02'" },
	{ "x = max(1)\003;\n", ERR_INPUT, 1, "unexpected byte '\\x03'" },
	{ "x = \xc3\xa9;\n", ERR_INPUT, 1, "unexpected byte '\\xc3'" },
	{ "x == 1;\n", ERR_INPUT, 1, "expected an expression, found '='" },
	{ "= 1;\n", ERR_INPUT, 1, "expected a definition, found '='" },
	{ "3 = 1;\n", ERR_INPUT, 1, "expected a definition, found a number" },
	{ "x 1;\n", ERR_INPUT, 1, "expected '=' or ':' after 'x'" },
	{ "f(a`b) = 1;\n", ERR_INPUT, 1, "expected a parameter name" },
	{ "f(`) = 1;\n", ERR_INPUT, 1, "bad name '`'" },
	{ "x = 1`2;\n", ERR_INPUT, 1, "bad number" },
	{ "x = ``;\n", ERR_INPUT, 1, "bad name '``'" },
	{ "x = 1 +;\n", ERR_INPUT, 1, "expected an expression, found ';'" },
	{ "x = 2^;\n", ERR_INPUT, 1, "expected an expression" },
	{ "x = -;\n", ERR_INPUT, 1, "expected an expression" },
	{ "x = f();\n", ERR_INPUT, 1, "expected an expression before ')'" },
};

static void
test_malformed(void **unused)
{
	size_t i;

	(void)unused;
	for (i = 0; i < N(malformed); i++) {
		err_rec e;
		cal_prog *p = cal_prog_new(NULL, &e);
		int rc;

		err_clear(&e);
		rc = cal_prog_load_string(p, "bad.cal", malformed[i].text, &e);
		if (rc != malformed[i].code || e.line != malformed[i].line ||
		    strcmp(e.file, "bad.cal") != 0 ||
		    strstr(e.msg, malformed[i].msg) == NULL) {
			print_error("case %zu: status %d, %s:%ld: %s\n  want %d, line %d, '%s'\n",
				i, rc, e.file, e.line, e.msg, malformed[i].code,
				malformed[i].line, malformed[i].msg);
			fail();
		}
		/* nothing of a failed input is kept */
		assert_int_equal(cal_prog_lookup(p, "x", NULL), CAL_UNDEFINED);
		cal_prog_free(p);
	}
}

/* Reference errors are reported lazily, by handles and cal_prog_check. */
static void
test_reference_errors(void **unused)
{
	static const struct { const char *text; const char *name; int line; const char *msg; } c[] = {
		{ "x = foo(1);\n", "x", 1, "undefined function 'foo'" },
		{ "x = 1;\ny = 2 + nothing;\n", "y", 2, "undefined variable 'nothing'" },
		{ "v = 1;\nx = v(2);\n", "x", 2, "'v' is a variable, not a function" },
		{ "f(a) = a;\nx = f;\n", "x", 2, "function 'f' used without arguments" },
		{ "f(a, b) = a;\n\nx = f(1);\n", "x", 3, "function 'f' takes 2 arguments, 1 given" },
		{ "x = sqrt(1, 2);\n", "x", 1, "function 'sqrt' takes 1 argument, 2 given" },
		{ "x = if(1, 2);\n", "x", 1, "function 'if' takes 3 arguments, 2 given" },
		{ "x = Dx(1);\n", "x", 1, "'Dx' is a ray parameter, not a function" },
		{ "x = sin;\n", "x", 1, "function 'sin' used without arguments" },
		{ "y = zork;\nx = y*2;\n", "x", 1, "undefined variable 'zork'" },
		{ "g(a) = h(a);\nx = g(1);\n", "x", 1, "undefined function 'h'" },
	};
	size_t i;

	(void)unused;
	for (i = 0; i < N(c); i++) {
		err_rec e;
		cal_prog *p = cal_prog_new(NULL, &e);
		cal_state *s;
		double v;

		assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
		assert_int_equal(cal_prog_load_string(p, "ref.cal", c[i].text, &e), ERR_OK);
		assert_int_equal(cal_prog_link(p, &e), ERR_OK);   /* lazy */
		err_clear(&e);
		assert_int_equal(cal_prog_check(p, &e), ERR_INPUT);
		if (e.line != c[i].line || strstr(e.msg, c[i].msg) == NULL) {
			print_error("case %zu: %s:%ld: %s\n", i, e.file, e.line, e.msg);
			fail();
		}
		err_clear(&e);
		assert_int_equal(cal_prog_variable(p, c[i].name, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, c[i].msg));
		assert_string_equal(e.file, "ref.cal");
		s = cal_state_new(p, &e);
		assert_int_equal(eval_status(p, s, c[i].name, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, c[i].msg));
		assert_int_equal(eval_status(p, s, "1 + 1", &e), ERR_OK);
		assert_int_equal(cal_eval_expr(p, s, "2*3", &v, &e), ERR_OK);
		assert_close(v, 6, 0, 0);
		cal_state_free(s);
		cal_prog_free(p);
	}
}

/* ---- limits and hostile input --------------------------------------- */

static char *
repeat(const char *head, const char *unit, size_t n, const char *tail)
{
	size_t hl = strlen(head), ul = strlen(unit), tl = strlen(tail), i;
	char *s = malloc(hl + ul * n + tl + 1);

	assert_non_null(s);
	memcpy(s, head, hl);
	for (i = 0; i < n; i++)
		memcpy(s + hl + i * ul, unit, ul);
	memcpy(s + hl + n * ul, tail, tl + 1);
	return s;
}

static void
expect_load(const char *text, int code, const char *msg)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	int rc;

	err_clear(&e);
	rc = cal_prog_load_string(p, "big.cal", text, &e);
	if (rc != code || (msg != NULL && strstr(e.msg, msg) == NULL)) {
		print_error("status %d '%s', want %d '%s'\n", rc, e.msg, code,
			msg ? msg : "");
		fail();
	}
	if (rc == ERR_OK)
		assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	cal_prog_free(p);
}

static void
test_limits(void **unused)
{
	size_t big = 10u << 20;   /* a 10 MB line */
	char *s;

	(void)unused;
	s = repeat("x = ", "(", 100000, "1");
	expect_load(s, ERR_LIMIT, "nested too deeply");
	free(s);
	s = repeat("x = 1", "+1", big / 2, ";");
	expect_load(s, ERR_LIMIT, "nested too deeply");
	free(s);
	s = repeat("x = 2", "^2", 5000, ";");
	expect_load(s, ERR_LIMIT, "nested too deeply");
	free(s);
	s = repeat("x = ", "-", 5000, "1;");
	expect_load(s, ERR_LIMIT, "nested too deeply");
	free(s);
	s = repeat("x = ", "sin(", 5000, "1");
	expect_load(s, ERR_LIMIT, "nested too deeply");
	free(s);
	s = repeat("x = a", "b", big, " + 1;");
	expect_load(s, ERR_LIMIT, "name longer than 255 characters");
	free(s);
	s = repeat("x = 1", "0", big, ";");
	expect_load(s, ERR_INPUT, "number longer than");
	free(s);
	s = repeat("x = 1; {", " comment", big / 8, " } y = x + 1;");
	expect_load(s, ERR_OK, NULL);
	free(s);
	s = repeat("x = select(2", ", 1", 100000, ");");   /* wide is fine */
	expect_load(s, ERR_OK, NULL);
	free(s);
	s = repeat("x = ", "(", 900, "1");
	free(s);
	/* nesting just under the limit still works */
	{
		char *t = repeat("x = ", "(", 900, "1");
		char *u = repeat(t, ")", 900, ";");
		err_rec e;
		cal_prog *p = cal_prog_new(NULL, &e);
		cal_state *st;

		assert_int_equal(cal_prog_load_string(p, "deep.cal", u, &e), ERR_OK);
		assert_int_equal(cal_prog_link(p, &e), ERR_OK);
		st = cal_state_new(p, &e);
		assert_close(eval_ok(p, st, "x"), 1, 0, 0);
		cal_state_free(st);
		cal_prog_free(p);
		free(t);
		free(u);
	}
	expect_load("", ERR_OK, NULL);
	expect_load("{ only a comment }\n\n", ERR_OK, NULL);
	expect_load(";;;", ERR_OK, NULL);
}

static void
test_binary_garbage(void **unused)
{
	unsigned long seed = 12345;
	char buf[4096];
	size_t i;
	int trial;
	FILE *fp;
	err_rec e;
	cal_prog *p;

	(void)unused;
	for (trial = 0; trial < 50; trial++) {
		for (i = 0; i < sizeof buf; i++) {
			seed = seed * 6364136223846793005UL + 1442695040888963407UL;
			buf[i] = (char)(seed >> 56);
		}
		p = cal_prog_new(NULL, &e);
		err_clear(&e);
		assert_true(cal_prog_load_mem(p, "junk", buf, sizeof buf, &e) < 0);
		assert_true(e.msg[0] != '\0');
		assert_true(e.line >= 1);
		cal_prog_free(p);
	}
	/* NUL bytes through a file */
	fp = fopen("build/test_cal_junk.cal", "wb");
	assert_non_null(fp);
	assert_int_equal(fwrite("x = 1;\n\0\0\0\xff\xfe", 1, 12, fp), 12);
	assert_int_equal(fclose(fp), 0);
	p = cal_prog_new(NULL, &e);
	assert_int_equal(cal_prog_load_file(p, "build/test_cal_junk.cal", &e), ERR_INPUT);
	assert_int_equal(e.line, 2);
	assert_non_null(strstr(e.msg, "unexpected byte '\\x00'"));
	cal_prog_free(p);
	remove("build/test_cal_junk.cal");
}

/* ---- programs, files, handles ---------------------------------------- */

static void
test_program_api(void **unused)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	cal_state *s;
	int hb, ht, np = -1;
	double v = 0;

	(void)unused;
	/* missing file */
	assert_int_equal(cal_prog_load_file(p, DATA "no-such.cal", &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "cannot open"));
	/* search path: first folder lacks it, second has it */
	assert_int_equal(cal_prog_set_path(p, "tests/data:" DATA, &e), ERR_OK);
	assert_int_equal(cal_prog_load_string(p, "a", "base = 1; keep = 5;", &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, "other.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, "none.cal", &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "cannot find 'none.cal'"));
	/* a later definition replaces an earlier one, also across kinds */
	assert_int_equal(cal_prog_load_string(p, "b", "keep(q) = q + 1;", &e), ERR_OK);
	ht = cal_prog_external(p, "t", &e);
	assert_true(ht >= 0);
	assert_int_equal(cal_prog_external(p, "t", &e), ht);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_INPUT);
	assert_int_equal(cal_prog_load_string(p, "c", "z = 1;", &e), ERR_INPUT);
	assert_int_equal(cal_prog_external(p, "t", &e), ht);
	assert_true(cal_prog_external(p, "u", &e) < 0);
	assert_int_equal(cal_prog_lookup(p, "keep", &np), CAL_FUNCTION);
	assert_int_equal(np, 1);
	assert_int_equal(cal_prog_lookup(p, "t", NULL), CAL_EXTERNAL);
	assert_int_equal(cal_prog_lookup(p, "sqrt", NULL), CAL_BUILTIN);
	assert_int_equal(cal_prog_lookup(p, "PI", NULL), CAL_CONSTANT);
	assert_int_equal(cal_prog_lookup(p, "nope", NULL), CAL_UNDEFINED);
	assert_int_equal(cal_prog_function(p, "keep", 0, &e), ERR_INPUT);
	assert_int_equal(cal_prog_function(p, "base", 1, &e), ERR_INPUT);
	assert_int_equal(cal_prog_function(p, "nope", 1, &e), ERR_INPUT);
	assert_int_equal(cal_prog_variable(p, "keep", &e), ERR_INPUT);
	s = cal_state_new(p, &e);
	assert_close(eval_ok(p, s, "offset"), 8, 0, 0);       /* base = 7 won */
	assert_close(eval_ok(p, s, "keep(1)"), 2, 0, 0);
	hb = cal_prog_function(p, "keep", 1, &e);
	v = 4;
	assert_int_equal(cal_call(s, hb, &v, 1, &v, &e), ERR_OK);
	assert_close(v, 5, 0, 0);
	assert_int_equal(cal_call(s, hb, &v, 0, &v, &e), ERR_INPUT);
	assert_int_equal(cal_call(s, -1, &v, 1, &v, &e), ERR_INPUT);
	assert_int_equal(cal_eval_var(s, hb, &v, &e), ERR_INPUT);
	/* a user definition replaces a built-in */
	cal_state_free(s);
	cal_prog_free(p);
	p = build("max(a, b) = 42;\nPI : 3;\n", &e);
	s = cal_state_new(p, &e);
	assert_close(eval_ok(p, s, "max(1, 2) + PI"), 45, 0, 0);
	assert_int_equal(eval_status(p, s, "1 +", &e), ERR_INPUT);
	assert_int_equal(eval_status(p, s, "1; 2", &e), ERR_INPUT);
	assert_int_equal(eval_status(p, s, "newname + 1", &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "undefined variable 'newname'"));
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- the BRDF files --------------------------------------------------- */

typedef struct ray {
	double d[3], n[3];
} ray;

static void
unit(double *v)
{
	double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);

	v[0] /= l;
	v[1] /= l;
	v[2] /= l;
}

/* Rays hitting a tilted surface from a spread of directions. */
static int
make_rays(ray *r, int max)
{
	int n = 0, i, j;

	for (i = 0; i < 6 && n < max; i++)
		for (j = 0; j < 8 && n < max; j++) {
			double th = (5 + 14 * i) * NUM_DEGREE, ph = j * 45 * NUM_DEGREE;
			double nrm[3] = { 0.2, -0.3, 0.93 }, v[3];

			unit(nrm);
			/* view vector about the normal, then D = -V */
			v[0] = sin(th) * cos(ph) + nrm[0];
			v[1] = sin(th) * sin(ph) + nrm[1];
			v[2] = cos(th) * 0.1 + nrm[2];
			unit(v);
			r[n].d[0] = -v[0];
			r[n].d[1] = -v[1];
			r[n].d[2] = -v[2];
			memcpy(r[n].n, nrm, sizeof nrm);
			n++;
		}
	return n;
}

static void
light_dir(int k, double *l)
{
	double th = (k % 9) * 10.5 * NUM_DEGREE, ph = (k / 9) * 37 * NUM_DEGREE;

	l[0] = sin(th) * cos(ph) + 0.2;
	l[1] = sin(th) * sin(ph) - 0.3;
	l[2] = cos(th) * 0.93 - (k % 4) * 0.2;
	unit(l);
}

static void
set_ray(cal_prog *p, cal_state *s, const ray *r)
{
	static const char *nm[] = { "Dx", "Dy", "Dz", "NxP", "NyP", "NzP", "Nx", "Ny", "Nz" };
	double val[9];
	err_rec e;
	int i;

	memcpy(val, r->d, sizeof r->d);
	memcpy(val + 3, r->n, sizeof r->n);
	memcpy(val + 6, r->n, sizeof r->n);
	for (i = 0; i < 9; i++)
		cal_state_set(s, cal_prog_external(p, nm[i], &e), val[i]);
	cal_state_set(s, cal_prog_external(p, "RdotP", &e),
		-(r->d[0] * r->n[0] + r->d[1] * r->n[1] + r->d[2] * r->n[2]));
	cal_state_set(s, cal_prog_external(p, "Rdot", &e),
		-(r->d[0] * r->n[0] + r->d[1] * r->n[1] + r->d[2] * r->n[2]));
}

/* cos of the angle between the view vector and the mirrored light */
static double
c_cos_mirror(const ray *r, const double *l)
{
	double nl = l[0] * r->n[0] + l[1] * r->n[1] + l[2] * r->n[2];
	double rdot = -(r->d[0] * r->n[0] + r->d[1] * r->n[1] + r->d[2] * r->n[2]);
	double lv = -(l[0] * r->d[0] + l[1] * r->d[1] + l[2] * r->d[2]);

	return 2 * nl * rdot - lv;
}

static double
c_gauss(const ray *r, const double *l, double width)
{
	double a = num_safe_acos(c_cos_mirror(r, l));

	return exp(-0.5 * num_sq(a / width)) / (2 * NUM_PI * width * width);
}

/* The same through Radiance's Exp (lobe.cal): 0 below -100. */
static double
c_gauss_Exp(const ray *r, const double *l, double width)
{
	double a = num_safe_acos(c_cos_mirror(r, l));
	double x = -0.5 * num_sq(a / width);

	return (x < -100 ? 0 : exp(x)) / (2 * NUM_PI * width * width);
}

static double
c_phong(const ray *r, const double *l)
{
	double nl = l[0] * r->n[0] + l[1] * r->n[1] + l[2] * r->n[2];

	if (!(nl > 0))
		return 0;
	return 22 / (2 * NUM_PI) * pow(fmax(c_cos_mirror(r, l), 0), 20);
}

static void
test_lobe_file(void **unused)
{
	static const double args5[] = { 0.6, 0.15, 0.1, 0.08, 0.12 };
	static const double args8[] = { 0, 0, 0, 0, 0, 0, 0, 0.2 };
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	cal_state *s;
	ray r[48];
	int nr = make_rays(r, 48), fg, fp, fd, i, k, nonzero = 0;

	(void)unused;
	assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, DATA "lobe.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_check(p, &e), ERR_OK);
	assert_int_equal(cal_prog_warning_count(p), 0);
	fg = cal_prog_function(p, "gauss", 4, &e);
	fp = cal_prog_function(p, "phong", 4, &e);
	fd = cal_prog_function(p, "mirror_deg", 4, &e);
	assert_true(fg >= 0 && fp >= 0 && fd >= 0);
	s = cal_state_new(p, &e);
	for (i = 0; i < nr; i++) {
		set_ray(p, s, &r[i]);
		for (k = 0; k < 45; k++) {
			double l[4], v;

			light_dir(k, l);
			l[3] = 1e-3;
			cal_state_set_args(s, args5, 5);
			assert_int_equal(cal_call(s, fg, l, 4, &v, &e), ERR_OK);
			assert_close(v, c_gauss_Exp(&r[i], l, 0.12), 1e-300, 1e-13);
			nonzero += v > 1e-3;
			cal_state_set_args(s, args8, 8);
			assert_int_equal(cal_call(s, fg, l, 4, &v, &e), ERR_OK);
			assert_close(v, c_gauss_Exp(&r[i], l, 0.2), 1e-300, 1e-13);
			assert_int_equal(cal_call(s, fp, l, 4, &v, &e), ERR_OK);
			assert_close(v, c_phong(&r[i], l), 1e-300, 1e-12);
			assert_int_equal(cal_call(s, fd, l, 4, &v, &e), ERR_OK);
			assert_close(v, num_safe_acos(c_cos_mirror(&r[i], l)) / NUM_DEGREE,
				1e-12, 1e-13);
		}
	}
	assert_true(nonzero > 20);   /* the grid reaches the lobe */
	cal_state_free(s);
	cal_prog_free(p);
}

/* Radiance's example file, when a copy is at hand. */
static const char *
example_path(const char *file, char *buf, size_t size)
{
	static const char *dirs[] = {
		"../shared/reference/radiance-examples",
		"../../shared/reference/radiance-examples",
	};
	const char *env = getenv("CAL_EXAMPLES");
	size_t i;

	if (env != NULL) {
		snprintf(buf, size, "%s/%s", env, file);
		return buf;
	}
	for (i = 0; i < N(dirs); i++) {
		FILE *fp;

		snprintf(buf, size, "%s/%s", dirs[i], file);
		fp = fopen(buf, "r");
		if (fp != NULL) {
			fclose(fp);
			return buf;
		}
	}
	return NULL;
}

static void
test_aspecular_example(void **unused)
{
	static const double plas[] = { 0.6, 0.15, 0.1, 0.08, 0.12 };
	static const double brtd[] = { 0.09, 0.28, 0.46, 0.09, 0.28, 0.46, 0, 0, 0,
		0.1, 0.08 };
	char path[512];
	const char *f = example_path("aspecular.cal", path, sizeof path);
	err_rec e;
	cal_prog *p;
	cal_state *s;
	ray r[48];
	int nr = make_rays(r, 48), fa, fb, fd, fv, i, k;

	(void)unused;
	if (f == NULL) {
		print_message("[  SKIPPED ] aspecular.cal not found (set CAL_EXAMPLES)\n");
		skip();
	}
	p = cal_prog_new(NULL, &e);
	assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, f, &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_check(p, &e), ERR_OK);
	fa = cal_prog_function(p, "aspec", 4, &e);
	fb = cal_prog_function(p, "aspec_brtd", 4, &e);
	fd = cal_prog_function(p, "asp_deg", 4, &e);
	fv = cal_prog_function(p, "dataval", 5, &e);
	assert_true(fa >= 0 && fb >= 0 && fd >= 0 && fv >= 0);
	s = cal_state_new(p, &e);
	for (i = 0; i < nr; i++) {
		set_ray(p, s, &r[i]);
		for (k = 0; k < 45; k++) {
			double l[5], v, nl;

			light_dir(k, l);
			l[3] = 1e-3;
			nl = l[0] * r[i].n[0] + l[1] * r[i].n[1] + l[2] * r[i].n[2];
			cal_state_set_args(s, plas, 5);
			assert_int_equal(cal_call(s, fa, l, 4, &v, &e), ERR_OK);
			assert_close(v, c_gauss(&r[i], l, 0.12), 1e-300, 1e-13);
			assert_int_equal(cal_call(s, fd, l, 4, &v, &e), ERR_OK);
			assert_close(v, num_safe_acos(c_cos_mirror(&r[i], l)) / NUM_DEGREE,
				1e-12, 1e-13);
			cal_state_set_args(s, brtd, 11);
			assert_int_equal(cal_call(s, fb, l, 4, &v, &e), ERR_OK);
			assert_close(v, nl > 0 ? 0.08 * c_gauss(&r[i], l, 0.1) : 0,
				1e-300, 1e-13);
		}
	}
	{
		double a[5] = { -0.5, 0, 0, 1, 0 };

		assert_int_equal(cal_call(s, fv, a, 5, a, &e), ERR_OK);
		assert_close(a[0], 0, 0, 0);
	}
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- genrev-style profiles ------------------------------------------- */

static double
c_outer(double h)
{
	return 0.04 + (0.11 - 0.04) * pow(h / 0.08, 1.5);
}

static void
c_bowl(double t, double *z, double *r)
{
	double k = t * 40, ht = 0.08, w = 0.005;

	if (k < 3) {
		*z = 0;
		*r = k / 3 * 0.04;
	} else if (k < 20) {
		*z = (k - 3) / 17 * ht;
		*r = c_outer(*z);
	} else if (k < 21) {
		*z = ht;
		*r = 0.11 - (k - 20) * w;
	} else if (k < 37) {
		*z = ht - (k - 21) / 16 * (ht - w);
		*r = c_outer(*z) - w;
	} else {
		*z = w;
		*r = (c_outer(w) - w) * (40 - k) / 3;
	}
}

static void
test_profile(void **unused)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	cal_state *s;
	int ht, fz, fr, vz, vr, i;

	(void)unused;
	ht = cal_prog_external(p, "t", &e);
	assert_true(ht >= 0);
	assert_int_equal(cal_prog_load_file(p, DATA "bowl.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	assert_int_equal(cal_prog_check(p, &e), ERR_OK);
	fz = cal_prog_function(p, "zp", 1, &e);
	fr = cal_prog_function(p, "rp", 1, &e);
	vz = cal_prog_variable(p, "zt", &e);
	vr = cal_prog_variable(p, "rt", &e);
	assert_true(fz >= 0 && fr >= 0 && vz >= 0 && vr >= 0);
	s = cal_state_new(p, &e);
	/* segment ends, and points between them (where the pieces change) */
	for (i = 0; i <= 160; i++) {
		double t = i / 160.0, z, r, cz, cr, vzv, vrv;

		c_bowl(t, &cz, &cr);
		assert_int_equal(cal_call(s, fz, &t, 1, &z, &e), ERR_OK);
		assert_int_equal(cal_call(s, fr, &t, 1, &r, &e), ERR_OK);
		assert_close(z, cz, 1e-15, 1e-13);
		assert_close(r, cr, 1e-15, 1e-13);
		cal_state_set(s, ht, t);
		assert_int_equal(cal_eval_var(s, vz, &vzv, &e), ERR_OK);
		assert_int_equal(cal_eval_var(s, vr, &vrv, &e), ERR_OK);
		assert_close(vzv, cz, 1e-15, 1e-13);
		assert_close(vrv, cr, 1e-15, 1e-13);
	}
	/* closed profile: starts and ends on the axis */
	assert_close(eval_ok(p, s, "rp(0)"), 0, 0, 0);
	assert_close(eval_ok(p, s, "rp(1)"), 0, 1e-15, 0);
	cal_state_free(s);
	cal_prog_free(p);
}

static double
c_vase_ro(double h)
{
	return 0.045 + 0.045 * num_sq(sin(1.2 * NUM_PI * h / 0.30)) + 0.02 * pow(h / 0.30, 3);
}

static void
test_vase_example(void **unused)
{
	char path[512];
	const char *f = example_path("vase.cal", path, sizeof path);
	err_rec e;
	cal_prog *p;
	cal_state *s;
	int fz, fr, i;

	(void)unused;
	if (f == NULL) {
		print_message("[  SKIPPED ] vase.cal not found (set CAL_EXAMPLES)\n");
		skip();
	}
	p = cal_prog_new(NULL, &e);
	assert_true(cal_prog_external(p, "t", &e) >= 0);
	assert_int_equal(cal_prog_load_file(p, f, &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	fz = cal_prog_function(p, "zv", 1, &e);
	fr = cal_prog_function(p, "rv", 1, &e);
	assert_true(fz >= 0 && fr >= 0);
	s = cal_state_new(p, &e);
	for (i = 0; i <= 128; i++) {
		double t = i / 128.0, k = t * 64, h = 0.30, w = 0.006, z, r, cz, cr;

		if (k < 2) {
			cz = 0;
			cr = k / 2 * c_vase_ro(0);
		} else if (k < 30) {
			cz = (k - 2) / 28 * h;
			cr = c_vase_ro(cz);
		} else if (k < 31) {
			cz = h;
			cr = c_vase_ro(h) - (k - 30) * w;
		} else if (k < 59) {
			cz = h - (k - 31) / 28 * (h - w);
			cr = c_vase_ro(cz) - w;
		} else {
			cz = w;
			cr = (c_vase_ro(w) - w) * (64 - k) / 5;
		}
		assert_int_equal(cal_call(s, fz, &t, 1, &z, &e), ERR_OK);
		assert_int_equal(cal_call(s, fr, &t, 1, &r, &e), ERR_OK);
		assert_close(z, cz, 1e-15, 1e-13);
		assert_close(r, cr, 1e-15, 1e-13);
	}
	cal_state_free(s);
	cal_prog_free(p);
}

/* ---- threads --------------------------------------------------------- */

typedef struct job {
	cal_prog *prog;
	int fn;
	double out[48 * 45];
	int status;
} job;

static void *
run_job(void *arg)
{
	static const double args5[] = { 0.6, 0.15, 0.1, 0.08, 0.09 };
	job *j = arg;
	err_rec e;
	cal_state *s = cal_state_new(j->prog, &e);
	ray r[48];
	int nr = make_rays(r, 48), i, k, pass;

	j->status = s == NULL ? -1 : 0;
	for (pass = 0; s != NULL && pass < 20; pass++)
		for (i = 0; i < nr; i++) {
			set_ray(j->prog, s, &r[i]);
			cal_state_set_args(s, args5, 5);
			for (k = 0; k < 45; k++) {
				double l[4], v = -1;

				light_dir(k, l);
				l[3] = 0;
				if (cal_call(s, j->fn, l, 4, &v, &e) != ERR_OK)
					j->status = -1;
				if (pass == 0)
					j->out[i * 45 + k] = v;
				else if (j->out[i * 45 + k] != v)
					j->status = -2;
			}
		}
	cal_state_free(s);
	return NULL;
}

static void
test_threads(void **unused)
{
	err_rec e;
	cal_prog *p = cal_prog_new(NULL, &e);
	static job a, b;
	pthread_t ta, tb;
	ray r[48];
	int nr = make_rays(r, 48), i, k;

	(void)unused;
	assert_int_equal(cal_prog_add_ray_vars(p, &e), ERR_OK);
	assert_int_equal(cal_prog_load_file(p, DATA "lobe.cal", &e), ERR_OK);
	assert_int_equal(cal_prog_link(p, &e), ERR_OK);
	a.prog = b.prog = p;
	a.fn = b.fn = cal_prog_function(p, "gauss", 4, &e);
	assert_true(a.fn >= 0);
	assert_int_equal(pthread_create(&ta, NULL, run_job, &a), 0);
	assert_int_equal(pthread_create(&tb, NULL, run_job, &b), 0);
	assert_int_equal(pthread_join(ta, NULL), 0);
	assert_int_equal(pthread_join(tb, NULL), 0);
	assert_int_equal(a.status, 0);
	assert_int_equal(b.status, 0);
	for (i = 0; i < nr; i++)
		for (k = 0; k < 45; k++) {
			double l[3];

			light_dir(k, l);
			assert_true(a.out[i * 45 + k] == b.out[i * 45 + k]);
			assert_close(a.out[i * 45 + k], c_gauss_Exp(&r[i], l, 0.09), 1e-300, 1e-13);
		}
	cal_prog_free(p);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_arithmetic),
		cmocka_unit_test(test_precedence_table),
		cmocka_unit_test(test_if_lazy),
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_builtins),
		cmocka_unit_test(test_domain_errors),
		cmocka_unit_test(test_library),
		cmocka_unit_test(test_rayinit_names),
		cmocka_unit_test(test_radiance_values),
		cmocka_unit_test(test_function_args),
		cmocka_unit_test(test_redefinition_warning),
		cmocka_unit_test(test_channels_and_folding),
		cmocka_unit_test(test_rand_noise),
		cmocka_unit_test(test_args),
		cmocka_unit_test(test_recursion),
		cmocka_unit_test(test_stack_budget),
		cmocka_unit_test(test_work_budget),
		cmocka_unit_test(test_stack_bound),
		cmocka_unit_test(test_caching),
		cmocka_unit_test(test_constant_ray_param),
		cmocka_unit_test(test_extra_argument_warning),
		cmocka_unit_test(test_malformed),
		cmocka_unit_test(test_reference_errors),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_binary_garbage),
		cmocka_unit_test(test_program_api),
		cmocka_unit_test(test_lobe_file),
		cmocka_unit_test(test_aspecular_example),
		cmocka_unit_test(test_profile),
		cmocka_unit_test(test_vase_example),
		cmocka_unit_test(test_threads),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
