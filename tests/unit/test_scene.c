/* Tests of the scene reader: valid input, malformed input, commands. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene/scene.h"

static const char good[] =
	"# a comment line\n"
	"void plastic red\n0\n0\n5 .7 .1 .1 .05 .02\n"
	"void light bright 0 0 3 100 100 100\n"
	"red sphere ball\n0\n0\n4 0 0 1 1\n"
	"bright source sun 0 0 4 0 0 1 0.5\n"
	"red polygon floor 0 0 12  -1 -1 0  1 -1 0  1 1 0  -1 1 0\n"
	"void plasfunc asp 2 aspec aspecular.cal 0 5 .6 .15 .1 .08 .12\n"
	"asp cone c 0 0 8 0 0 0 0 0 1 1 0.5\n"
	"asp ring r 0 0 8 0 0 0 0 0 1 0 2\n"
	"void BRTDfunc b 10 0 0 0 0 0 0 f f f . 0 9 1 2 3 4 5 6 7 8 9\n"
	"b tube t 0 0 7 0 0 0 0 0 1 .3\n";

static int
read_str(scene *s, const char *text, err_rec *e)
{
	scene_opts o = { 0, "-allow-commands" };

	return scene_read_text(s, text, strlen(text), "t.rad", &o, e);
}

static void
test_good_scene(void **state)
{
	scene s;
	err_rec e;

	(void)state;
	scene_init(&s);
	assert_int_equal(read_str(&s, good, &e), ERR_OK);
	assert_int_equal(s.nmat, 4);
	assert_int_equal(s.nsurf, 6);
	assert_int_equal(s.mat[0].kind, SCENE_PLASTIC);
	assert_close(s.mat[0].real[4], 0.02, 0, 0);
	assert_int_equal(s.surf[0].kind, SCENE_SPHERE);
	assert_int_equal(s.surf[0].modifier, 0);
	assert_string_equal(s.surf[0].name, "ball");
	assert_int_equal(s.surf[0].loc.line, 7);
	assert_string_equal(s.surf[0].loc.file, "t.rad");
	assert_int_equal(s.surf[1].kind, SCENE_SOURCE);
	assert_int_equal(s.surf[2].nreal, 12);
	assert_int_equal(s.mat[2].kind, SCENE_PLASFUNC);
	assert_string_equal(s.mat[2].str[1], "aspecular.cal");
	assert_int_equal(s.mat[3].nstr, 10);
	assert_int_equal(s.surf[5].kind, SCENE_TUBE);
	scene_free(&s);
}

static void
test_latest_definition_wins(void **state)
{
	static const char ring[] = "m ring r 0 0 8 0 0 0 0 0 1 0 1";
	scene s;
	err_rec e;

	(void)state;
	scene_init(&s);
	assert_int_equal(read_str(&s,
		"void plastic m 0 0 5 1 1 1 0 0\n"
		"m sphere a 0 0 4 0 0 0 1\n"
		"void metal m 0 0 5 .5 .5 .5 .9 .1\n"
		"m sphere b 0 0 4 0 0 3 1\n", &e), ERR_OK);
	assert_int_equal(s.surf[0].modifier, 0);
	assert_int_equal(s.surf[1].modifier, 1);
	assert_int_equal(scene_find_material(&s, "m"), 1);
	assert_int_equal(scene_find_material(&s, "x"), -1);
	/* a second input adds to the first and sees its materials */
	assert_int_equal(scene_read_text(&s, ring, strlen(ring), "second.rad",
		NULL, &e), ERR_OK);
	assert_int_equal(s.nsurf, 3);
	assert_int_equal(s.surf[2].modifier, 1);
	assert_string_equal(s.surf[2].loc.file, "second.rad");
	scene_free(&s);
}

/* Textures share the modifiers' list; a surface's chain ends in its
 * material, whichever side of the material the textures are on. */
/* An alias copies the type and arguments of the modifier it names, takes
 * the modifier written before it or, with "inherit", the original's, and
 * later definitions of the original do not change it. */
static void
test_alias(void **state)
{
	static const char text[] =
		"void texfunc t 4 0 0 0 . 0 0\n"
		"t plastic red 0 0 5 .8 .1 .1 .05 .02\n"
		"inherit alias red2 red\n"
		"void alias red3 red2\n"
		"void plastic red 0 0 5 0 1 0 0 0\n"
		"red3 sphere s 0 0 4 0 0 0 1\n";
	scene s;
	err_rec e;
	int i;

	(void)state;
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, text, strlen(text), "a.rad", NULL,
		&e), ERR_OK);
	assert_int_equal(s.nmat, 5);
	for (i = 2; i <= 3; i++) {
		assert_int_equal(s.mat[i].kind, SCENE_PLASTIC);
		assert_int_equal(s.mat[i].nreal, 5);
		assert_true(s.mat[i].real[0] == .8 && s.mat[i].real[4] == .02);
		assert_int_equal(s.mat[i].loc.line, i + 1);
	}
	assert_string_equal(s.mat[2].name, "red2");
	assert_int_equal(s.mat[2].modifier, 0);     /* inherited: t */
	assert_int_equal(s.mat[3].modifier, -1);    /* void */
	assert_int_equal(s.surf[0].modifier, 3);
	scene_free(&s);
}

static void
test_texture_chains(void **state)
{
	static const char text[] =
		"void texfunc t0 4 0 0 0 . 0 0\n"
		"t0 plastic red 0 0 5 1 0 0 0 0\n"
		"red texfunc t1 4 0 0 0 . 0 1 5\n"
		"t1 texfunc t2 4 0 0 0 . 0 0\n"
		"t2 polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n"
		"red sphere s 0 0 4 0 0 0 1\n";
	scene s;
	err_rec e;

	(void)state;
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, text, strlen(text), "t.rad", NULL,
		&e), ERR_OK);
	assert_int_equal(s.nmat, 4);
	assert_int_equal(s.mat[2].kind, SCENE_TEXFUNC);
	assert_true(scene_kind_is_material(SCENE_TEXFUNC));
	assert_true(scene_kind_is_texture(SCENE_TEXFUNC));
	assert_false(scene_kind_is_texture(SCENE_PLASTIC));
	assert_int_equal(s.mat[2].nreal, 1);
	assert_int_equal(scene_chain_material(&s, s.surf[0].modifier), 1);
	assert_int_equal(scene_chain_material(&s, s.surf[1].modifier), 1);
	assert_int_equal(scene_chain_material(&s, 0), -1);
	assert_int_equal(scene_chain_material(&s, -1), -1);
	scene_free(&s);
}

/* Malformed input: the reader must refuse with ERR_INPUT at the line named
 * and say something containing the fragment. */
static const struct bad_case {
	const char *text;
	long line;
	const char *fragment;
} bad_cases[] = {
	{ "void plastik m 0 0 5 1 1 1 0 0\n", 1, "unknown type 'plastik'" },
	{ "void dielectric g 0 0 5 1 1 1 1.5 0\n", 1,
		"type 'dielectric' is not supported" },
	{ "void alias a b\n", 1, "no modifier 'b' defined before it" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm sphere s 0 0 4 0 0 0 1\n"
	  "void alias a s\n", 3, "surfaces cannot be aliased" },
	{ "void plastic a 0 0 5 1 1 1 0 0\na alias b a\n", 2,
		"only textures may modify a material" },
	{ "void plastic a 0 0 5 1 1 1 0 0\nvoid alias b\n", 2, "end of input" },
	{ "void plastic a 0 0 5 1 1 1 0 0\ninherit plastic b 0 0 5 1 1 1 0 0\n", 2,
		"undefined modifier 'inherit'" },
	{ "\nnone sphere s 0 0 4 0 0 0 1\n", 2, "undefined modifier 'none'" },
	{ "void sphere s 0 0 4 0 0 0 1\n", 1, "has no material" },
	{ "void texfunc t 4 0 0 0 . 0 0\nt sphere s 0 0 4 0 0 0 1\n", 2,
		"its modifiers end in void" },
	{ "void plastic a 0 0 5 1 1 1 0 0\na metal b 0 0 5 1 1 1 0 0\n", 2,
		"only textures may modify a material" },
	{ "void texfunc t 2 0 0 0 0\n", 1, "at least 4 string" },
	{ "void mirror base 0 0 3 1 1 1\nbase texfunc t 4 0 0 0 . 0 0\n"
	  "t plastic red 0 0 5 1 0 0 0 0\n", 3,
	  "'red' is modified by mirror 'base'" },
	{ "void plastic m 0 0 4 1 1 1 0\n", 1, "takes 5 real arguments, not 4" },
	{ "void plastic m 0 0 6 1 1 1 0 0 0\n", 1, "takes 5 real" },
	{ "void plastic m 1 x 0 5 1 1 1 0 0\n", 1, "takes 0 string" },
	{ "void plastic m 0 2 1 2 5 1 1 1 0 0\n", 1, "no integer arguments" },
	{ "void plastic m 0 0 5 1 1 nan 0 0\n", 1, "'nan' is not a number" },
	{ "void plastic m 0 0 5 1 1 1e999 0 0\n", 1, "is too large (overflows)" },
	{ "void plastic m 0 0 5 1 1 1x 0 0\n", 1, "'1x'" },
	{ "void plastic m 0 0 x\n", 1, "real count" },
	{ "void plastic m 0 0 -5 1\n", 1, "not a count" },
	{ "void plastic m 0 0 99999999999999999999 1\n", 1, "not a count" },
	{ "void plastic m\n0\n0\n5 1 1\n", 4, "end of input" },
	{ "void plastic m 0 0", 1, "end of input" },
	{ "void plastic", 1, "end of input" },
	{ "void", 1, "end of input after 'void'" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm polygon p 0 0 8 0 0 0 1 0 0 0 1\n",
		2, "at least 9 real" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm polygon p 0 0 10 0 0 0 1 0 0 0 1 0 1\n",
		2, "not whole vertices" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm polygon p 0 0 9 0 0 0 1 1 1 2 2 2\n",
		2, "no area" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm sphere s 0 0 4 0 0 0 0\n", 2,
		"radius must be positive" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm sphere s 0 0 4 0 0 0 -1\n", 2,
		"radius" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm cone c 0 0 8 0 0 0 0 0 0 1 1\n", 2,
		"end points coincide" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm cone c 0 0 8 0 0 0 0 0 1 0 0\n", 2,
		"radii" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm ring r 0 0 8 0 0 0 0 0 0 0 1\n", 2,
		"normal is zero" },
	{ "void plastic m 0 0 5 1 1 1 0 0\nm ring r 0 0 8 0 0 0 0 0 1 1 1\n", 2,
		"radii" },
	{ "void light l 0 0 3 1 1 1\nl source s 0 0 4 0 0 1 0\n", 2, "angle" },
	{ "void light l 0 0 3 1 1 1\nl source s 0 0 4 0 0 0 1\n", 2,
		"direction is zero" },
	{ "void mirror m 1 x 0 3 1 1 1\n", 1, "substitute material" },
	{ "void plasfunc f 1 x 0 4 1 1 1 0\n", 1, "at least 2 string" },
	{ "void BRTDfunc b 9 0 0 0 0 0 0 f f f 0 9 1 2 3 4 5 6 7 8 9\n", 1,
		"at least 10 string" },
	{ "void plastic a 0 0 5 1 1 1 0 0\na plastic b 0 0 5 1 1 1 0 0\n", 2,
		"modified by plastic 'a'" },
	{ "!genrev m v 'z(t)' 'r(t)' 4\n", 1,
		"'!genrev m v 'z(t)' 'r(t)' 4' runs a command; use "
		"-allow-commands to permit it" },
	{ "void plastic m 0 0 5 1 1 1 0 0\n\x01\x02\x03garbage", 2,
		"unexpected byte 0x01" },
	{ "void plastic m 0 0 5 1\x7f 1 1 0 0\n", 1, "unexpected byte 0x7f" },
};

static void
test_bad_inputs(void **state)
{
	size_t i;

	(void)state;
	for (i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
		const struct bad_case *c = &bad_cases[i];
		scene s;
		err_rec e;
		int rc;

		scene_init(&s);
		err_clear(&e);
		rc = read_str(&s, c->text, &e);
		if (rc != ERR_INPUT || e.line != c->line ||
		    strcmp(e.file, "t.rad") != 0 ||
		    strstr(e.msg, c->fragment) == NULL)
			fail_msg("case %zu: rc %d, %s:%ld: %s (wanted line %ld, "
				"'%s')", i, rc, e.file, e.line, e.msg, c->line,
				c->fragment);
		scene_free(&s);
	}
}

/* Embedded NUL bytes are binary data too (strlen would hide them). */
static void
test_nul_bytes(void **state)
{
	static const char text[] = "void plastic m 0 0 5 1 1 1 0 0\n\0\0\0";
	scene s;
	err_rec e;

	(void)state;
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, text, sizeof text - 1, "t.rad",
		NULL, &e), ERR_INPUT);
	assert_int_equal(e.line, 2);
	assert_non_null(strstr(e.msg, "0x00"));
	scene_free(&s);
}

/* A 10 MB line: a polygon with a million vertices on one line reads fine;
 * a 10 MB word where a number belongs is refused without a long quote. */
static void
test_long_lines(void **state)
{
	const int nv = 1000000;
	size_t cap = 32 * (size_t)nv + 256, n = 0;
	char *buf = malloc(cap);
	scene s;
	err_rec e;
	int i;

	(void)state;
	assert_non_null(buf);
	n += (size_t)sprintf(buf, "void plastic m 0 0 5 1 1 1 0 0\n"
		"m polygon p 0 0 %d", 3 * nv);
	for (i = 0; i < nv; i++) {
		double a = 2 * 3.14159265358979 * i / nv;

		n += (size_t)sprintf(buf + n, " %.9f %.9f 0", cos(a), sin(a));
	}
	assert_true(n > 10000000);
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, buf, n, "big.rad", NULL, &e),
		ERR_OK);
	assert_int_equal(s.surf[0].nreal, 3 * nv);
	scene_free(&s);

	n = (size_t)sprintf(buf, "void plastic m 0 0 5 1 1 ");
	memset(buf + n, '7', 10000000);
	n += 10000000;
	n += (size_t)sprintf(buf + n, " 0 0\n");
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, buf, n, "big.rad", NULL, &e),
		ERR_INPUT);
	assert_true(strlen(e.msg) < 200);
	scene_free(&s);
	free(buf);
}

/* Every truncation of a valid scene either reads or fails cleanly. */
static void
test_every_truncation(void **state)
{
	size_t len = strlen(good), k;

	(void)state;
	for (k = 0; k <= len; k++) {
		scene s;
		err_rec e;
		int rc;

		scene_init(&s);
		err_clear(&e);
		rc = scene_read_text(&s, good, k, "t.rad", NULL, &e);
		assert_true(rc == ERR_OK || rc == ERR_INPUT);
		if (rc != ERR_OK)
			assert_true(e.line >= 1 && e.msg[0] != '\0');
		scene_free(&s);
	}
}

/* Random bytes never crash the reader. */
static void
test_random_garbage(void **state)
{
	unsigned long x = 12345;
	char buf[512];
	int trial;
	size_t i;

	(void)state;
	for (trial = 0; trial < 2000; trial++) {
		scene s;
		err_rec e;

		for (i = 0; i < sizeof buf; i++) {
			x = x * 6364136223846793005UL + 1442695040888963407UL;
			/* mostly scene-like characters, some raw bytes */
			buf[i] = (x >> 60) < 12 ? " \n0123456789.e-"[(x >> 33) % 15]
				: (char)(x >> 40);
		}
		scene_init(&s);
		(void)scene_read_text(&s, buf, sizeof buf, "g.rad", NULL, &e);
		scene_free(&s);
	}
}

static void
test_commands(void **state)
{
	scene_opts allow = { 1, "-allow-commands" };
	scene s;
	err_rec e;
	const char *text =
		"void plastic m 0 0 5 1 1 1 0 0\n"
		"!printf 'm sphere a 0 0 4 0 0 0 1\\n'\n"
		"!printf 'm sphere b 0 0 4 \\\n  1 2 3 0.5\\n'\n";

	(void)state;
	scene_init(&s);
	assert_int_equal(scene_read_text(&s, text, strlen(text), "c.rad",
		&allow, &e), ERR_OK);
	assert_int_equal(s.nsurf, 2);
	assert_close(s.surf[1].real[3], 0.5, 0, 0);
	scene_free(&s);

	/* an error inside a command's output names the command */
	scene_init(&s);
	text = "!printf 'void plastic m 0 0 5 1 1 1 0\\n'\n";
	assert_int_equal(scene_read_text(&s, text, strlen(text), "c.rad",
		&allow, &e), ERR_INPUT);
	assert_non_null(strstr(e.file, "c.rad:1: !printf"));
	scene_free(&s);

	/* a failing command is an error at its line */
	scene_init(&s);
	text = "\n!exit 3\n";
	assert_int_equal(scene_read_text(&s, text, strlen(text), "c.rad",
		&allow, &e), ERR_INPUT);
	assert_int_equal(e.line, 2);
	assert_non_null(strstr(e.msg, "exit status 3"));
	scene_free(&s);
}

static void
test_read_file(void **state)
{
	char path[] = "/tmp/test_sceneXXXXXX";
	int fd = mkstemp(path);
	FILE *fp;
	scene s;
	err_rec e;

	(void)state;
	assert_true(fd >= 0);
	fp = fdopen(fd, "w");
	assert_non_null(fp);
	fputs(good, fp);
	fclose(fp);
	scene_init(&s);
	assert_int_equal(scene_read_file(&s, path, NULL, &e), ERR_OK);
	assert_int_equal(s.nsurf, 6);
	assert_string_equal(s.surf[0].loc.file, path);
	scene_free(&s);
	unlink(path);
	scene_init(&s);
	assert_int_equal(scene_read_file(&s, path, NULL, &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "cannot open"));
	scene_free(&s);
}

static void
test_find_file(void **state)
{
	char out[256];
	err_rec e;

	(void)state;
	assert_int_equal(scene_find_file("passwd", "/nonexistent:/etc", out,
		sizeof out, &e), ERR_OK);
	assert_string_equal(out, "/etc/passwd");
	assert_int_equal(scene_find_file("no-such-file.cal", "/etc", out,
		sizeof out, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "no-such-file.cal"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_good_scene),
		cmocka_unit_test(test_latest_definition_wins),
		cmocka_unit_test(test_texture_chains),
		cmocka_unit_test(test_alias),
		cmocka_unit_test(test_bad_inputs),
		cmocka_unit_test(test_nul_bytes),
		cmocka_unit_test(test_long_lines),
		cmocka_unit_test(test_every_truncation),
		cmocka_unit_test(test_random_garbage),
		cmocka_unit_test(test_commands),
		cmocka_unit_test(test_read_file),
		cmocka_unit_test(test_find_file),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
