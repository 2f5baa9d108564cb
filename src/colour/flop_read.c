/*
 * Reader of multi-angle CIELAB exports (the format is described in
 * flop.h): finds the header, interprets its columns (flop_column.c) over
 * the delimited text (flop_text.c), and groups readings into samples.
 */
#include "flop.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/types.h>

#include "base/parse.h"
#include "colour/flop_column_int.h"
#include "colour/flop_text_int.h"

/* Samples in one set (a power of two: the array doubles up to it). */
#define MAX_SAMPLES 131072
/* Angles closer than this are the same angle. */
#define ANGLE_TOL 1e-9
/* Lines an instrument may write before the header. */
#define MAX_PREAMBLE 64
/* Notes in one set. */
#define MAX_NOTES 4096
/* Column names quoted in one note. */
#define NOTE_NAMES 4
/* The illumination of a geometry that does not say. */
#define DEFAULT_ILLUM 45.0

enum layout { LAYOUT_NONE, LAYOUT_LONG, LAYOUT_WIDE };
enum { CH_N = FLOP_CH_COUNT };

/* A geometry of a wide header and its channel columns. */
struct wide_geom {
	flop_col_geom g;
	int col[CH_N];
	int lch;                /* read C*, h (no a*, b* columns) */
};

struct reader {
	const char *file;
	int flags;
	const char *columns;    /* names of a headerless table, or NULL */
	flop_set *set;
	int first;              /* index of this file's first sample in set */
	err_rec *e;
	long line;
	char delim;
	int delim_fixed;        /* by a sep= line */
	enum layout layout;
	int nfields;            /* the header's */
	long header_line;
	int c_sample, c_illum, c_aspec, c_geom, c_ch[CH_N];
	int lch;                /* long layout: read C*, h */
	struct wide_geom *geoms;
	int ngeoms;
	int illum_defaulted;    /* readings given the default illumination */
	long illum_default_line;
	int empty;              /* readings skipped: all fields empty */
	long empty_line;
	int preamble;           /* lines before the header */
	char preamble_text[48];
	unsigned char pad[FLOP_TEXT_MAX_FIELDS];   /* the row's padded fields */
	int off_plane;          /* out-of-plane geometries skipped */
	long off_plane_line;
	char off_plane_label[32];
};

/* ---- notes ------------------------------------------------------------------------ */

static int note(struct reader *rd, long line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

static int
note(struct reader *rd, long line, const char *fmt, ...)
{
	flop_set *set = rd->set;
	char text[512], **grown;
	va_list ap;
	int n;

	if (set->nnotes == MAX_NOTES)
		return ERR_OK;   /* enough said */
	n = snprintf(text, sizeof text, "%s:%ld: ", rd->file, line);
	va_start(ap, fmt);
	vsnprintf(text + n, sizeof text - (size_t)n, fmt, ap);
	va_end(ap);
	grown = realloc(set->notes, ((size_t)set->nnotes + 1) * sizeof *grown);
	if (grown == NULL)
		return err_set(rd->e, ERR_NOMEM, "out of memory");
	set->notes = grown;
	if ((set->notes[set->nnotes] = strdup(text)) == NULL)
		return err_set(rd->e, ERR_NOMEM, "out of memory");
	set->nnotes++;
	return ERR_OK;
}

static void
drop_notes(flop_set *set, int keep)
{
	while (set->nnotes > keep)
		free(set->notes[--set->nnotes]);
}

/* ---- numbers ---------------------------------------------------------------------- */

/* parse_real with the reader's location and decimal comma. */
static int
number(struct reader *rd, const char *text, const char *what, double lo,
	double hi, double *out)
{
	char buf[64];
	err_rec tmp;

	err_clear(&tmp);
	if (parse_real(flop_text_number(text, rd->delim, buf, sizeof buf), what,
	    lo, hi, out, &tmp) != ERR_OK)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line, "%s",
			tmp.msg);
	return ERR_OK;
}

/* Field col of the row holds a number alone, without blanks around it
 * (strict numbers, as everywhere). */
static int
alone(struct reader *rd, char **f, int col, const char *what)
{
	if (rd->pad[col])
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line, "%s: '%s' "
			"has blanks around it: a number stands alone between the "
			"delimiters", what, f[col]);
	return ERR_OK;
}

/* number() of field col of the row. */
static int
cell(struct reader *rd, char **f, int col, const char *what, double lo,
	double hi, double *out)
{
	int rc = alone(rd, f, col, what);

	return rc != ERR_OK ? rc : number(rd, f[col], what, lo, hi, out);
}

static int
looks_numeric(const char *text, char delim)
{
	char buf[64];
	const char *t = flop_text_number(text, delim, buf, sizeof buf);

	return parse_is_decimal(t);
}

void
flop_lch_to_lab(double c, double h, double *a, double *b)
{
	double r = h * NUM_DEGREE;

	*a = c * cos(r);
	*b = c * sin(r);
}

/* ---- samples ---------------------------------------------------------------------- */

static flop_sample *
find_sample(struct reader *rd, const char *panel, double illum)
{
	int i;

	for (i = rd->first; i < rd->set->n; i++)
		if (strcmp(rd->set->s[i].panel, panel) == 0 &&
		    fabs(rd->set->s[i].illumination - illum) <= ANGLE_TOL)
			return &rd->set->s[i];
	return NULL;
}

static int
new_sample(struct reader *rd, const char *panel, double illum,
	flop_sample **out)
{
	flop_set *set = rd->set;
	flop_sample *s;

	if (set->n == set->cap) {
		size_t cap = set->cap > 0 ? 2 * (size_t)set->cap : 16;
		flop_sample *grown;

		if (cap > MAX_SAMPLES)
			return err_set_at(rd->e, ERR_LIMIT, rd->file, rd->line,
				"more than %d samples", MAX_SAMPLES);
		grown = realloc(set->s, cap * sizeof *grown);
		if (grown == NULL)
			return err_set(rd->e, ERR_NOMEM, "out of memory");
		set->s = grown;
		set->cap = (int)cap;
	}
	s = &set->s[set->n++];
	memset(s, 0, sizeof *s);
	snprintf(s->panel, sizeof s->panel, "%s", panel);
	snprintf(s->name, sizeof s->name, "%s", panel);
	snprintf(s->file, sizeof s->file, "%s", rd->file);
	s->line = rd->line;
	s->illumination = illum;
	*out = s;
	return ERR_OK;
}

static int
add_reading(struct reader *rd, const char *panel, double illum, double aspec,
	const double lab[3])
{
	flop_sample *s;
	int i, rc;

	if (panel[0] == '\0')
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"empty sample name");
	if (strlen(panel) >= FLOP_PANEL_MAX)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"sample name longer than %d characters", FLOP_PANEL_MAX - 1);
	if (!(illum > 0.0 && illum < 90.0))
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"illumination angle %g is out of range (0, 90)", illum);
	/* the detector sits at polar angle illum - aspec */
	if (!(fabs(illum - aspec) < 90.0))
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"aspecular angle %g puts the detector below the horizon "
			"at %g degree illumination", aspec, illum);
	s = find_sample(rd, panel, illum);
	if (s == NULL && (rc = new_sample(rd, panel, illum, &s)) != ERR_OK)
		return rc;
	for (i = 0; i < s->n; i++)
		if (fabs(s->r[i].aspecular - aspec) <= ANGLE_TOL)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"duplicate aspecular angle %g for sample '%s' at %g "
				"degree illumination (also at line %ld)", aspec, panel,
				illum, s->r[i].line);
	if (s->n == FLOP_MAX_ANGLES)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"sample '%s' has more than %d angles", panel, FLOP_MAX_ANGLES);
	s->r[s->n].aspecular = aspec;
	memcpy(s->r[s->n].lab, lab, sizeof s->r[s->n].lab);
	s->r[s->n].line = rd->line;
	s->n++;
	return ERR_OK;
}

/* Out-of-plane geometry: refuse, or count it and tell the caller to skip. */
static int
out_of_plane(struct reader *rd, const char *label, int *skip)
{
	flop_set *set = rd->set;

	if (!(rd->flags & FLOP_READ_SKIP_OUT_OF_PLANE))
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"out-of-plane geometry '%s' is not supported", label);
	if (set->skipped++ == 0) {
		snprintf(set->skipped_label, sizeof set->skipped_label, "%s", label);
		snprintf(set->skipped_file, sizeof set->skipped_file, "%s",
			rd->file);
		set->skipped_line = rd->line;
	}
	if (rd->off_plane++ == 0) {
		snprintf(rd->off_plane_label, sizeof rd->off_plane_label, "%s",
			label);
		rd->off_plane_line = rd->line;
	}
	*skip = 1;
	return ERR_OK;
}

/* ---- the header ------------------------------------------------------------------- */

/* The columns of a header line, interpreted. */
struct header {
	char **f;
	int n;
	flop_column *c;
};

static void
classify(struct header *h)
{
	int j;

	for (j = 0; j < h->n; j++)
		flop_column_parse(h->f[j], &h->c[j]);
	/* display r, g, b: bare letters in that order (the b is not b*) */
	for (j = 0; j + 2 < h->n; j++)
		if (h->c[j].bare_rgb_letter && h->c[j + 1].bare_rgb_letter &&
		    h->c[j + 2].bare_rgb_letter && strcasecmp(h->f[j], "r") == 0 &&
		    strcasecmp(h->f[j + 1], "g") == 0 &&
		    strcasecmp(h->f[j + 2], "b") == 0)
			h->c[j + 1].kind = h->c[j + 2].kind = FLOP_COL_IGNORED,
			h->c[j + 1].ignored = h->c[j + 2].ignored = FLOP_IGN_RGB;
}

/* Recognised columns of a line that would be a header (and *unread, the
 * names not recognised); 0 when it is not one: it needs a channel (or
 * spectral columns, to be refused with a reason), two recognised names and
 * at least half its names recognised. */
static int
header_score(struct header *h, int *unread)
{
	int j, known = 0, named = 0, colour = 0;

	classify(h);
	for (j = 0; j < h->n; j++) {
		if (h->f[j][0] != '\0')
			named++;
		if (h->c[j].kind != FLOP_COL_UNKNOWN && h->c[j].kind != FLOP_COL_BAD)
			known++;
		if (h->c[j].kind == FLOP_COL_CHANNEL || (h->c[j].kind ==
		    FLOP_COL_IGNORED && h->c[j].ignored == FLOP_IGN_SPECTRAL))
			colour = 1;
	}
	*unread = named - known;
	return colour && known >= 2 && 2 * known >= named ? known : 0;
}

static int
set_col(struct reader *rd, int *col, int j, char **f)
{
	if (*col >= 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"duplicate column '%s' (also column '%s')", f[j], f[*col]);
	*col = j;
	return ERR_OK;
}

/* The white of a channel column: the same in every one. */
static int
check_white(struct reader *rd, const char *white, const char *name,
	int *white_col, struct header *h, int j)
{
	flop_set *set = rd->set;

	if (white[0] == '\0')
		return ERR_OK;
	if (*white_col >= 0 && strcmp(h->c[*white_col].white, white) != 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"column '%s' is for white %s, column '%s' for %s", name, white,
			h->f[*white_col], h->c[*white_col].white);
	if (*white_col < 0 && set->white[0] != '\0' &&
	    strcmp(set->white, white) != 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"column '%s' is for white %s, %s:%ld for %s", name, white,
			set->white_file, set->white_line, set->white);
	if (*white_col < 0)
		*white_col = j;
	return ERR_OK;
}

static int
same_geom(const flop_col_geom *a, const flop_col_geom *b)
{
	return a->has_illum == b->has_illum &&
		(!a->has_illum || fabs(a->illum - b->illum) <= ANGLE_TOL) &&
		fabs(a->aspec - b->aspec) <= ANGLE_TOL;
}

static void
geom_label(const flop_col_geom *g, char *out, size_t size)
{
	if (g->has_illum)
		snprintf(out, size, "%gas%g", g->illum, g->aspec);
	else
		snprintf(out, size, "as%g", g->aspec);
}

/* Add column j of a wide header to its geometry. */
static int
wide_column(struct reader *rd, struct header *h, int j)
{
	const flop_column *c = &h->c[j];
	int m, skip = 0;

	if (c->geom.az != 0.0) {
		char label[64];

		geom_label(&c->geom, label, sizeof label);
		snprintf(label + strlen(label), sizeof label - strlen(label),
			"az%g", c->geom.az);
		return out_of_plane(rd, label, &skip);
	}
	for (m = 0; m < rd->ngeoms && !same_geom(&rd->geoms[m].g, &c->geom); m++)
		;
	if (m == rd->ngeoms) {
		struct wide_geom *g = &rd->geoms[rd->ngeoms++];
		int k;

		g->g = c->geom;
		for (k = 0; k < CH_N; k++)
			g->col[k] = -1;
	}
	if (rd->geoms[m].col[c->channel] >= 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"duplicate column '%s' (also column '%s')", h->f[j],
			h->f[rd->geoms[m].col[c->channel]]);
	rd->geoms[m].col[c->channel] = j;
	return ERR_OK;
}

/* Which of L*a*b* and L*C*h° a set of channel columns gives. */
static int
channels_complete(struct reader *rd, const int col[CH_N], const char *where,
	int *lch, int *ignored_ch)
{
	int k;

	if (col[FLOP_CH_L] < 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"%sno L* column", where);
	if (col[FLOP_CH_A] >= 0 && col[FLOP_CH_B] >= 0) {
		*lch = 0;
		*ignored_ch += (col[FLOP_CH_C] >= 0) + (col[FLOP_CH_H] >= 0);
		return ERR_OK;
	}
	if (col[FLOP_CH_C] >= 0 && col[FLOP_CH_H] >= 0) {
		*lch = 1;
		*ignored_ch += (col[FLOP_CH_A] >= 0) + (col[FLOP_CH_B] >= 0);
		return ERR_OK;
	}
	k = col[FLOP_CH_A] >= 0 ? FLOP_CH_B : col[FLOP_CH_B] >= 0 ? FLOP_CH_A
		: col[FLOP_CH_C] >= 0 ? FLOP_CH_H : col[FLOP_CH_H] >= 0 ? FLOP_CH_C
		: FLOP_CH_A;
	return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line, "%sno %s column",
		where, flop_column_channel_name((enum flop_col_channel)k));
}

/* Notes for the columns a header ignores: one a kind. */
static int
note_ignored(struct reader *rd, struct header *h, int spectral_only)
{
	int kind, j, rc;

	for (kind = -1; kind < FLOP_IGN_COUNT; kind++) {
		char names[256] = "";
		int count = 0;
		double wlo = 1e9, whi = -1e9;

		for (j = 0; j < h->n; j++) {
			const flop_column *c = &h->c[j];

			if (kind < 0 ? c->kind != FLOP_COL_UNKNOWN || j == rd->c_sample
			    : c->kind != FLOP_COL_IGNORED || (int)c->ignored != kind)
				continue;
			if (count < NOTE_NAMES) {
				size_t len = strlen(names);

				snprintf(names + len, sizeof names - len, "%s'%s'",
					count ? ", " : "", h->f[j]);
			}
			count++;
			wlo = fmin(wlo, c->wavelength);
			whi = fmax(whi, c->wavelength);
		}
		if (count == 0 || (kind == FLOP_IGN_SPECTRAL && spectral_only))
			continue;
		if (kind == FLOP_IGN_SPECTRAL)
			rc = note(rd, rd->line, "ignored %d spectral column%s (%g to "
				"%g nm): L*a*b* are read", count, count == 1 ? "" : "s",
				wlo, whi);
		else
			rc = note(rd, rd->line, "ignored %d column%s of %s: %s%s",
				count, count == 1 ? "" : "s", kind < 0 ? "unknown kinds"
				: flop_column_ignored_name((enum flop_col_ignored)kind),
				names, count > NOTE_NAMES ? ", ..." : "");
		if (rc != ERR_OK)
			return rc;
	}
	return ERR_OK;
}

/* Interpret a header (or the names given for a headerless table). */
static int
interpret_header(struct reader *rd, struct header *h)
{
	int j, k, rc = ERR_OK, white_col = -1, ignored_ch = 0, nwide = 0;
	int nlong = 0, spectral = 0, bare_geom = 0, explicit_other = 0;
	int c_long[CH_N];

	rd->c_sample = rd->c_illum = rd->c_aspec = rd->c_geom = -1;
	for (k = 0; k < CH_N; k++)
		c_long[k] = -1;
	rd->geoms = calloc((size_t)h->n, sizeof *rd->geoms);
	if (rd->geoms == NULL)
		return err_set(rd->e, ERR_NOMEM, "out of memory");
	rd->nfields = h->n;
	for (j = 0; j < h->n && rc == ERR_OK; j++) {
		const flop_column *c = &h->c[j];

		switch (c->kind) {
		case FLOP_COL_SAMPLE:
			rc = set_col(rd, &rd->c_sample, j, h->f);
			break;
		case FLOP_COL_GEOMETRY:
			rc = set_col(rd, &rd->c_geom, j, h->f);
			break;
		case FLOP_COL_ILLUM:
			rc = set_col(rd, &rd->c_illum, j, h->f);
			break;
		case FLOP_COL_ASPEC:
			rc = set_col(rd, &rd->c_aspec, j, h->f);
			break;
		case FLOP_COL_CHANNEL:
			if ((rc = check_white(rd, c->white, h->f[j], &white_col, h, j))
			    != ERR_OK)
				break;
			if (c->has_geom) {
				nwide++;
				rc = wide_column(rd, h, j);
			} else {
				nlong++;
				rc = set_col(rd, &c_long[c->channel], j, h->f);
			}
			break;
		case FLOP_COL_BAD:
			rc = err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"column '%s': cannot interpret it (%s)", h->f[j], c->why);
			break;
		case FLOP_COL_IGNORED:
			spectral += c->ignored == FLOP_IGN_SPECTRAL;
			break;
		case FLOP_COL_UNKNOWN:
			break;
		}
	}
	if (rc != ERR_OK)
		return rc;
	if (nwide == 0 && nlong == 0) {
		if (spectral > 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"only spectral columns (%d): spectral data is not read; "
				"export L*a*b* (or L*C*h) from the instrument", spectral);
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"no L* column");
	}
	if (nwide > 0 && nlong > 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"both channel columns with a geometry (e.g. 'L*15') and "
			"without one (e.g. 'L*')");
	if (rd->c_sample < 0) {
		/* an unnamed first column is the sample */
		if (h->c[0].kind != FLOP_COL_UNKNOWN)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"no sample column");
		rd->c_sample = 0;
	}
	if (nlong > 0) {
		rd->layout = LAYOUT_LONG;
		memcpy(rd->c_ch, c_long, sizeof rd->c_ch);
		if ((rc = channels_complete(rd, c_long, "", &rd->lch, &ignored_ch))
		    != ERR_OK)
			return rc;
		if (rd->c_geom >= 0 && rd->c_aspec >= 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"both a geometry column ('%s') and an aspecular one ('%s')",
				h->f[rd->c_geom], h->f[rd->c_aspec]);
		if (rd->c_geom < 0 && rd->c_aspec < 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"no aspecular (or geometry) column");
	} else {
		rd->layout = LAYOUT_WIDE;
		if (rd->c_geom >= 0 || rd->c_aspec >= 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"column '%s': a geometry column in a table whose channel "
				"columns have their geometry", h->f[rd->c_geom >= 0 ?
				rd->c_geom : rd->c_aspec]);
		if (rd->ngeoms == 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"header names no in-plane geometry");
		for (k = 0; k < rd->ngeoms; k++) {
			char where[80];
			struct wide_geom *g = &rd->geoms[k];

			geom_label(&g->g, where, sizeof where - 4);
			strcat(where, ": ");
			if ((rc = channels_complete(rd, g->col, where, &g->lch,
			    &ignored_ch)) != ERR_OK)
				return rc;
			if (!g->g.has_illum)
				bare_geom = 1;
			else if (fabs(g->g.illum - DEFAULT_ILLUM) > ANGLE_TOL)
				explicit_other = 1;
		}
		if (bare_geom && explicit_other && rd->c_illum < 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"geometries without an illumination angle beside ones "
				"with another than 45: name it (e.g. 45as15) or add an "
				"illumination column");
	}
	if (white_col >= 0 && rd->set->white[0] == '\0') {
		snprintf(rd->set->white, sizeof rd->set->white, "%s",
			h->c[white_col].white);
		snprintf(rd->set->white_file, sizeof rd->set->white_file, "%s",
			rd->file);
		rd->set->white_line = rd->line;
	}
	if (ignored_ch > 0 && (rc = note(rd, rd->line, "ignored %d C*/h "
	    "column%s: a*, b* are read", ignored_ch, ignored_ch == 1 ? "" : "s"))
	    != ERR_OK)
		return rc;
	return note_ignored(rd, h, 0);
}

/* ---- rows ------------------------------------------------------------------------- */

/* Channel values of a reading: 0 read, 1 all empty (skip), or an error. */
static int
read_channels(struct reader *rd, char **f, const int col[CH_N], int lch,
	const char *where, double lab[3])
{
	static const double lo[CH_N] = { 0, -1000, -1000, 0, -360 };
	static const double hi[CH_N] = { 1000, 1000, 1000, 1000, 720 };
	const int use[3] = { FLOP_CH_L, lch ? FLOP_CH_C : FLOP_CH_A,
		lch ? FLOP_CH_H : FLOP_CH_B };
	double v[3];
	int k, rc;

	if (f[col[use[0]]][0] == '\0' && f[col[use[1]]][0] == '\0' &&
	    f[col[use[2]]][0] == '\0') {
		if (rd->empty++ == 0)
			rd->empty_line = rd->line;
		return 1;
	}
	for (k = 0; k < 3; k++)
		if ((rc = cell(rd, f, col[use[k]],
		    flop_column_channel_name((enum flop_col_channel)use[k]),
		    lo[use[k]], hi[use[k]], &v[k])) != ERR_OK) {
			if (where[0] != '\0')
				err_prefix(rd->e, "%s", where);
			return rc;
		}
	lab[0] = v[0];
	if (lch)
		flop_lch_to_lab(v[1], v[2], &lab[1], &lab[2]);
	else
		lab[1] = v[1], lab[2] = v[2];
	return 0;
}

/* The row's illumination for a geometry that may not say. */
static int
row_illum(struct reader *rd, char **f, const flop_col_geom *g, double *illum)
{
	double col;
	int rc;

	if (rd->c_illum >= 0 && f[rd->c_illum][0] != '\0') {
		if ((rc = cell(rd, f, rd->c_illum, "illumination angle", -360,
		    360, &col)) != ERR_OK)
			return rc;
		if (g->has_illum && fabs(col - g->illum) > ANGLE_TOL)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"illumination %g in the geometry, %g in the illumination "
				"column", g->illum, col);
		*illum = col;
		return ERR_OK;
	}
	if (g->has_illum) {
		*illum = g->illum;
		return ERR_OK;
	}
	if (rd->illum_defaulted++ == 0)
		rd->illum_default_line = rd->line;
	*illum = DEFAULT_ILLUM;
	return ERR_OK;
}

static int
long_row(struct reader *rd, char **f)
{
	flop_col_geom g;
	double illum, lab[3];
	int rc, skip = 0;

	if (rd->c_geom >= 0) {
		const char *t = f[rd->c_geom];

		if (flop_column_geometry(t, strlen(t), &g) != 0)
			return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
				"unknown geometry label '%s'", t);
		if (g.az != 0.0)   /* refused, or skipped without a reading */
			return out_of_plane(rd, t, &skip);
	} else {
		const char *t = f[rd->c_aspec];

		/* an angle, or a label such as as15 */
		memset(&g, 0, sizeof g);
		if ((rc = alone(rd, f, rd->c_aspec, "aspecular angle")) != ERR_OK ||
		    (flop_column_geometry(t, strlen(t), &g) != 0 &&
		    (rc = number(rd, t, "aspecular angle", -360, 360, &g.aspec))
		    != ERR_OK))
			return rc;
		if (g.az != 0.0)
			return out_of_plane(rd, t, &skip);
	}
	if ((rc = read_channels(rd, f, rd->c_ch, rd->lch, "", lab)) != 0)
		return rc > 0 ? ERR_OK : rc;
	if ((rc = row_illum(rd, f, &g, &illum)) != ERR_OK)
		return rc;
	return add_reading(rd, f[rd->c_sample], illum, g.aspec, lab);
}

static int
wide_row(struct reader *rd, char **f)
{
	int m, rc;

	for (m = 0; m < rd->ngeoms; m++) {
		const struct wide_geom *g = &rd->geoms[m];
		char where[64];
		double lab[3], illum;

		geom_label(&g->g, where, sizeof where);
		if ((rc = read_channels(rd, f, g->col, g->lch, where, lab)) > 0)
			continue;
		if (rc != ERR_OK)
			return rc;
		if ((rc = row_illum(rd, f, &g->g, &illum)) != ERR_OK ||
		    (rc = add_reading(rd, f[rd->c_sample], illum, g->g.aspec, lab))
		    != ERR_OK)
			return rc;
	}
	return ERR_OK;
}

/* ---- the end of a file ------------------------------------------------------------ */

static int
cmp_reading(const void *a, const void *b)
{
	double x = ((const flop_reading *)a)->aspecular;
	double y = ((const flop_reading *)b)->aspecular;

	return (x > y) - (x < y);
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Negative aspecular angles: kept, not fitted; say which. */
static int
note_negative(struct reader *rd)
{
	double ang[8];
	int i, j, k, na = 0, count = 0;
	char list[128] = "";

	for (i = rd->first; i < rd->set->n; i++)
		for (j = 0; j < rd->set->s[i].n; j++) {
			double a = rd->set->s[i].r[j].aspecular;

			if (a >= 0)
				continue;
			count++;
			for (k = 0; k < na && fabs(ang[k] - a) > ANGLE_TOL; k++)
				;
			if (k == na && na < 8)
				ang[na++] = a;
		}
	if (count == 0)
		return ERR_OK;
	qsort(ang, (size_t)na, sizeof ang[0], cmp_double);
	for (k = 0; k < na; k++) {
		size_t len = strlen(list);

		snprintf(list + len, sizeof list - len, "%s%g", k ? ", " : "", ang[k]);
	}
	return note(rd, rd->header_line, "%d reading%s at negative aspecular "
		"angles (%s) kept for tables, not fitted: the BRDF sees only the "
		"unsigned aspect angle", count, count == 1 ? "" : "s", list);
}

/* Sort and check every sample of the file; name panels read at two
 * illuminations after both. */
static int
finish(struct reader *rd)
{
	flop_set *set = rd->set;
	int i, j, rc;

	if (rd->layout == LAYOUT_NONE)
		return err_set_at(rd->e, ERR_INPUT, rd->file,
			rd->line > 0 ? rd->line : 1, rd->preamble > 0 ?
			"no header line (one naming L*, a*, b* columns)" :
			"no readings");
	if (set->n == rd->first)
		return err_set_at(rd->e, ERR_INPUT, rd->file,
			rd->line > 0 ? rd->line : 1, "no readings after the header");
	if (rd->illum_defaulted > 0)
		for (i = rd->first; i < set->n; i++)
			if (fabs(set->s[i].illumination - DEFAULT_ILLUM) > ANGLE_TOL)
				return err_set_at(rd->e, ERR_INPUT, rd->file,
					rd->illum_default_line, "geometry without an "
					"illumination angle, and the table has readings at %g "
					"degree illumination (line %ld): name it (e.g. 45as15) "
					"or add an illumination column",
					set->s[i].illumination, set->s[i].line);
	for (i = rd->first; i < set->n; i++) {
		flop_sample *s = &set->s[i];

		if (s->n < 3)
			return err_set_at(rd->e, ERR_INPUT, rd->file, s->line,
				"sample '%s' has %d aspecular angle%s at %g degree "
				"illumination, at least 3 are needed", s->name, s->n,
				s->n == 1 ? "" : "s", s->illumination);
		qsort(s->r, (size_t)s->n, sizeof s->r[0], cmp_reading);
		for (j = rd->first; j < set->n; j++)
			if (j != i && strcmp(set->s[j].panel, s->panel) == 0)
				snprintf(s->name, sizeof s->name, "%s @%g", s->panel,
					s->illumination);
	}
	if (rd->preamble > 0 && (rc = note(rd, 1, "skipped %d line%s before the "
	    "header ('%s'%s)", rd->preamble, rd->preamble == 1 ? "" : "s",
	    rd->preamble_text, rd->preamble > 1 ? ", ..." : "")) != ERR_OK)
		return rc;
	if (rd->illum_defaulted > 0 && (rc = note(rd, rd->illum_default_line,
	    "%d reading%s without an illumination angle taken at 45 degrees",
	    rd->illum_defaulted, rd->illum_defaulted == 1 ? "" : "s")) != ERR_OK)
		return rc;
	if (rd->empty > 0 && (rc = note(rd, rd->empty_line, "skipped %d "
	    "reading%s with every channel empty", rd->empty, rd->empty == 1 ? ""
	    : "s")) != ERR_OK)
		return rc;
	if ((rc = note_negative(rd)) != ERR_OK || rd->off_plane == 0)
		return rc;
	return note(rd, rd->off_plane_line, "warning: skipped %d out-of-plane "
		"geometr%s ('%s' first)", rd->off_plane, rd->off_plane == 1 ? "y" :
		"ies", rd->off_plane_label);
}

/* ---- lines ------------------------------------------------------------------------ */

/* Split a copy of text at delim into h (fields point into buf). */
static int
split_copy(const char *text, char delim, char *buf, size_t size,
	struct header *h)
{
	const char *why;

	snprintf(buf, size, "%s", text);
	return flop_text_split(buf, delim, h->f, NULL, FLOP_TEXT_MAX_FIELDS, &h->n,
		&why);
}

/* A line before the header: the header (interpreted: *kind 1), a preamble
 * line (0), or readings: refused without named columns, else *kind 2. */
static int
before_header(struct reader *rd, const char *text, struct header *h,
	char *buf, size_t size, int *kind)
{
	int d, best = -1, best_score = 0, best_unread = 0, numeric = 0, j;

	*kind = 0;
	for (d = 0; d < (int)sizeof flop_text_delimiters; d++) {
		char delim = flop_text_delimiters[d];
		int score, unread, nnum = 0;

		if (rd->delim_fixed && delim != rd->delim)
			continue;
		if (split_copy(text, delim, buf, size, h) != 0)
			continue;
		for (j = 0; j < h->n; j++)
			nnum += looks_numeric(h->f[j], delim);
		if (nnum >= 2 && 2 * nnum >= h->n)
			numeric = 1;
		/* the split that leaves fewest names unread, then reads most
		 * ("Sample name<TAB>L* (D65/10)" split at blanks reads more) */
		if ((score = header_score(h, &unread)) > 0 && (best < 0 ||
		    unread < best_unread || (unread == best_unread &&
		    score > best_score))) {
			best_score = score;
			best_unread = unread;
			best = d;
		}
	}
	if (best >= 0 && rd->columns != NULL)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"the table has a header line; columns are named only for a "
			"table without one");
	if (best >= 0) {
		rd->delim = flop_text_delimiters[best];
		split_copy(text, rd->delim, buf, size, h);
		classify(h);
		rd->header_line = rd->line;
		*kind = 1;
		return interpret_header(rd, h);
	}
	if (rd->columns != NULL) {
		*kind = 2;
		return ERR_OK;
	}
	if (numeric)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"readings without a header line: a table without one is "
			"read only when its columns are named, since L*a*b* and "
			"L*C*h readings look alike");
	if (rd->preamble++ == 0)
		snprintf(rd->preamble_text, sizeof rd->preamble_text, "%.*s",
			(int)sizeof rd->preamble_text - 1, text);
	if (rd->preamble > MAX_PREAMBLE)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"no header line in the first %d lines", MAX_PREAMBLE);
	return ERR_OK;
}

/* The first line of a table whose columns are named: the delimiter is the
 * one that splits it into as many fields as there are names. */
static int
named_columns(struct reader *rd, const char *text, struct header *h,
	char *buf, size_t size)
{
	char *names;
	const char *why;
	int d, nnames, rc;

	if ((names = strdup(rd->columns)) == NULL)
		return err_set(rd->e, ERR_NOMEM, "out of memory");
	if (flop_text_split(names, ',', h->f, NULL, FLOP_TEXT_MAX_FIELDS, &h->n, &why)
	    != 0) {
		free(names);
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"column names: %s", why);
	}
	nnames = h->n;
	for (d = 0; d < (int)sizeof flop_text_delimiters; d++) {
		struct header t = { h->f + nnames, 0, NULL };

		if (rd->delim_fixed && flop_text_delimiters[d] != rd->delim)
			continue;
		if (nnames < FLOP_TEXT_MAX_FIELDS / 2 &&
		    split_copy(text, flop_text_delimiters[d], buf, size, &t) == 0 &&
		    t.n == nnames)
			break;
	}
	if (d == (int)sizeof flop_text_delimiters) {
		free(names);
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"%d columns are named, and no delimiter splits this line "
			"into as many fields", nnames);
	}
	rd->delim = flop_text_delimiters[d];
	classify(h);
	rd->header_line = rd->line;
	if ((rc = interpret_header(rd, h)) != ERR_OK)
		err_prefix(rd->e, "column names");
	free(names);
	return rc;
}

void
flop_set_init(flop_set *set)
{
	memset(set, 0, sizeof *set);
}

void
flop_set_free(flop_set *set)
{
	drop_notes(set, 0);
	free(set->notes);
	free(set->s);
	flop_set_init(set);
}

/* One line of the table (text without its line end). */
static int
one_line(struct reader *rd, char *text, struct header *h, char *buf,
	size_t size)
{
	const char *why;
	int n, kind, rc;

	if (rd->line == 1 && strncmp(text, "\xef\xbb\xbf", 3) == 0)
		text += 3;
	if (rd->line == 1 && flop_text_sep_line(text, &rd->delim)) {
		rd->delim_fixed = 1;
		return ERR_OK;
	}
	if (flop_text_is_blank(text) || flop_text_is_comment(text))
		return ERR_OK;
	if (rd->layout == LAYOUT_NONE) {
		if ((rc = before_header(rd, text, h, buf, size, &kind)) != ERR_OK ||
		    kind != 2)
			return rc;
		if ((rc = named_columns(rd, text, h, buf, size)) != ERR_OK)
			return rc;
	}
	if (flop_text_split(text, rd->delim, h->f, rd->pad, FLOP_TEXT_MAX_FIELDS, &n,
	    &why) != 0)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line, "%s", why);
	if (n == 0)
		return ERR_OK;
	if (n > rd->nfields)
		return err_set_at(rd->e, ERR_INPUT, rd->file, rd->line,
			"expected %d fields, found %d", rd->nfields, n);
	/* missing fields at the end are empty */
	for (; n < rd->nfields; n++) {
		h->f[n] = text + strlen(text);
		rd->pad[n] = 0;
	}
	return rd->layout == LAYOUT_WIDE ? wide_row(rd, h->f) : long_row(rd, h->f);
}

int
flop_read_columns(FILE *fp, const char *file, int flags, const char *columns,
	flop_set *set, err_rec *e)
{
	struct reader rd;
	struct header h;
	flop_set before = *set;
	char *line = NULL, *buf = NULL;
	size_t cap = 0, bufsize = 0;
	ssize_t len;
	int rc = ERR_OK, first_note = set->nnotes;

	memset(&rd, 0, sizeof rd);
	rd.file = file;
	rd.flags = flags;
	rd.columns = columns;
	rd.set = set;
	rd.first = set->n;
	rd.e = e;
	rd.delim = ',';
	rd.layout = LAYOUT_NONE;
	h.f = malloc(FLOP_TEXT_MAX_FIELDS * sizeof *h.f);
	h.c = malloc(FLOP_TEXT_MAX_FIELDS * sizeof *h.c);
	if (h.f == NULL || h.c == NULL)
		rc = err_set(e, ERR_NOMEM, "out of memory");
	while (rc == ERR_OK && (len = getline(&line, &cap, fp)) >= 0) {
		rd.line++;
		if ((size_t)len != strlen(line)) {
			rc = err_set_at(e, ERR_INPUT, file, rd.line,
				"NUL byte in text");
			break;
		}
		while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'))
			line[--len] = '\0';
		if (bufsize < (size_t)len + 1 || buf == NULL) {
			char *grown = realloc(buf, (size_t)len + 1);

			if (grown == NULL) {
				rc = err_set(e, ERR_NOMEM, "out of memory");
				break;
			}
			buf = grown;
			bufsize = (size_t)len + 1;
		}
		rc = one_line(&rd, line, &h, buf, bufsize);
	}
	if (rc == ERR_OK && ferror(fp))
		rc = err_set_errno(e, "cannot read", file);
	if (rc == ERR_OK)
		rc = finish(&rd);
	free(line);
	free(buf);
	free(h.f);
	free(h.c);
	free(rd.geoms);
	if (rc != ERR_OK) {
		/* leave the set as it was, keeping its (grown) arrays */
		drop_notes(set, first_note);
		before.s = set->s;
		before.cap = set->cap;
		before.notes = set->notes;
		*set = before;
	}
	return rc;
}

int
flop_read(FILE *fp, const char *file, int flags, flop_set *set, err_rec *e)
{
	return flop_read_columns(fp, file, flags, NULL, set, e);
}

int
flop_read_path(const char *path, int flags, const char *columns,
	flop_set *set, err_rec *e)
{
	int is_stdin = strcmp(path, "-") == 0, rc;
	FILE *fp = is_stdin ? stdin : fopen(path, "r");

	if (fp == NULL)
		return err_set_errno(e, "cannot open", path);
	rc = flop_read_columns(fp, is_stdin ? "standard input" : path, flags,
		columns, set, e);
	if (!is_stdin)
		fclose(fp);
	return rc;
}

int
flop_geometry(const char *label, double *illumination, double *aspecular,
	double *azimuth)
{
	flop_col_geom g;

	if (flop_column_geometry(label, strlen(label), &g) != 0 || !g.has_illum)
		return ERR_INPUT;
	*illumination = g.illum;
	*aspecular = g.aspec;
	*azimuth = g.az;
	return ERR_OK;
}
