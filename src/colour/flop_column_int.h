/*
 * flop_column_int.h -- what a column name of a multi-angle export means
 * (internal to src/colour; the grammar is described in flop.h).
 *
 * A name is read as up to four parts in any order: a quantity word
 * ("L*", "C*ab", "h°", "Name", "Date/Time", "dE", "Sa"), a geometry
 * ("45as-15", "45°as15°", "as15", "-15°", "15"), a white ("D65/10",
 * "(D50-2°)") and separators (blanks _ . : / ( ) [ ] |).
 */
#ifndef GONIO_FLOP_COLUMN_INT_H
#define GONIO_FLOP_COLUMN_INT_H

#include <stddef.h>

enum flop_col_kind {
	FLOP_COL_UNKNOWN = 0,   /* not interpreted (a note names it) */
	FLOP_COL_BAD,           /* looks like a reading, cannot be read: error */
	FLOP_COL_SAMPLE,
	FLOP_COL_GEOMETRY,      /* a geometry label (or an aspecular angle) a row */
	FLOP_COL_ILLUM,         /* illumination angle a row */
	FLOP_COL_ASPEC,         /* aspecular angle a row */
	FLOP_COL_CHANNEL,       /* L*, a*, b*, C*, h: see channel, has_geom */
	FLOP_COL_IGNORED        /* a known kind not needed: see ignored */
};

enum flop_col_channel { FLOP_CH_L = 0, FLOP_CH_A, FLOP_CH_B, FLOP_CH_C,
	FLOP_CH_H, FLOP_CH_COUNT };

enum flop_col_ignored {
	FLOP_IGN_RGB = 0,       /* display r, g, b */
	FLOP_IGN_DATE,
	FLOP_IGN_DIFF,          /* dE, dL*, ... against a standard */
	FLOP_IGN_SPARKLE,       /* Sa, Si, G */
	FLOP_IGN_COMMENT,
	FLOP_IGN_INSTRUMENT,
	FLOP_IGN_FLOP_INDEX,
	FLOP_IGN_SPECTRAL,      /* 400 .. 700 nm */
	FLOP_IGN_COUNT
};

/* A geometry: illumination (when given), aspecular and azimuth angles. */
typedef struct flop_col_geom {
	int has_illum;
	double illum, aspec, az;
} flop_col_geom;

typedef struct flop_column {
	enum flop_col_kind kind;
	enum flop_col_channel channel;
	int starred;            /* the word carried a '*' (L*, not L) */
	int bare_rgb_letter;    /* the word is exactly r, g or b */
	enum flop_col_ignored ignored;
	int has_geom;
	flop_col_geom geom;
	double wavelength;      /* FLOP_IGN_SPECTRAL */
	char white[16];         /* "d65/10", "d50" ("" when not given) */
	char why[96];           /* FLOP_COL_BAD: the reason */
} flop_column;

/* Interpret a column name (already unquoted and trimmed). */
void flop_column_parse(const char *name, flop_column *c);

/* A geometry label spanning all of s[0..len): "45as-15", "45°as15°",
 * "45asMinus15", "as15", "-15", "15°", "45as25az90".  0 when it is one. */
int flop_column_geometry(const char *s, size_t len, flop_col_geom *g);

/* "L*", "a*", ... for messages. */
const char *flop_column_channel_name(enum flop_col_channel ch);
/* "display RGB", "dates and times", ... for notes. */
const char *flop_column_ignored_name(enum flop_col_ignored ig);

#endif
