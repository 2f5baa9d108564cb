/* What the column names of a multi-angle export mean (see flop_column_int.h). */
#include "flop_column_int.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- angles and geometries ----------------------------------------------------- */

/* A degree sign at s: U+00B0 (°), U+00BA (º, often typed for it), U+02DA (˚).
 * Bytes used, 0 if none. */
static size_t
degree_sign(const char *s, size_t len)
{
	const unsigned char *u = (const unsigned char *)s;

	if (len >= 2 && ((u[0] == 0xc2 && (u[1] == 0xb0 || u[1] == 0xba)) ||
	    (u[0] == 0xcb && u[1] == 0x9a)))
		return 2;
	return 0;
}

/* A minus sign at s: '-' or U+2212.  Bytes used, 0 if none. */
static size_t
minus_sign(const char *s, size_t len)
{
	const unsigned char *u = (const unsigned char *)s;

	if (len >= 1 && s[0] == '-')
		return 1;
	if (len >= 3 && u[0] == 0xe2 && u[1] == 0x88 && u[2] == 0x92)
		return 3;
	return 0;
}

/* Unsigned decimal "15" or "15.5", then an optional degree sign.  Bytes
 * used, 0 if none. */
static size_t
scan_unsigned(const char *s, size_t len, double *v)
{
	size_t n = 0;
	char buf[64];

	while (n < len && isdigit((unsigned char)s[n]))
		n++;
	if (n == 0)
		return 0;
	if (n + 1 < len && s[n] == '.' && isdigit((unsigned char)s[n + 1])) {
		n++;
		while (n < len && isdigit((unsigned char)s[n]))
			n++;
	}
	if (n >= sizeof buf)
		return 0;
	memcpy(buf, s, n);
	buf[n] = '\0';
	*v = strtod(buf, NULL);
	return n + degree_sign(s + n, len - n);
}

/* A sign: '-', U+2212, '+' or "minus" (case ignored); *sign -1 or 1. */
static size_t
scan_sign(const char *s, size_t len, double *sign)
{
	size_t n;

	*sign = 1.0;
	if ((n = minus_sign(s, len)) > 0) {
		*sign = -1.0;
		return n;
	}
	if (len >= 1 && s[0] == '+')
		return 1;
	if (len >= 5 && strncasecmp(s, "minus", 5) == 0) {
		*sign = -1.0;
		return 5;
	}
	return 0;
}

static int
starts_as(const char *s, size_t len)
{
	return len >= 2 && (s[0] == 'a' || s[0] == 'A') &&
		(s[1] == 's' || s[1] == 'S');
}

/*
 * A geometry at s: [illum[°]]as[sign]aspec[°][az azimuth[°]], or a bare
 * signed angle.  Bytes used, 0 if none.
 */
static size_t
scan_geometry(const char *s, size_t len, flop_col_geom *g)
{
	size_t i = 0, n;
	double v, sign;

	memset(g, 0, sizeof *g);
	n = scan_unsigned(s, len, &v);
	if (n > 0 && starts_as(s + n, len - n))
		i = n + 2;
	else if (n == 0 && starts_as(s, len))
		i = 2;
	if (i > 0) {
		size_t k = i + scan_sign(s + i, len - i, &sign), m;
		double a;

		if ((m = scan_unsigned(s + k, len - k, &a)) > 0) {
			g->has_illum = n > 0;
			g->illum = n > 0 ? v : 0.0;
			g->aspec = sign * a;
			i = k + m;
			if (len - i >= 3 && strncasecmp(s + i, "az", 2) == 0 &&
			    isdigit((unsigned char)s[i + 2])) {
				i += 2;
				i += scan_unsigned(s + i, len - i, &g->az);
			}
			return i;
		}
		/* "45as" with no angle after it: the 45 alone, below */
	}
	/* a bare angle */
	i = scan_sign(s, len, &sign);
	if (i == 5)     /* "minus15" alone is not a label */
		return 0;
	if ((n = scan_unsigned(s + i, len - i, &v)) == 0)
		return 0;
	g->aspec = sign * v;
	return i + n;
}

int
flop_column_geometry(const char *s, size_t len, flop_col_geom *g)
{
	while (len > 0 && (s[0] == ' ' || s[0] == '\t'))
		s++, len--;
	while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
		len--;
	if (len == 0 || scan_geometry(s, len, g) != len)
		return -1;
	return 0;
}

/* ---- whites: D65/10, D65-10, D50/2°, F11/10, A/2, or D65 alone ---------------- */

static int
word_char(unsigned char c)
{
	return isalnum(c) || c == '*' || c >= 0x80;
}

static size_t
scan_white(const char *s, size_t len, char *out, size_t size)
{
	size_t i = 0, k;
	char ill[8], obs[4];

	if (len >= 3 && (s[0] == 'D' || s[0] == 'd') &&
	    isdigit((unsigned char)s[1]) && isdigit((unsigned char)s[2]))
		i = 3;
	else if (len >= 2 && (s[0] == 'F' || s[0] == 'f') &&
	    isdigit((unsigned char)s[1]))
		i = 2 + (len >= 3 && isdigit((unsigned char)s[2]));
	else if (len >= 1 && strchr("AaCc", s[0]) != NULL)
		i = 1;
	else
		return 0;
	for (k = 0; k < i; k++)
		ill[k] = (char)tolower((unsigned char)s[k]);
	ill[i] = '\0';
	/* A and C take only '/': "a-10" is a* at -10 */
	if (i < len && (s[i] == '/' || (s[i] == '-' && ill[0] != 'a' &&
	    ill[0] != 'c'))) {
		size_t j = i + 1, m;

		if (j + 2 <= len && s[j] == '1' && s[j + 1] == '0')
			m = 2;
		else if (j < len && s[j] == '2')
			m = 1;
		else
			return 0;
		memcpy(obs, s + j, m);
		obs[m] = '\0';
		j += m;
		j += degree_sign(s + j, len - j);
		if (j < len && word_char((unsigned char)s[j]))
			return 0;
		snprintf(out, size, "%s/%s", ill, obs);
		return j;
	}
	/* an illuminant alone: only a D series one, and not part of a word */
	if (ill[0] != 'd' || (i < len && word_char((unsigned char)s[i])))
		return 0;
	snprintf(out, size, "%s", ill);
	return i;
}

/* ---- words ----------------------------------------------------------------------- */

static int
in_list(const char *w, const char *const *list)
{
	for (; *list != NULL; list++)
		if (strcmp(w, *list) == 0)
			return 1;
	return 0;
}

static const char *const w_sample[] = { "sample", "name", "id", "specimen",
	"panel", "sample name", "sample id", "samplename", "sampleid", "sample no",
	"specimen name", "panel name", "panel id", "label", "sample label",
	"probe", "object", NULL };
static const char *const w_geometry[] = { "geometry", "geom", "angle",
	"geometry label", "measurement geometry", "geometry name", "angles", NULL };
static const char *const w_illum[] = { "illumination", "illum", "incidence",
	"illumination angle", "illumination deg", "illum deg", "incidence angle",
	"illumination angle deg", "incidence deg", NULL };
static const char *const w_aspec[] = { "aspecular", "aspec", "as", "gamma",
	"aspecular angle", "aspecular deg", "aspec deg", "aspecular angle deg",
	NULL };
static const char *const w_channel[FLOP_CH_COUNT][6] = {
	{ "l", "lightness", NULL },
	{ "a", NULL },
	{ "b", NULL },
	{ "c", "cab", "c ab", "chroma", NULL },
	{ "h", "hab", "h ab", "hue", "hue angle", NULL },
};
static const char *const w_ignored[FLOP_IGN_COUNT][16] = {
	[FLOP_IGN_RGB] = { "r", "rgb", "srgb", "red", "green", "blue",
		"display rgb", NULL },
	[FLOP_IGN_DATE] = { "date", "time", "date time", "datetime", "timestamp",
		"measured", "measurement date", "measurement time", "date and time",
		NULL },
	[FLOP_IGN_SPARKLE] = { "sa", "si", "g", "sg", "sparkle", "sparkle area",
		"sparkle intensity", "sparkle grade", "graininess", "s a", "s i",
		"s g", NULL },
	[FLOP_IGN_COMMENT] = { "comment", "comments", "note", "notes", "remark",
		"remarks", "description", "memo", NULL },
	[FLOP_IGN_INSTRUMENT] = { "serial", "serial number", "serial no", "sn",
		"s n", "instrument", "instrument serial", "device", "device serial",
		"instrument id", "meter", "model", "instrument serial number", NULL },
	[FLOP_IGN_FLOP_INDEX] = { "fi", "flop index", "flop", "flopindex", NULL },
};

/* dE, dE*ab, dE cmc, dL*, da*, delta E ...: differences to a standard. */
static int
is_difference(const char *w)
{
	const char *rest;
	int ch;

	if (strncmp(w, "delta ", 6) == 0)
		rest = w + 6;
	else if (w[0] == 'd')
		rest = w + 1;
	else
		return 0;
	while (*rest == ' ')
		rest++;
	if (rest[0] == 'e' && strlen(rest) <= 6)
		return 1;
	for (ch = 0; ch < FLOP_CH_COUNT; ch++)
		if (in_list(rest, w_channel[ch]))
			return 1;
	return 0;
}

/* ---- a column name --------------------------------------------------------------- */

void
flop_column_parse(const char *name, flop_column *c)
{
	size_t len = strlen(name), i = 0, wl = 0;
	char word[64];
	int ngeom = 0, toolong = 0, ch;
	flop_col_geom geom[2];

	memset(c, 0, sizeof *c);
	word[0] = '\0';
	while (i < len) {
		const unsigned char u = (unsigned char)name[i];
		int boundary = i == 0 || !word_char((unsigned char)name[i - 1]);
		size_t n;

		if (boundary && (n = scan_white(name + i, len - i, c->white,
		    sizeof c->white)) > 0) {
			i += n;
			continue;
		}
		if ((isdigit(u) || minus_sign(name + i, len - i) > 0 || u == '+' ||
		    (starts_as(name + i, len - i) && (i + 2 == len ||
		    !isalpha((unsigned char)name[i + 2]) ||
		    strncasecmp(name + i + 2, "minus", 5) == 0))) &&
		    (n = scan_geometry(name + i, len - i, &geom[ngeom < 2 ?
		    ngeom : 1])) > 0) {
			ngeom++;
			i += n;
			continue;
		}
		if (isalpha(u) || u == '*' || (u >= 0x80 && degree_sign(name + i,
		    len - i) == 0 && minus_sign(name + i, len - i) == 0)) {
			/* a word: letters, '*', other UTF-8 text; Δ (U+0394) is d */
			size_t start = i;

			if (wl > 0 && wl < sizeof word - 1)
				word[wl++] = ' ';
			while (i < len) {
				const unsigned char v = (unsigned char)name[i];

				if (v == 0xce && i + 1 < len &&
				    (unsigned char)name[i + 1] == 0x94) {
					if (wl < sizeof word - 1)
						word[wl++] = 'd';
					else
						toolong = 1;
					i += 2;
				} else if (v == '*') {
					c->starred = 1;
					i++;
				} else if (isalpha(v) || (v >= 0x80 && degree_sign(name + i,
				    len - i) == 0 && minus_sign(name + i, len - i) == 0)) {
					/* "L*as15": a geometry starts inside the run */
					if (i > start && starts_as(name + i, len - i) &&
					    i + 2 < len &&
					    (isdigit((unsigned char)name[i + 2]) ||
					    name[i + 2] == '-' || name[i + 2] == '+'))
						break;
					if (wl < sizeof word - 1)
						word[wl++] = (char)tolower(v);
					else
						toolong = 1;
					i++;
				} else
					break;
			}
			word[wl] = '\0';
			continue;
		}
		/* a separator: blanks _ . : / ( ) [ ] | , and degree signs */
		i += degree_sign(name + i, len - i) > 0 ? 2 : 1;
	}
	while (wl > 0 && word[wl - 1] == ' ')
		word[--wl] = '\0';
	if (ngeom > 0) {
		c->has_geom = 1;
		c->geom = geom[0];
	}
	/* a wavelength: 400, 400nm, R400, 45as15_400nm */
	{
		const flop_col_geom *w = ngeom == 2 ? &geom[1] : ngeom == 1 &&
			!geom[0].has_illum ? &geom[0] : NULL;

		if (w != NULL && !w->has_illum && w->aspec >= 300 &&
		    w->aspec <= 830 && (wl == 0 || strcmp(word, "nm") == 0 ||
		    strcmp(word, "r nm") == 0 || strcmp(word, "r") == 0)) {
			c->kind = FLOP_COL_IGNORED;
			c->ignored = FLOP_IGN_SPECTRAL;
			c->wavelength = w->aspec;
			return;
		}
	}
	if (toolong || ngeom > 1) {
		c->kind = ngeom > 0 ? FLOP_COL_BAD : FLOP_COL_UNKNOWN;
		snprintf(c->why, sizeof c->why, "more than one geometry");
		return;
	}
	c->bare_rgb_letter = !c->starred && (strcmp(word, "r") == 0 ||
		strcmp(word, "g") == 0 || strcmp(word, "b") == 0);
	for (ch = 0; ch < FLOP_CH_COUNT; ch++)
		if (in_list(word, w_channel[ch])) {
			c->kind = FLOP_COL_CHANNEL;
			c->channel = (enum flop_col_channel)ch;
			return;
		}
	if (!c->has_geom) {
		if (in_list(word, w_sample))
			c->kind = FLOP_COL_SAMPLE;
		else if (in_list(word, w_geometry))
			c->kind = FLOP_COL_GEOMETRY;
		else if (in_list(word, w_illum))
			c->kind = FLOP_COL_ILLUM;
		else if (in_list(word, w_aspec))
			c->kind = FLOP_COL_ASPEC;
		if (c->kind != FLOP_COL_UNKNOWN)
			return;
	}
	for (ch = 0; ch < FLOP_IGN_COUNT; ch++)
		if (in_list(word, w_ignored[ch])) {
			c->kind = FLOP_COL_IGNORED;
			c->ignored = (enum flop_col_ignored)ch;
			return;
		}
	if (is_difference(word)) {
		c->kind = FLOP_COL_IGNORED;
		c->ignored = FLOP_IGN_DIFF;
		return;
	}
	if (c->has_geom || c->starred) {
		c->kind = FLOP_COL_BAD;
		snprintf(c->why, sizeof c->why, wl == 0 ? "a geometry without a "
			"quantity (L*, a*, b*, C*, h)" : "unknown quantity '%s'", word);
		return;
	}
	c->kind = FLOP_COL_UNKNOWN;
}

const char *
flop_column_channel_name(enum flop_col_channel ch)
{
	static const char *const names[FLOP_CH_COUNT] = { "L*", "a*", "b*", "C*",
		"h" };

	return names[ch];
}

const char *
flop_column_ignored_name(enum flop_col_ignored ig)
{
	static const char *const names[FLOP_IGN_COUNT] = {
		"display RGB values", "dates and times",
		"colour differences to a standard", "sparkle and graininess",
		"comments", "instrument details", "flop index (flopfit computes it)",
		"spectral reflectance (L*a*b* are read)",
	};

	return names[ig];
}
