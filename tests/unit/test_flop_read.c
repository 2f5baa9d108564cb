/*
 * Tests of the multi-angle export reader (flop_read, flop_read_columns):
 * the text dialects, the header grammar, both layouts, L*C*h° against the
 * closed form, both illuminations in one file, notes, and every error
 * with its location; the fixtures of tests/data/exports read in their
 * long, wide and ';' forms give the same readings.
 */
#include "testutil.h"
#include "testutil_paints.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "colour/flop.h"
#include "colour/flop_column_int.h"
#include "colour/flop_text_int.h"

/* Read text as file "t.csv" into set (columns named, or NULL). */
static int
read_cols(const char *text, int flags, const char *columns, flop_set *set,
	err_rec *e)
{
	FILE *fp = fmemopen((void *)(size_t)text, strlen(text), "r");
	int rc;

	/* fmemopen of an empty buffer may fail: use /dev/null instead */
	if (fp == NULL)
		fp = fopen("/dev/null", "r");
	assert_non_null(fp);
	err_clear(e);
	rc = flop_read_columns(fp, "t.csv", flags, columns, set, e);
	fclose(fp);
	return rc;
}

static int
read_text(const char *text, int flags, flop_set *set, err_rec *e)
{
	return read_cols(text, flags, NULL, set, e);
}

static void
read_fixture(const char *name, const char *columns, flop_set *set)
{
	char rel[128];
	const char *path;
	FILE *fp;
	err_rec e;

	snprintf(rel, sizeof rel, "tests/data/exports/%s", name);
	path = test_path(rel);
	assert_non_null(fp = fopen(path, "r"));
	err_clear(&e);
	if (flop_read_columns(fp, name, 0, columns, set, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	fclose(fp);
}

/* Is there a note containing text? */
static int
has_note(const flop_set *set, const char *text)
{
	int i;

	for (i = 0; i < set->nnotes; i++)
		if (strstr(set->notes[i], text) != NULL)
			return 1;
	return 0;
}

/* ---- text and column names ---------------------------------------------------- */

static void
test_text_split(void **state)
{
	char line[] = " a , \"b,\"\"c\"\" #d\" ,, e#f ,,, ";
	char blanks[] = "  x\t \"y z\"  1,5 ";
	char *f[8], buf[32];
	const char *why;
	int n;

	(void)state;
	assert_int_equal(flop_text_split(line, ',', f, NULL, 8, &n, &why), 0);
	assert_int_equal(n, 4);     /* trailing empty fields dropped */
	assert_string_equal(f[0], "a");
	assert_string_equal(f[1], "b,\"c\" #d");
	assert_string_equal(f[2], "");
	assert_string_equal(f[3], "e#f");
	{
		/* blanks around an unquoted field are marked, not those ending
		 * the line or around a quoted one */
		char padded_line[] = "a, 1,2 ,\" q \" ,3,  4  ";
		unsigned char pad[8];
		static const unsigned char want[6] = { 0, 1, 1, 0, 0, 1 };
		int k;

		assert_int_equal(flop_text_split(padded_line, ',', f, pad, 8, &n,
			&why), 0);
		assert_int_equal(n, 6);
		assert_string_equal(f[5], "4");
		for (k = 0; k < 6; k++)
			assert_int_equal(pad[k], want[k]);
	}
	assert_int_equal(flop_text_split(blanks, ' ', f, NULL, 8, &n, &why), 0);
	assert_int_equal(n, 3);
	assert_string_equal(f[1], "y z");
	/* a decimal comma only where ',' is not the delimiter */
	assert_string_equal(flop_text_number("1,5", ';', buf, sizeof buf), "1.5");
	assert_string_equal(flop_text_number("1,5", ',', buf, sizeof buf), "1,5");
	assert_string_equal(flop_text_number("1,5,6", ';', buf, sizeof buf),
		"1,5,6");
	{
		char q[] = "\"open";
		char t[] = "\"x\"y";

		assert_int_equal(flop_text_split(q, ',', f, NULL, 8, &n, &why), -1);
		assert_string_equal(why, "unterminated quote");
		assert_int_equal(flop_text_split(t, ',', f, NULL, 8, &n, &why), -1);
		assert_string_equal(why, "text after a closing quote");
	}
	{
		char d;

		assert_int_equal(flop_text_sep_line("sep=;", &d), 1);
		assert_int_equal(d, ';');
		assert_int_equal(flop_text_sep_line("\"sep=,\"", &d), 1);
		assert_int_equal(d, ',');
		assert_int_equal(flop_text_sep_line("sep=x", &d), 0);
	}
	assert_int_equal(flop_text_is_comment("  # x"), 1);
	assert_int_equal(flop_text_is_comment("a # x"), 0);
}

static void
test_column_names(void **state)
{
	static const struct {
		const char *name;
		enum flop_col_kind kind;
		int ch;                 /* channel or ignored kind */
		int has_geom, has_illum;
		double illum, aspec;
		const char *white;
	} cases[] = {
		{ "L* (D65/10)", FLOP_COL_CHANNEL, FLOP_CH_L, 0, 0, 0, 0, "d65/10" },
		{ "L*(D65-10)", FLOP_COL_CHANNEL, FLOP_CH_L, 0, 0, 0, 0, "d65/10" },
		{ "a* D65/10", FLOP_COL_CHANNEL, FLOP_CH_A, 0, 0, 0, 0, "d65/10" },
		{ "L*(D50/2\xc2\xb0)", FLOP_COL_CHANNEL, FLOP_CH_L, 0, 0, 0, 0, "d50/2" },
		{ "b*[D65]", FLOP_COL_CHANNEL, FLOP_CH_B, 0, 0, 0, 0, "d65" },
		{ "L*15", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 0, 0, 15, "" },
		{ "a*15", FLOP_COL_CHANNEL, FLOP_CH_A, 1, 0, 0, 15, "" },
		{ "L* -15\xc2\xb0", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 0, 0, -15, "" },
		{ "L*_-15", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 0, 0, -15, "" },
		{ "L*-15", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 0, 0, -15, "" },
		{ "a-10", FLOP_COL_CHANNEL, FLOP_CH_A, 1, 0, 0, -10, "" },
		{ "45\xc2\xb0" "as-15\xc2\xb0 L*", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 1, 45,
			-15, "" },
		{ "45\xc2\xba" "as15\xc2\xba b*", FLOP_COL_CHANNEL, FLOP_CH_B, 1, 1, 45,
			15, "" },
		{ "45as15_L", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 1, 45, 15, "" },
		{ "L*45as15", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 1, 45, 15, "" },
		{ "b_15asMinus45", FLOP_COL_CHANNEL, FLOP_CH_B, 1, 1, 15, -45, "" },
		{ "L* as110 (D65/10)", FLOP_COL_CHANNEL, FLOP_CH_L, 1, 0, 0, 110,
			"d65/10" },
		{ "C*ab", FLOP_COL_CHANNEL, FLOP_CH_C, 0, 0, 0, 0, "" },
		{ "C*", FLOP_COL_CHANNEL, FLOP_CH_C, 0, 0, 0, 0, "" },
		{ "h\xc2\xb0", FLOP_COL_CHANNEL, FLOP_CH_H, 0, 0, 0, 0, "" },
		{ "hab", FLOP_COL_CHANNEL, FLOP_CH_H, 0, 0, 0, 0, "" },
		{ "Hue 45as25", FLOP_COL_CHANNEL, FLOP_CH_H, 1, 1, 45, 25, "" },
		{ "Name", FLOP_COL_SAMPLE, 0, 0, 0, 0, 0, "" },
		{ "Sample name", FLOP_COL_SAMPLE, 0, 0, 0, 0, 0, "" },
		{ "Geometry", FLOP_COL_GEOMETRY, 0, 0, 0, 0, 0, "" },
		{ "illumination_deg", FLOP_COL_ILLUM, 0, 0, 0, 0, 0, "" },
		{ "Aspecular angle", FLOP_COL_ASPEC, 0, 0, 0, 0, 0, "" },
		{ "as", FLOP_COL_ASPEC, 0, 0, 0, 0, 0, "" },
		{ "r", FLOP_COL_IGNORED, FLOP_IGN_RGB, 0, 0, 0, 0, "" },
		{ "Date/Time", FLOP_COL_IGNORED, FLOP_IGN_DATE, 0, 0, 0, 0, "" },
		{ "dE*ab", FLOP_COL_IGNORED, FLOP_IGN_DIFF, 0, 0, 0, 0, "" },
		{ "\xce\x94" "E00", FLOP_COL_IGNORED, FLOP_IGN_DIFF, 1, 0, 0, 0, "" },
		{ "dL* 45as15", FLOP_COL_IGNORED, FLOP_IGN_DIFF, 1, 1, 45, 15, "" },
		{ "Sa15", FLOP_COL_IGNORED, FLOP_IGN_SPARKLE, 1, 0, 0, 15, "" },
		{ "Si 45\xc2\xb0", FLOP_COL_IGNORED, FLOP_IGN_SPARKLE, 1, 0, 0, 45, "" },
		{ "G", FLOP_COL_IGNORED, FLOP_IGN_SPARKLE, 0, 0, 0, 0, "" },
		{ "Comments", FLOP_COL_IGNORED, FLOP_IGN_COMMENT, 0, 0, 0, 0, "" },
		{ "Serial number", FLOP_COL_IGNORED, FLOP_IGN_INSTRUMENT, 0, 0, 0, 0, "" },
		{ "FI", FLOP_COL_IGNORED, FLOP_IGN_FLOP_INDEX, 0, 0, 0, 0, "" },
		{ "400", FLOP_COL_IGNORED, FLOP_IGN_SPECTRAL, 0, 0, 0, 0, "" },
		{ "R700nm", FLOP_COL_IGNORED, FLOP_IGN_SPECTRAL, 0, 0, 0, 0, "" },
		{ "45as15_550", FLOP_COL_IGNORED, FLOP_IGN_SPECTRAL, 0, 0, 0, 0, "" },
		{ "Operator", FLOP_COL_UNKNOWN, 0, 0, 0, 0, 0, "" },
		{ "", FLOP_COL_UNKNOWN, 0, 0, 0, 0, 0, "" },
		{ "Q*15", FLOP_COL_BAD, 0, 1, 0, 0, 15, "" },
		{ "15", FLOP_COL_BAD, 0, 1, 0, 0, 15, "" },
		{ "L*15 45as15", FLOP_COL_BAD, 0, 1, 0, 0, 15, "" },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		flop_column c;

		flop_column_parse(cases[i].name, &c);
		if (c.kind != cases[i].kind)
			fail_msg("'%s': kind %d, expected %d", cases[i].name, c.kind,
				cases[i].kind);
		if ((c.kind == FLOP_COL_CHANNEL && (int)c.channel != cases[i].ch) ||
		    (c.kind == FLOP_COL_IGNORED && (int)c.ignored != cases[i].ch))
			fail_msg("'%s': channel/kind %d %d", cases[i].name, c.channel,
				c.ignored);
		if (c.kind == FLOP_COL_CHANNEL || c.kind == FLOP_COL_BAD) {
			assert_int_equal(c.has_geom, cases[i].has_geom);
			if (c.has_geom) {
				assert_int_equal(c.geom.has_illum, cases[i].has_illum);
				assert_close(c.geom.illum, cases[i].illum, 0, 0);
				assert_close(c.geom.aspec, cases[i].aspec, 0, 0);
			}
		}
		if (strcmp(c.white, cases[i].white) != 0)
			fail_msg("'%s': white '%s'", cases[i].name, c.white);
	}
}

static void
test_geometry_labels(void **state)
{
	static const struct {
		const char *label;
		int ok;
		double illum, aspec, az;
	} cases[] = {
		{ "45as15", 1, 45, 15, 0 }, { "45as-15", 1, 45, -15, 0 },
		{ "45asMinus15", 1, 45, -15, 0 }, { "45ASMINUS15", 1, 45, -15, 0 },
		{ "15as80", 1, 15, 80, 0 }, { "45as+25", 1, 45, 25, 0 },
		{ "45as15.5", 1, 45, 15.5, 0 }, { "45as25az90", 1, 45, 25, 90 },
		{ "45as25AZ0", 1, 45, 25, 0 },
		{ "45\xc2\xb0" "as-15\xc2\xb0", 1, 45, -15, 0 },
		{ "45\xc2\xba" "as15\xc2\xba", 1, 45, 15, 0 },
		{ "45as\xe2\x88\x92" "15", 1, 45, -15, 0 },
		{ " 45as15 ", 1, 45, 15, 0 },
		/* flop_geometry wants the illumination: as15 is read in tables */
		{ "as15", 0, 0, 0, 0 }, { "-15", 0, 0, 0, 0 },
		{ "45as", 0, 0, 0, 0 }, { "45bs15", 0, 0, 0, 0 },
		{ "45as15x", 0, 0, 0, 0 }, { "45as15az", 0, 0, 0, 0 },
		{ "45as--15", 0, 0, 0, 0 }, { "45 as15", 0, 0, 0, 0 }, { "", 0, 0, 0, 0 },
		{ "45as15.", 0, 0, 0, 0 },
	};
	size_t i;
	flop_col_geom g;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		double il = -1, as = -1, az = -1;
		int rc = flop_geometry(cases[i].label, &il, &as, &az);

		if (cases[i].ok) {
			if (rc != ERR_OK)
				fail_msg("label '%s' refused", cases[i].label);
			assert_close(il, cases[i].illum, 0, 0);
			assert_close(as, cases[i].aspec, 0, 0);
			assert_close(az, cases[i].az, 0, 0);
		} else if (rc != ERR_INPUT)
			fail_msg("label '%s' accepted", cases[i].label);
	}
	/* in a table: as15, bare angles */
	assert_int_equal(flop_column_geometry("as-15", 5, &g), 0);
	assert_int_equal(g.has_illum, 0);
	assert_close(g.aspec, -15, 0, 0);
	assert_int_equal(flop_column_geometry("-15\xc2\xb0", 5, &g), 0);
	assert_close(g.aspec, -15, 0, 0);
	assert_int_equal(flop_column_geometry("minus15", 7, &g), -1);
}

/* ---- layouts and dialects ------------------------------------------------------ */

/* The three readings of sample "p" every text below holds. */
static void
check_p(const flop_set *set, const char *what)
{
	const flop_sample *s;

	if (set->n != 1)
		fail_msg("%s: %d samples", what, set->n);
	s = &set->s[0];
	if (strcmp(s->name, "p") != 0 || s->illumination != 45 || s->n != 3)
		fail_msg("%s: '%s' at %g, %d readings", what, s->name,
			s->illumination, s->n);
	assert_close(s->r[0].aspecular, 15, 0, 0);
	assert_close(s->r[1].aspecular, 45, 0, 0);
	assert_close(s->r[2].aspecular, 110, 0, 0);
	assert_close(s->r[0].lab[0], 90, 0, 0);
	assert_close(s->r[0].lab[1], 1.5, 0, 0);
	assert_close(s->r[1].lab[1], 3, 0, 0);
	assert_close(s->r[2].lab[2], 6, 0, 0);
}

static void
test_read_layouts(void **state)
{
	static const char *const texts[] = {
		/* long with header and comment lines */
		"# paints\nsample,illum,aspecular,L,a,b\n"
		"p,45,15,90,1.5,2\n  # face\np,45,45,50,3,4\np,45,110,20,5,6\n",
		/* blank separated, any order, CRLF */
		"sample illum aspecular L a b\r\np 45 110 20 5 6\r\n"
		"p\t45\t15\t90 1.5 2\r\n\r\np 45 45 50 3 4\r\n",
		/* geometry labels, decorated channels, display r,g,b */
		"Name,Geometry,L* (D65/10),a* (D65/10),b* (D65/10),r,g,b\n"
		"p,45as15,90,1.5,2,1,2,3\np,45as45,50,3,4,1,2,3\n"
		"p,45AS110,20,5,6,1,2,3\n",
		/* aspecular labels as15 (45 degree default) */
		"Sample;Geometry;L*;a*;b*\np;as15;90;1,5;2\np;as45;50;3;4\n"
		"p;as110;20;5;6\n",
		/* bare angles with an illumination column, tab separated */
		"Illumination\tAngle\tName\tL*\ta*\tb*\n45\t15\t\"p\"\t90\t1,5\t2\n"
		"45\t45\tp\t50\t3\t4\n45\t110°\tp\t20\t5\t6\n",
		/* named columns in another order */
		"L*,a*,b*,gamma,name\n90,1.5,2,15,p\n50,3,4,45,p\n20,5,6,110,p\n",
		/* wide, geometry first */
		"sample,45as15_L,45as15_a,45as15_b,45as45_L,45as45_a,45as45_b,"
		"45as110_L,45as110_a,45as110_b\np,90,1.5,2,50,3,4,20,5,6\n",
		/* wide, channel first, star and case, C and h beside a*, b*,
		 * columns in any order, quoted name, byte-order mark */
		"\xef\xbb\xbfname,L*_45as45,a*_45as45,b*_45as45,C_45as45,h_45as45,"
		"l.45as15,A.45AS15,b.45as15,L:45as110,a:45as110,b:45as110\n"
		"\"p\",50,3,4,5,53.1,90,1.5,2,20,5,6\n",
		/* BYK style: L*15, sparkle, unnamed sample column */
		"Panel,L*15,a*15,b*15,L*45,a*45,b*45,L*110,a*110,b*110,Sa15,G\n"
		"p,90,1.5,2,50,3,4,20,5,6,3,4\n",
		/* wide with degree signs and blanks; sep= and trailing fields */
		"sep=;\n\"Probe\";45\xc2\xb0" "as15\xc2\xb0 L*;45\xc2\xb0" "as15\xc2\xb0 a*;"
		"45\xc2\xb0" "as15\xc2\xb0 b*;L* 45\xc2\xb0;a* 45\xc2\xb0;b* 45\xc2\xb0;"
		"L*_110;a*_110;b*_110;;\np;90;1,5;2;50;3;4;20;5;6;;;\n",
		/* tab separated names with blanks in them */
		"Sample name\tGeometry\tL* (D65/10)\ta* (D65/10)\tb* (D65/10)\n"
		"p\t45as15\t90\t1,5\t2\np\t45as45\t50\t3\t4\np\t45as110\t20\t5\t6\n",
		/* a preamble before the header */
		"Report\nInstrument: X, serial 12\n\nsample,geometry,L,a,b\n"
		"p,45as15,90,1.5,2\np,45as45,50,3,4\np,45as110,20,5,6\n",
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof texts / sizeof texts[0]; i++) {
		flop_set set;
		err_rec e;
		char what[32];

		flop_set_init(&set);
		if (read_text(texts[i], 0, &set, &e) != ERR_OK)
			fail_msg("layout %zu: %s:%ld: %s", i, e.file, e.line, e.msg);
		snprintf(what, sizeof what, "layout %zu", i);
		check_p(&set, what);
		assert_string_equal(set.s[0].file, "t.csv");
		flop_set_free(&set);
	}
}

/* Panel names: '#' inside a name is text, quotes and "" kept. */
static void
test_read_names(void **state)
{
	flop_set set;

	(void)state;
	flop_set_init(&set);
	read_fixture("names.csv", NULL, &set);
	assert_int_equal(set.n, 2);
	assert_string_equal(set.s[0].name, "Panel \"A\" #1, lot 7");
	assert_string_equal(set.s[1].name, "Panel #2 gold");
	assert_int_equal(set.s[1].n, 6);
	flop_set_free(&set);
}

/* a* = C cos h, b* = C sin h, against exact values at 30-degree steps */
static void
test_read_lch(void **state)
{
	const char *text = "Name,Geometry,L*,C*,h\xc2\xb0\n"
		"p,45as15,90,10,30\np,45as45,50,10,120\np,45as110,20,10,270\n"
		"q,45as15,90,4,0\nq,45as45,50,4,90\nq,45as110,20,4,225\n";
	const double r3 = sqrt(3.0), r2 = sqrt(2.0);
	flop_set set;
	err_rec e;
	double a, b;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text(text, 0, &set, &e), ERR_OK);
	assert_int_equal(set.n, 2);
	assert_close(set.s[0].r[0].lab[1], 5 * r3, 1e-12, 0);
	assert_close(set.s[0].r[0].lab[2], 5, 1e-12, 0);
	assert_close(set.s[0].r[1].lab[1], -5, 1e-12, 0);
	assert_close(set.s[0].r[1].lab[2], 5 * r3, 1e-12, 0);
	assert_close(set.s[0].r[2].lab[1], 0, 1e-12, 0);
	assert_close(set.s[0].r[2].lab[2], -10, 1e-12, 0);
	assert_close(set.s[1].r[0].lab[1], 4, 1e-12, 0);
	assert_close(set.s[1].r[1].lab[1], 0, 1e-12, 0);
	assert_close(set.s[1].r[2].lab[1], -2 * r2, 1e-12, 0);
	assert_close(set.s[1].r[2].lab[2], -2 * r2, 1e-12, 0);
	flop_set_free(&set);
	/* the inverse: chroma and hue of the result */
	flop_lch_to_lab(7, 200, &a, &b);
	assert_close(hypot(a, b), 7, 1e-12, 0);
	assert_close(atan2(b, a) / NUM_DEGREE + 360, 200, 1e-10, 0);
	/* the fixture: L*C*h of the same paints as the wide BYK one */
	{
		flop_set lch, lab;
		int i, j;

		flop_set_init(&lch);
		flop_set_init(&lab);
		read_fixture("lch.csv", NULL, &lch);
		read_fixture("byk-wide.csv", NULL, &lab);
		assert_int_equal(lch.n, lab.n);
		for (i = 0; i < lch.n; i++)
			for (j = 0; j < lch.s[i].n; j++) {
				assert_close(lch.s[i].r[j].lab[0], lab.s[i].r[j].lab[0], 0, 0);
				/* C* and h have 10 decimals, a* b* 2 */
				assert_close(lch.s[i].r[j].lab[1], lab.s[i].r[j].lab[1], 1e-8, 0);
				assert_close(lch.s[i].r[j].lab[2], lab.s[i].r[j].lab[2], 1e-8, 0);
			}
		flop_set_free(&lch);
		flop_set_free(&lab);
	}
}

/* A headerless table is read only with named columns. */
static void
test_read_headerless(void **state)
{
	const char *lab = "p 45 15 90 1.5 2\np 45 45 50 3 4\np 45 110 20 5 6\n";
	const char *geo = "p;45as15;90;1,5;2\np;45as45;50;3;4\np;45as110;20;5;6\n";
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text(lab, 0, &set, &e), ERR_INPUT);
	assert_int_equal(e.line, 1);
	assert_non_null(strstr(e.msg, "readings without a header line"));
	assert_non_null(strstr(e.msg, "L*C*h"));
	assert_int_equal(read_cols(lab, 0, "sample,illum,aspec,L,a,b", &set, &e),
		ERR_OK);
	check_p(&set, "named blank");
	flop_set_free(&set);
	assert_int_equal(read_cols(geo, 0, "name,geometry,L*,a*,b*", &set, &e),
		ERR_OK);
	check_p(&set, "named ;");
	flop_set_free(&set);
	/* the LCh fixture without its header */
	{
		flop_set named, headed;
		int i, j;

		flop_set_init(&named);
		flop_set_init(&headed);
		read_fixture("lch-noheader.csv", "sample,geometry,L,C,h", &named);
		read_fixture("lch.csv", NULL, &headed);
		assert_int_equal(named.n, headed.n);
		for (i = 0; i < named.n; i++)
			for (j = 0; j < named.s[i].n; j++)
				assert_memory_equal(named.s[i].r[j].lab, headed.s[i].r[j].lab,
					sizeof named.s[i].r[j].lab);
		flop_set_free(&named);
		flop_set_free(&headed);
	}
	/* refused: a header where names are given, wrong counts, bad names */
	assert_int_equal(read_cols("sample,geometry,L,a,b\np,45as15,1,2,3\n", 0,
		"sample,geometry,L,a,b", &set, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "has a header line"));
	assert_int_equal(read_cols(lab, 0, "sample,illum,aspec,L,a", &set, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "5 columns are named"));
	assert_int_equal(read_cols(lab, 0, "sample,illum,aspec,L,a,Q*", &set, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "column names: column 'Q*'"));
	assert_int_equal(set.n, 0);
	flop_set_free(&set);
}

/* Both illuminations of an MA-T12-style export: samples per illumination. */
static void
test_read_two_illuminations(void **state)
{
	flop_set set, pre;
	const flop_sample *s15, *s45;
	int i, j;

	(void)state;
	flop_set_init(&set);
	read_fixture("ma-t12-long.csv", NULL, &set);
	assert_int_equal(set.n, 6);
	s15 = test_sample_named(&set, "gold-metallic-paint @15");
	s45 = test_sample_named(&set, "gold-metallic-paint @45");
	assert_string_equal(s15->panel, "gold-metallic-paint");
	assert_close(s15->illumination, 15, 0, 0);
	assert_close(s45->illumination, 45, 0, 0);
	assert_int_equal(s15->n, 6);
	assert_close(s15->r[0].aspecular, -45, 0, 0);
	assert_close(s15->r[5].aspecular, 80, 0, 0);
	assert_close(s45->r[5].aspecular, 110, 0, 0);
	assert_string_equal(set.white, "d65/10");
	assert_int_equal(set.white_line, 1);
	assert_true(has_note(&set, "ma-t12-long.csv:1: ignored 3 columns of "
		"display RGB values: 'r', 'g', 'b'"));
	assert_true(has_note(&set, "ignored 1 column of dates and times: "
		"'Date/Time'"));
	assert_true(has_note(&set, "12 readings at negative aspecular angles "
		"(-45, -30, -15) kept for tables, not fitted"));
	/* the spreadsheet export: a preamble, the same readings */
	flop_set_init(&pre);
	read_fixture("ma-t12-preamble.csv", NULL, &pre);
	assert_true(has_note(&pre, "ma-t12-preamble.csv:1: skipped 3 lines "
		"before the header ('Multi-angle colour report', ...)"));
	assert_int_equal(pre.n, set.n);
	for (i = 0; i < set.n; i++) {
		assert_string_equal(pre.s[i].name, set.s[i].name);
		assert_int_equal(pre.s[i].line, set.s[i].line + 3);
		for (j = 0; j < set.s[i].n; j++)
			assert_memory_equal(pre.s[i].r[j].lab, set.s[i].r[j].lab,
				sizeof set.s[i].r[j].lab);
	}
	flop_set_free(&pre);
	flop_set_free(&set);
	/* a one-illumination panel keeps its name */
	flop_set_init(&set);
	read_fixture("byk-wide.csv", NULL, &set);
	assert_string_equal(set.s[0].name, "silver-metallic-paint");
	assert_true(has_note(&set, "ignored 7 columns of sparkle and graininess: "
		"'Sa15', 'Si15', 'Sa45', 'Si45', ..."));
	assert_string_equal(set.white, "");
	flop_set_free(&set);
}

/* The same paints from the long MA-T12, the wide BYK and the ';' decimal
 * comma forms: identical readings at 45 degrees. */
static void
test_read_forms_agree(void **state)
{
	static const char *const files[] = { "byk-wide.csv", "lab-semicolon.csv",
		"names.csv" };
	flop_set ref;
	size_t f;
	int i, j;

	(void)state;
	flop_set_init(&ref);
	read_fixture("ma-t12-long.csv", NULL, &ref);
	for (f = 0; f < sizeof files / sizeof files[0]; f++) {
		flop_set set;

		flop_set_init(&set);
		read_fixture(files[f], NULL, &set);
		for (i = 0; i < set.n; i++) {
			const flop_sample *s = &set.s[i], *r;
			char name[FLOP_NAME_MAX + 8];

			snprintf(name, sizeof name, "%s @45", f == 2 ? (i == 0 ?
				"silver-metallic-paint" : "gold-metallic-paint") : s->name);
			r = test_sample_named(&ref, name);
			assert_int_equal(s->n, r->n);
			for (j = 0; j < s->n; j++) {
				assert_close(s->r[j].aspecular, r->r[j].aspecular, 0, 0);
				assert_memory_equal(s->r[j].lab, r->r[j].lab,
					sizeof s->r[j].lab);
			}
		}
		if (f == 1) {
			assert_string_equal(set.white, "d65/10");
			assert_true(has_note(&set, "ignored 1 column of comments"));
		}
		flop_set_free(&set);
	}
	flop_set_free(&ref);
}

static void
test_read_other_illumination(void **state)
{
	const char *text = "s,15as-45_L,15as-45_a,15as-45_b,15as15_L,15as15_a,"
		"15as15_b,15as45_L,15as45_a,15as45_b,15as80_L,15as80_a,15as80_b\n"
		"red,40,30,20,41,31,21,42,32,22,43,33,23\n";
	/* one row, two illuminations: two samples */
	const char *both = "s,15as15_L,15as15_a,15as15_b,15as45_L,15as45_a,"
		"15as45_b,15as80_L,15as80_a,15as80_b,45as15_L,45as15_a,45as15_b,"
		"45as45_L,45as45_a,45as45_b,45as110_L,45as110_a,45as110_b\n"
		"red,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18\n";
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text(text, 0, &set, &e), ERR_OK);
	assert_int_equal(set.n, 1);
	assert_string_equal(set.s[0].name, "red");
	assert_close(set.s[0].illumination, 15, 0, 0);
	assert_int_equal(set.s[0].n, 4);
	assert_close(set.s[0].r[0].aspecular, -45, 0, 0);
	assert_close(set.s[0].r[3].lab[0], 43, 0, 0);
	assert_true(has_note(&set, "t.csv:1: 1 reading at negative aspecular "
		"angles (-45)"));
	flop_set_free(&set);
	assert_int_equal(read_text(both, 0, &set, &e), ERR_OK);
	assert_int_equal(set.n, 2);
	assert_string_equal(set.s[0].name, "red @15");
	assert_string_equal(set.s[1].name, "red @45");
	assert_close(set.s[1].r[2].lab[2], 18, 0, 0);
	flop_set_free(&set);
}

static void
test_read_out_of_plane_skipped(void **state)
{
	const char *wide = "s,45as15_L,45as15_a,45as15_b,45as25az90_L,45as25az90_a,"
		"45as25az90_b,45as45_L,45as45_a,45as45_b,45as110_L,45as110_a,45as110_b\n"
		"x,1,2,3,4,5,6,7,8,9,10,11,12\n";
	const char *lng = "s,geom,L,a,b\nx,45as15,1,2,3\nx,45as25az90,4,5,6\n"
		"x,45as45,7,8,9\nx,45as110,10,11,12\n";
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text(wide, FLOP_READ_SKIP_OUT_OF_PLANE, &set, &e), ERR_OK);
	assert_int_equal(set.s[0].n, 3);
	assert_int_equal(set.skipped, 3);     /* three columns */
	assert_string_equal(set.skipped_label, "45as25az90");
	assert_int_equal(set.skipped_line, 1);
	assert_close(set.s[0].r[1].lab[0], 7, 0, 0);
	flop_set_free(&set);
	assert_int_equal(read_text(lng, FLOP_READ_SKIP_OUT_OF_PLANE, &set, &e), ERR_OK);
	assert_int_equal(set.s[0].n, 3);
	assert_int_equal(set.skipped, 1);
	assert_int_equal(set.skipped_line, 3);
	flop_set_free(&set);
}

/* Notes for what is skipped or assumed. */
static void
test_read_notes(void **state)
{
	const char *text = "Report of the day\nName,Geometry,L*,a*,b*,dE*ab,"
		"Operator,Batch,Serial,400,410,420,C*,h\n"
		"p,as15,90,1.5,2,0.1,me,7,12,0.1,0.1,0.1,2.5,53.1\n"
		"p,as45,50,3,4,0.1,me,7,12,0.1,0.1,0.1,5,53.1\n"
		"p,as110,20,5,6,0.1,me,7,12,0.1,0.1,0.1,7.8,50.2\n"
		"p,as75,,,,0.1,me,7,12,0.1,0.1,0.1,,\n";
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	if (read_text(text, 0, &set, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	check_p(&set, "notes");
	assert_true(has_note(&set, "t.csv:1: skipped 1 line before the header "
		"('Report of the day')"));
	assert_true(has_note(&set, "t.csv:2: ignored 2 C*/h columns: a*, b* are "
		"read"));
	assert_true(has_note(&set, "t.csv:2: ignored 2 columns of unknown kinds: "
		"'Operator', 'Batch'"));
	assert_true(has_note(&set, "t.csv:2: ignored 1 column of colour "
		"differences to a standard: 'dE*ab'"));
	assert_true(has_note(&set, "t.csv:2: ignored 1 column of instrument "
		"details: 'Serial'"));
	assert_true(has_note(&set, "t.csv:2: ignored 3 spectral columns (400 to "
		"420 nm): L*a*b* are read"));
	assert_true(has_note(&set, "t.csv:3: 3 readings without an illumination "
		"angle taken at 45 degrees"));
	assert_true(has_note(&set, "t.csv:6: skipped 1 reading with every "
		"channel empty"));
	assert_int_equal(set.nnotes, 8);
	flop_set_free(&set);
}

/* The white of decorated headers: kept, and the same everywhere. */
static void
test_read_white(void **state)
{
	const char *d50 = "Name,Geometry,L*(D50/2\xc2\xb0),a*(D50/2\xc2\xb0),"
		"b*(D50/2\xc2\xb0)\np,45as15,1,2,3\np,45as45,1,2,3\np,45as110,1,2,3\n";
	const char *d65 = "Name,Geometry,L* (D65/10),a* (D65/10),b* (D65/10)\n"
		"q,45as15,1,2,3\nq,45as45,1,2,3\nq,45as110,1,2,3\n";
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text(d50, 0, &set, &e), ERR_OK);
	assert_string_equal(set.white, "d50/2");
	assert_string_equal(set.white_file, "t.csv");
	/* a second file of another white is refused, the set kept */
	assert_int_equal(read_text(d65, 0, &set, &e), ERR_INPUT);
	assert_int_equal(e.line, 1);
	assert_non_null(strstr(e.msg, "column 'L* (D65/10)' is for white d65/10, "
		"t.csv:1 for d50/2"));
	assert_int_equal(set.n, 1);
	assert_string_equal(set.white, "d50/2");
	flop_set_free(&set);
}

/* Bad input: message and line; the set is left unchanged. */
static void
test_read_errors(void **state)
{
#define H "sample,illum,aspecular,L,a,b\n"
	static const struct {
		const char *text;
		long line;
		const char *msg;
	} cases[] = {
		{ "", 1, "no readings" },
		{ "# only a comment\n\n", 2, "no readings" },
		{ "A report\nwith no header\n", 2, "no header line" },
		{ H, 1, "no readings after the header" },
		{ H "p,45,15,90,1,2\np,45,45,50,3,4\n", 2,
			"sample 'p' has 2 aspecular angles at 45 degree illumination, "
			"at least 3" },
		{ H "p,45,15,90,1,2\np,45,45,50,3,4\np,45,15,20,5,6\n", 4,
			"duplicate aspecular angle 15 for sample 'p' at 45 degree "
			"illumination (also at line 2)" },
		{ H "p,45,15,90,1,2\np,45,45,5O,3,4\np,45,110,20,5,6\n", 3,
			"L*: '5O' is not a number" },
		{ H "p,45,15,90,1,2\np,45,45,50,,4\n", 3, "a*: missing number" },
		{ H "p,45,15, 60,1,2\n", 2, "L*: '60' has blanks around it" },
		{ H "p,45,15,60,1 ,2\n", 2, "a*: '1' has blanks around it" },
		{ H "p,45, 15,60,1,2\n", 2, "aspecular angle: '15' has blanks" },
		{ H "p, 45,15,60,1,2\n", 2, "illumination angle: '45' has blanks" },
		{ H "p,45,15,90,1,2\np,45,4x5,50,3,4\n", 3, "aspecular angle: '4x5'" },
		{ "s,geom,L,a,b\np,45as15,90,1,2\np,45xs45,50,3,4\n", 3,
			"unknown geometry label '45xs45'" },
		{ "s,geom,L,a,b\np,45as15,90,1,2\np,45as25az90,50,3,4\n", 3,
			"out-of-plane geometry '45as25az90' is not supported" },
		{ "s,geom,illum,L,a,b\np,45as15,15,90,1,2\n", 2,
			"illumination 45 in the geometry, 15 in the illumination column" },
		{ "s,geometry,L,a,b\np,as15,90,1,2\np,15as45,50,3,4\n"
		  "p,15as80,50,3,4\np,15as15,50,3,4\np,as45,50,3,4\np,as110,50,3,4\n",
		  2, "geometry without an illumination angle, and the table has "
		  "readings at 15 degree illumination (line 3)" },
		{ "s,L*15,a*15,b*15,45as45_L,45as45_a,45as45_b,15as45_L,15as45_a,"
		  "15as45_b\n", 1, "geometries without an illumination angle beside "
		  "ones with another than 45" },
		{ "s,45as15_L,45as15_a,45as15_b,45qq45_L\n", 1,
			"column '45qq45_L': cannot interpret it (more than one geometry)" },
		{ "s,45as15_L,45as15_a,45as15_b,Q*\n", 1,
			"column 'Q*': cannot interpret it (unknown quantity 'q')" },
		{ "s,45as15_L,45as15_a,45as15_b,15\n", 1,
			"column '15': cannot interpret it (a geometry without a quantity" },
		{ "s,45as15_L,45as15_a,45as15_b,45as25az90_L\n", 1,
			"out-of-plane geometry '45as25az90' is not supported" },
		{ "s,45as15_L,45as15_a\n", 1, "45as15: no b* column" },
		{ "s,L*15,C*15\n", 1, "as15: no h column" },
		{ "s,45as15_L,45as15_a,45as15_L\n", 1,
			"duplicate column '45as15_L' (also column '45as15_L')" },
		{ "s,45as15_L,45as15_a,45as15_b\nx,1,2,3,4\n", 2,
			"expected 4 fields, found 5" },
		{ "s,45as15_L,45as15_a,45as15_b\nx,1,2,z\n", 2, "as15: b*: 'z'" },
		{ "s,45as15_L,45as15_a,45as15_b\nx,1,2\n", 2, "b*: missing number" },
		{ "s,L,a,b,L*15,a*15,b*15\n", 1, "both channel columns with a geometry" },
		{ "s,geometry,L*15,a*15,b*15\n", 1, "column 'geometry': a geometry "
		  "column in a table whose channel columns have their geometry" },
		{ "s,geometry,aspecular,L,a,b\n", 1, "both a geometry column ('geometry') "
		  "and an aspecular one ('aspecular')" },
		{ H "p,45,140,90,1,2\n", 2, "aspecular angle 140 puts the detector below" },
		{ H "p,95,15,90,1,2\n", 2, "illumination angle 95 is out of range" },
		{ H "p,45,15,-3,1,2\n", 2, "L*: -3 is out of range" },
		{ H "\"p,45,15,90,1,2\n", 2, "unterminated quote" },
		{ H ",45,15,90,1,2\n", 2, "empty sample name" },
		{ "L,a,b,gamma\n", 1, "no sample column" },
		{ "sample,L,a,b\n", 1, "no aspecular (or geometry) column" },
		{ "sample,gamma,a*,b*\n", 1, "no L* column" },
		{ "sample,gamma,L*,C*\n", 1, "no h column" },
		{ "Name,Geometry,400,410,420\n", 1, "only spectral columns (3): "
		  "spectral data is not read; export L*a*b*" },
		{ "Name,Geometry,L*(D65/10),a*(D50/2),b*\n", 1, "column 'a*(D50/2)' "
		  "is for white d50/2, column 'L*(D65/10)' for d65/10" },
		{ "p,45,15,90,1,2\n", 1, "readings without a header line" },
		{ "sep=;\np;45;15;90;1,5;2\n", 2, "readings without a header line" },
		{ "p 45as15 90 1 2\n", 1, "readings without a header line" },
		{ "s,geom,L,a,b\np,45as15,1,2,3\n\xef\xbb\xbfp", 3,
		  "unknown geometry label ''" },
	};
#undef H
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		flop_set set;
		err_rec e;
		int rc;

		flop_set_init(&set);
		rc = read_text(cases[i].text, 0, &set, &e);
		if (rc != ERR_INPUT || e.line != cases[i].line ||
		    strcmp(e.file, "t.csv") != 0 || strstr(e.msg, cases[i].msg) == NULL)
			fail_msg("case %zu: rc %d, %s:%ld: '%s', expected line %ld '%s'",
				i, rc, e.file, e.line, e.msg, cases[i].line, cases[i].msg);
		assert_int_equal(set.n, 0);
		assert_int_equal(set.nnotes, 0);
		flop_set_free(&set);
	}
}

/* A failing second file leaves the samples and notes of the first. */
static void
test_read_appends(void **state)
{
	flop_set set;
	err_rec e;

	(void)state;
	flop_set_init(&set);
	assert_int_equal(read_text("s,geom,L,a,b\np,-15,1,0,0\np,15,1,0,0\np,45,2,0,0\n"
		"p,110,3,0,0\n", 0, &set, &e), ERR_OK);
	assert_int_equal(set.nnotes, 2);
	assert_int_equal(read_text("s,geom,L,a,b\nq,15,1,0,0\nq,45,2,0,0\n", 0,
		&set, &e), ERR_INPUT);
	assert_int_equal(set.n, 1);
	assert_int_equal(set.nnotes, 2);
	/* the same name in another file is another sample */
	assert_int_equal(read_text("s,geom,L,a,b\np,15,1,0,0\np,45,2,0,0\np,75,3,0,0\n",
		0, &set, &e), ERR_OK);
	assert_int_equal(set.n, 2);
	assert_string_equal(set.s[1].name, "p");
	flop_set_free(&set);
}

/* The shipped paint data still reads: 17 paints, a note on -15. */
static void
test_read_shipped_paints(void **state)
{
	const char *path =
		test_path("tests/data/paints/derived_multiangle_lab.csv");
	FILE *fp = fopen(path, "r");
	flop_set set;
	err_rec e;

	(void)state;
	assert_non_null(fp);
	err_clear(&e);
	flop_set_init(&set);
	if (flop_read(fp, "paints.csv", 0, &set, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	fclose(fp);
	assert_int_equal(set.n, 17);
	assert_int_equal(set.nnotes, 1);
	assert_true(has_note(&set, "paints.csv:2: 17 readings at negative "
		"aspecular angles (-15)"));
	flop_set_free(&set);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_text_split),
		cmocka_unit_test(test_column_names),
		cmocka_unit_test(test_geometry_labels),
		cmocka_unit_test(test_read_layouts),
		cmocka_unit_test(test_read_names),
		cmocka_unit_test(test_read_lch),
		cmocka_unit_test(test_read_headerless),
		cmocka_unit_test(test_read_two_illuminations),
		cmocka_unit_test(test_read_forms_agree),
		cmocka_unit_test(test_read_other_illumination),
		cmocka_unit_test(test_read_out_of_plane_skipped),
		cmocka_unit_test(test_read_notes),
		cmocka_unit_test(test_read_white),
		cmocka_unit_test(test_read_errors),
		cmocka_unit_test(test_read_appends),
		cmocka_unit_test(test_read_shipped_paints),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
