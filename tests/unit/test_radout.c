/*
 * The Radiance material writers: each primitive read back token by token
 * has the layout of radiance.md sections 2-3 and the values written (to
 * 12 digits); bad words and values are refused before anything is
 * written; a failing stream is a system error.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radout/radw.h"
#include "testutil_rad.h"

/* Text written by the writer calls of one test: a memory stream. */
typedef struct sink {
	FILE *fp;
	char *buf;
	size_t len;
} sink;

static void
sink_open(sink *s)
{
	s->buf = NULL;
	s->len = 0;
	s->fp = open_memstream(&s->buf, &s->len);
	assert_non_null(s->fp);
}

static const char *
sink_close(sink *s)
{
	assert_int_equal(fclose(s->fp), 0);
	return s->buf;
}

static const double grey[3] = { 0.25, 0.5, 0.75 };

static void
test_plastic_and_metal(void **state)
{
	trad_prim p[2];
	sink s;
	err_rec e;

	(void)state;
	sink_open(&s);
	assert_int_equal(radw_comment(s.fp, "two\nlines", &e), ERR_OK);
	assert_int_equal(radw_plastic(s.fp, "red-paint", 0, grey, 0.05,
		0.0123456789012, &e), ERR_OK);
	assert_int_equal(radw_plastic(s.fp, "gold", 1, grey, 0.9, 0.01, &e),
		ERR_OK);
	sink_close(&s);
	assert_non_null(strstr(s.buf, "# two\n# lines\n"));
	assert_int_equal(trad_parse(s.buf, p, 2), 2);
	assert_string_equal(p[0].modifier, "void");
	assert_string_equal(p[0].type, "plastic");
	assert_string_equal(p[0].id, "red-paint");
	assert_int_equal(p[0].nstr, 0);
	assert_int_equal(p[0].nreal, 5);
	assert_close(p[0].real[0], 0.25, 0, 0);
	assert_close(p[0].real[1], 0.5, 0, 0);
	assert_close(p[0].real[2], 0.75, 0, 0);
	assert_close(p[0].real[3], 0.05, 0, 1e-15);
	assert_close(p[0].real[4], 0.0123456789012, 0, 5e-12);
	assert_string_equal(p[1].type, "metal");
	assert_close(p[1].real[3], 0.9, 0, 1e-15);
	free(s.buf);
}

static void
test_plastic2(void **state)
{
	const double u[3] = { 0.0, 1.0, -0.5 };
	trad_prim p[1];
	sink s;
	err_rec e;

	(void)state;
	sink_open(&s);
	assert_int_equal(radw_plastic2(s.fp, "brushed", 1, u, grey, 0.5, 0.02,
		0.2, &e), ERR_OK);
	sink_close(&s);
	assert_int_equal(trad_parse(s.buf, p, 1), 1);
	assert_string_equal(p[0].type, "metal2");
	assert_int_equal(p[0].nstr, 4);
	assert_string_equal(p[0].str[0], "0");
	assert_string_equal(p[0].str[1], "1");
	assert_string_equal(p[0].str[2], "-0.5");
	assert_string_equal(p[0].str[3], ".");
	assert_int_equal(p[0].nreal, 6);
	assert_close(p[0].real[4], 0.02, 0, 1e-15);
	assert_close(p[0].real[5], 0.2, 0, 1e-15);
	free(s.buf);
}

static void
test_func_and_brtd(void **state)
{
	double args[30];
	radw_brtd b;
	trad_prim p[2];
	sink s;
	err_rec e;
	int k;

	(void)state;
	for (k = 0; k < 30; k++)
		args[k] = 1.0 / (k + 3.0);
	sink_open(&s);
	assert_int_equal(radw_func(s.fp, "ph", 0, "phong", "phong.cal", grey,
		0.04, args, 1, &e), ERR_OK);
	memset(&b, 0, sizeof b);
	for (k = 0; k < 3; k++) {
		b.mirror[k] = "0";
		b.trans[k] = "0";
		b.front[k] = 0.1 * k;
		b.back[k] = 0.2;
		b.diffuse_trans[k] = 0.0;
	}
	b.mirror[0] = "0.1*Rdot";
	b.brtd[0] = "flop_r";
	b.brtd[1] = "flop_g";
	b.brtd[2] = "flop_b";
	b.funcfile = "flop.cal";
	b.args = args;
	b.nargs = 28;
	assert_int_equal(radw_brtdfunc(s.fp, "paint", &b, &e), ERR_OK);
	sink_close(&s);
	assert_int_equal(trad_parse(s.buf, p, 2), 2);
	assert_string_equal(p[0].type, "plasfunc");
	assert_int_equal(p[0].nstr, 2);
	assert_string_equal(p[0].str[0], "phong");
	assert_string_equal(p[0].str[1], "phong.cal");
	assert_int_equal(p[0].nreal, 5);
	assert_close(p[0].real[4], 1.0 / 3.0, 0, 5e-12);
	assert_string_equal(p[1].type, "BRTDfunc");
	assert_int_equal(p[1].nstr, 10);
	assert_string_equal(p[1].str[0], "0.1*Rdot");
	assert_string_equal(p[1].str[6], "flop_r");
	assert_string_equal(p[1].str[9], "flop.cal");
	assert_int_equal(p[1].nreal, 37);
	assert_close(p[1].real[2], 0.2, 0, 1e-15);
	assert_close(p[1].real[3], 0.2, 0, 1e-15);
	for (k = 0; k < 28; k++)
		assert_close(p[1].real[9 + k], 1.0 / (k + 3.0), 0, 5e-12);
	free(s.buf);
}

/* Refused before a byte is written. */
static void
test_bad_arguments(void **state)
{
	const double bad_colour[3] = { 0.5, 1.5, 0.5 };
	const double zero[3] = { 0, 0, 0 };
	double nan_arg = (double)NAN;
	sink s;
	err_rec e;

	(void)state;
	sink_open(&s);
	err_clear(&e);
	assert_int_equal(radw_plastic(s.fp, "two words", 0, grey, 0.05, 0.1,
		&e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "'two words'"));
	assert_int_equal(radw_plastic(s.fp, "", 0, grey, 0.05, 0.1, &e),
		ERR_INPUT);
	assert_int_equal(radw_plastic(s.fp, "x", 0, bad_colour, 0.05, 0.1, &e),
		ERR_INPUT);
	assert_int_equal(radw_plastic(s.fp, "x", 0, grey, 1.5, 0.1, &e),
		ERR_INPUT);
	assert_int_equal(radw_plastic(s.fp, "x", 0, grey, 0.5, -0.1, &e),
		ERR_INPUT);
	assert_int_equal(radw_plastic2(s.fp, "x", 0, zero, grey, 0.5, 0.1, 0.1,
		&e), ERR_INPUT);
	assert_int_equal(radw_func(s.fp, "x", 0, "phong", "a b.cal", grey, 0.5,
		NULL, 0, &e), ERR_INPUT);
	assert_int_equal(radw_func(s.fp, "x", 0, "phong", "phong.cal", grey,
		0.5, &nan_arg, 1, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "not finite"));
	assert_int_equal(radw_primitive(s.fp, "void", "plastic", "x", -1, NULL,
		0, NULL, &e), ERR_INPUT);
	sink_close(&s);
	assert_int_equal(s.len, 0);
	free(s.buf);
}

/* One identifier rule: what radw_word_make makes, radw_word_ok and the
 * writers accept; what it changes they refuse, and the scene reader
 * reads the made word back as the identifier. */
static void
test_words(void **state)
{
	static const char *const names[] = { "gold metallic", "a\tb", "q\"x",
		"it's", "bang!", "#1 red", "x#y", "", "plain" };
	static const char *const made[] = { "gold_metallic", "a_b", "q_x",
		"it_s", "bang_", "_1_red", "x#y", "_", "plain" };
	char out[64], bad[8];
	size_t i;
	int c;
	err_rec e;

	(void)state;
	for (i = 0; i < sizeof names / sizeof names[0]; i++) {
		sink s;

		radw_word_make(names[i], out, sizeof out);
		assert_string_equal(out, made[i]);
		assert_true(radw_word_ok(out));
		assert_int_equal(radw_word_ok(names[i]), strcmp(out, names[i]) == 0);
		sink_open(&s);
		err_clear(&e);
		assert_int_equal(radw_plastic(s.fp, out, 0, grey, 0.05, 0.1, &e),
			ERR_OK);
		assert_non_null(strstr(sink_close(&s), out));
		free(s.buf);
	}
	/* every character, first and later */
	for (c = 1; c < 128; c++) {
		int refused = c == ' ' || c == '\t' || c == '\n' || c == '\r' ||
			c == '\v' || c == '\f' || c == '"' || c == '\'' || c == '!';

		snprintf(bad, sizeof bad, "a%c", c);
		assert_int_equal(radw_word_ok(bad), !refused);
		snprintf(bad, sizeof bad, "%ca", c);
		assert_int_equal(radw_word_ok(bad), !(refused || c == '#'));
	}
	radw_word_make("abcdef", out, 4);
	assert_string_equal(out, "abc");
}

static void
test_write_error(void **state)
{
	FILE *fp = test_unwritable_stream();
	err_rec e;

	(void)state;
	setvbuf(fp, NULL, _IONBF, 0);
	err_clear(&e);
	assert_int_equal(radw_plastic(fp, "x", 0, grey, 0.05, 0.1, &e),
		ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "cannot write"));
	fclose(fp);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_plastic_and_metal),
		cmocka_unit_test(test_plastic2),
		cmocka_unit_test(test_func_and_brtd),
		cmocka_unit_test(test_bad_arguments),
		cmocka_unit_test(test_words),
		cmocka_unit_test(test_write_error),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
