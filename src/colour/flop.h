/*
 * flop.h -- goniochromatic (effect) colour: multi-angle CIELAB readings,
 * interpolation against the aspecular angle, hold-out errors, the flop
 * index and the base-coat BRDF of metallic and pearlescent paint
 * (Westlund & Meyer 2001, §3-4).
 *
 * Angles are in degrees.  The aspecular angle gamma is measured in the
 * plane of incidence from the specular direction, positive toward the
 * illuminator: at 45° illumination, gamma = 110 puts the detector at 65°
 * on the source side, gamma = -15 at 60° on the far side.
 *
 * Input (flop_read).  Tables as instruments and spreadsheets export them.
 *
 *   Text.  A UTF-8 byte-order mark, CRLF line ends and Excel's "sep=X"
 *   first line are accepted.  A comment is a line whose first non-blank
 *   character is '#'; a '#' anywhere else is text (panel names hold it).
 *   Blank lines are skipped.  The delimiter is ',', ';', tab or runs of
 *   blanks: "sep=" names it, else it is the one that splits the header
 *   into recognised column names (with the most of them; ties in that
 *   order).  Fields may be quoted "..." ("" is a quote inside); blanks
 *   around fields are trimmed; empty fields at the end of a line are
 *   dropped and missing ones are empty.  With a delimiter other than ','
 *   numbers may have a decimal comma.
 *
 *   Header.  The first line whose fields are mostly recognised column
 *   names and include a colour channel; lines before it (an instrument's
 *   preamble) are skipped with a note, but a line that looks like
 *   readings before any header is refused: a table without a header is
 *   read only when its columns are named (flop_read_columns), because
 *   L*a*b* and L*C*h° readings look alike.  A column name is a quantity
 *   word, with optional geometry and white in any order, case ignored:
 *     sample:   Name, Sample, Sample name, ID, Specimen, Panel, ...
 *     geometry: Geometry, Geom, Angle (values are labels or angles)
 *     angles:   Illumination, Illum, Incidence; Aspecular, Aspec, As, Gamma
 *     channels: L* L a* a b* b, C* C*ab Chroma, h h° hab Hue; a '*' and a
 *               white "(D65/10)", "(D65-10)", " D65/10", "(D50/2°)" may
 *               decorate them: the white must be the same for every
 *               channel column and is kept in the set (flop_set.white).
 *   Columns of known kinds that are not needed are ignored with one note a
 *   kind: display r,g,b (bare r, g, b in that order; a bare b elsewhere is
 *   b*), Date/Time, dE, dL* and other differences, Sa/Si/G sparkle and
 *   graininess, comments, instrument serials, flop index, spectral
 *   columns (400, 400nm, R400, 45as15_400) when L*a*b* are present (a
 *   table of spectral columns only is refused: spectral data is not
 *   read).  An unknown word is ignored with a note naming it; a column
 *   that carries a geometry or a '*' but cannot be read is an error that
 *   names it.  Without a named sample column the first column is the
 *   sample when its name is not otherwise recognised.
 *
 *   Layouts.  Long: channel columns without a geometry, one reading a row,
 *   its geometry from a Geometry column (a label, or an aspecular angle)
 *   or an Aspecular column, its illumination from the label or an
 *   Illumination column (they must agree).  Wide: channel columns with a
 *   geometry ("L*15", "a* -15°", "L*_-15", "45°as-15° L*", "45as15_L",
 *   "L*45as15"), one sample a row; its other columns as in long tables.
 *   A reading needs L*, a*, b*, or L*, C*, h° (converted: a* = C* cos h,
 *   b* = C* sin h); when both are given a*, b* are read.  A reading whose
 *   channel fields are all empty is skipped with a note.
 *
 *   Illumination.  A geometry without one ("as15", "15", "L*15") takes
 *   the row's Illumination column, else 45°; that default is refused when
 *   the table names another illumination anywhere.
 *
 * Geometry labels, case ignored: [<illumination>[°]]as<aspecular>[°], the
 * aspecular angle signed with '-', U+2212, '+' or "minus": 45as15,
 * 45as-15, 45°as-15°, 45ºas15º, 45asMinus15, 15as80, 45as15.5, as15; a
 * bare signed angle (-15, 15°) where an angle is expected.  An azimuth
 * suffix az<angle> marks an out-of-plane geometry (MA98 style 45as25az90):
 * refused, or skipped with FLOP_READ_SKIP_OUT_OF_PLANE (the set counts
 * what it skipped, and a note of each read says it); az0 is in-plane.
 *
 * Samples.  Readings are grouped by panel name and illumination within one
 * file, in any order: both illuminations of one instrument (15° and 45°
 * on an MA-T12) are two samples of the panel, named "<panel> @<illum>"
 * (e.g. "Panel A @15") when the panel has more than one in its file.
 * Each needs at least 3 distinct aspecular angles with the detector above
 * the horizon (0 < illumination < 90).  Readings at negative aspecular
 * angles (toward the source) are kept, for tables, and noted: no fit uses
 * them (below).  Every error is reported with file:line.
 *
 * Notes.  What the reader skipped or assumed (preamble lines, ignored
 * columns, the 45° default, negative angles, empty readings) is kept in
 * the set as one-line "file:line: text" notes for the caller to show.
 *
 * Interpolants (flop_fit), per channel (L*, a*, b*):
 *
 *   FLOP_PCHIP    (the default) a shape-preserving piecewise cubic Hermite
 *                 interpolant in u = ln gamma (Fritsch & Carlson 1980, with
 *                 the slopes of Fritsch & Butland 1984: harmonic means inside,
 *                 a one-sided three-point formula at the ends, 0 where the
 *                 readings turn).  It passes through every fitted reading,
 *                 and between two neighbouring readings it stays between
 *                 them: monotone where the readings are, no overshoot.  Two
 *                 fitted angles give the straight line in ln gamma.
 *   FLOP_QUAD     Alman's quadratic c0 + c1 u + c2 u^2 in u = gamma, the
 *                 interpolant of Westlund & Meyer §3, with its hold (below).
 *   FLOP_LNGAMMA  the same quadratic in u = ln gamma.
 *
 * The quadratics are exact through 3 angles and least squares through
 * more.  Only angles gamma > 0 are fitted: ln gamma needs it, and the BRDF
 * below sees only the unsigned aspect angle, so a reading on the far side
 * of the specular direction (gamma < 0, from a different detector
 * position) cannot be represented; every interpolant therefore leaves such
 * readings out of fits and of hold-out scores alike.
 *
 * Evaluation clamps gamma to the fitted range [lo, hi]: the value at the
 * nearest end is held.  With FLOP_CLAMP_HOLD (the paper's clamp, after
 * Alman) a quadratic channel whose stationary point lies inside (lo, hi)
 * also holds the stationary value for all larger gamma, so that it is
 * monotone.  The caveat: when the quadratic turns inside the fitted range
 * the hold moves the fitted readings beyond the turn (green-metallic-paint:
 * L* 7.07 instead of the reading 17.04 at 110).  FLOP_CLAMP_NONE keeps the
 * polynomial.  FLOP_PCHIP needs no such clamp, and ignores it.
 *
 * Ownership: a flop_set owns its samples (flop_set_free); all other
 * structures are plain values.
 */
#ifndef GONIO_FLOP_H
#define GONIO_FLOP_H

#include <stdio.h>

#include "base/err.h"
#include "base/num.h"
#include "colour/lab.h"

#define FLOP_MAX_ANGLES 32      /* readings per sample */
#define FLOP_NAME_MAX 128       /* sample name, with its terminator */
/* a panel name as read: room is left for " @<illumination>" */
#define FLOP_PANEL_MAX (FLOP_NAME_MAX - 24)

/* ---- readings ------------------------------------------------------------------ */

typedef struct flop_reading {
	double aspecular;       /* degrees, signed */
	double lab[3];
	long line;              /* input line */
} flop_reading;

typedef struct flop_sample {
	char name[FLOP_NAME_MAX];       /* panel, with " @illum" if it has two */
	char panel[FLOP_PANEL_MAX];     /* as in the file */
	char file[256];         /* input it came from */
	long line;              /* its first line */
	double illumination;    /* degrees from the normal */
	int n;                  /* readings, sorted by aspecular angle */
	flop_reading r[FLOP_MAX_ANGLES];
} flop_sample;

typedef struct flop_set {
	flop_sample *s;
	int n, cap;
	/* out-of-plane geometries skipped under FLOP_READ_SKIP_OUT_OF_PLANE:
	 * columns of a wide header, lines of a long table */
	int skipped;
	char skipped_label[32];     /* the first one, for a warning */
	char skipped_file[256];
	long skipped_line;
	/* CIELAB white of the column headers ("d65/10"; "" when none said) */
	char white[16];
	char white_file[256];
	long white_line;
	/* what the reader skipped or assumed: "file:line: text" */
	char **notes;
	int nnotes;
} flop_set;

enum {
	FLOP_READ_SKIP_OUT_OF_PLANE = 1   /* skip az<angle> geometries */
};

void flop_set_init(flop_set *set);
void flop_set_free(flop_set *set);

/* Read one input (file names it in messages) and append its samples to set.
 * On error set is left as it was before the call. */
int flop_read(FILE *fp, const char *file, int flags, flop_set *set,
	err_rec *e);

/* The same for a table without a header: columns names its columns,
 * comma-separated, in the header grammar ("sample,geometry,L,a,b",
 * "name,illum,aspec,L,C,h").  NULL: the table has a header. */
int flop_read_columns(FILE *fp, const char *file, int flags,
	const char *columns, flop_set *set, err_rec *e);

/* flop_read_columns of the file at path, or of standard input for "-"
 * (named "standard input" in messages, as every reader names it);
 * ERR_SYSTEM when it cannot be opened. */
int flop_read_path(const char *path, int flags, const char *columns,
	flop_set *set, err_rec *e);

/* a* and b* of chroma C* and hue angle h (degrees). */
void flop_lch_to_lab(double c, double h, double *a, double *b);

/* Parse a whole geometry label that names its illumination (45as15, not
 * as15).  ERR_INPUT when it is not one; *azimuth is
 * 0 for an in-plane label. */
int flop_geometry(const char *label, double *illumination, double *aspecular,
	double *azimuth);

/* ---- interpolants --------------------------------------------------------------- */

enum flop_kind { FLOP_QUAD = 0, FLOP_LNGAMMA = 1, FLOP_PCHIP = 2 };
#define FLOP_NKINDS 3
enum flop_clamp { FLOP_CLAMP_HOLD = 0, FLOP_CLAMP_NONE = 1 };

typedef struct flop_curve {
	enum flop_kind kind;
	enum flop_clamp clamp;
	double coef[3][3];      /* [L*, a*, b*][c0, c1, c2] in u */
	double lo, hi;          /* fitted aspecular range, degrees */
	int held[3];            /* 1: channel holds its value beyond hold[] */
	double hold[3];         /* stationary angle, degrees (hi when not held) */
	double rms[3];          /* residual RMS at the fit angles (0: exact) */
	int nfit;
	double fit[FLOP_MAX_ANGLES];   /* fit angles, ascending */
	/* FLOP_PCHIP: the readings and the slopes dy/du at the fit angles */
	double knot_y[3][FLOP_MAX_ANGLES], knot_d[3][FLOP_MAX_ANGLES];
} flop_curve;

/* "quad", "lngamma", "pchip" */
const char *flop_kind_name(enum flop_kind kind);
int flop_kind_lookup(const char *name, enum flop_kind *kind, err_rec *e);
/* A comma-separated list of interpolant names, each at most once, or
 * "all" (every interpolant, in enum order). */
int flop_kind_list(const char *text, enum flop_kind kinds[FLOP_NKINDS],
	int *n, err_rec *e);
/* The fit variable u of an aspecular angle: gamma or ln gamma. */
double flop_variable(enum flop_kind kind, double gamma);

/* Slopes d[i] of the shape-preserving cubic Hermite interpolant through
 * (u[i], y[i]), n >= 2, u strictly ascending. */
void flop_pchip_slopes(const double *u, const double *y, int n, double *d);
/* Its value at u (held at the end values outside [u[0], u[n-1]]). */
double flop_pchip_eval(const double *u, const double *y, const double *d,
	int n, double x);

/* Least-squares quadratic c0 + c1 u + c2 u^2 through n >= 3 points with at
 * least 3 distinct u (exact for 3).  ERR_INPUT otherwise. */
int flop_polyfit(const double *u, const double *y, int n, double coef[3]);

/* Fit sample s at the given aspecular angles (each a reading of s, > 0, at
 * least 3; 2 suffice for FLOP_PCHIP), or at all its readings with
 * gamma > 0 when angles is NULL.
 * Errors name the sample's file:line. */
int flop_fit(const flop_sample *s, enum flop_kind kind, enum flop_clamp clamp,
	const double *angles, int nangles, flop_curve *c, err_rec *e);

/* CIELAB of the curve at aspecular angle gamma (clamped as described). */
void flop_eval(const flop_curve *c, double gamma, double lab[3]);

/* Hold-out errors: every reading of s with gamma > 0 that was not fitted,
 * predicted by c.  n = 0 (means 0) when every usable angle was fitted. */
typedef struct flop_holdout {
	int n;
	double angle[FLOP_MAX_ANGLES];
	double de00[FLOP_MAX_ANGLES];   /* CIEDE2000 */
	double de76[FLOP_MAX_ANGLES];   /* Delta E*ab */
	double mean00, mean76, max00;
} flop_holdout;

void flop_holdout_eval(const flop_sample *s, const flop_curve *c,
	flop_holdout *h);

/* Leave-one-out hold-out errors: every positive reading of s strictly
 * inside its positive range is left out in turn, the interpolant fitted on
 * the other positive readings (by least squares for a quadratic when more
 * than 3 remain) and the left-out reading predicted.  The ends are not
 * held out: no interpolant extrapolates (they hold the end values).  n = 0
 * when too few readings remain to fit (3 for a quadratic, 2 for
 * FLOP_PCHIP). */
void flop_holdout_loo(const flop_sample *s, enum flop_kind kind,
	enum flop_clamp clamp, flop_holdout *h);

/* Mean, 95th percentile (nearest rank: the ceil(0.95 n)-th smallest) and
 * maximum of n values; all 0 for n = 0.  ERR_SYSTEM when out of memory. */
int flop_stats(const double *x, int n, double *mean, double *p95,
	double *max);

/* ---- flop index ------------------------------------------------------------------ */

/*
 * FI = 2.69 (L*15 - L*110)^1.11 / (L*45)^0.86 (DuPont / X-Rite).  When
 * L*15 < L*110 (a reverse flop: brighter toward the flop than near the
 * specular direction) the power of the negative difference is undefined;
 * the index is then extended as an odd function, -2.69 |d|^1.11 / L*45^0.86,
 * so its sign tells the direction.  ERR_INPUT when L*45 <= 0.
 */
int flop_index(double l15, double l45, double l110, double *fi, err_rec *e);

/* Flop index of a sample: from its readings at 15, 45 and 110 when it has
 * them (*measured = 1), else from curve c (*measured = 0; c may then not
 * be NULL, and the curve's clamping applies). */
int flop_sample_index(const flop_sample *s, const flop_curve *c, double *fi,
	int *measured, err_rec *e);

/* ---- base-coat BRDF --------------------------------------------------------------- */

/*
 * rho_c(gamma) = C(gamma) / (pi C_max) per channel (Westlund & Meyer
 * eqs. 18-20), C the linear RGB of the interpolated CIELAB, gamma the
 * aspect angle between the view direction and the mirror image of the
 * light direction, cos gamma = 2 (n.l)(n.v) - l.v, which is the unsigned
 * aspecular angle in the plane of incidence.  Beyond the fitted range the
 * colour at the nearest end is held (flop_eval).  Channels that come out
 * negative (CIELAB outside the RGB gamut) are clamped to 0, and the clamping
 * is reported.
 *
 * C_max, the normalisation:
 *   FLOP_NORM_WHITE  (Westlund & Meyer's footnote: R_max is the direct
 *                    reflection of the source off a perfect diffuser) 1,
 *                    the channel value of the CIELAB white: rho = R / pi
 *                    with R the reflectance factor, absolute, above 1/pi
 *                    where L* > 100.
 *   FLOP_NORM_PEAK   (gonio's, not the paper's) the largest value of any
 *                    channel over the fitted range: the brightest channel
 *                    at its brightest angle gets 1/pi.  Hue and flop are
 *                    kept, the paint's absolute lightness is not.
 * A perfect diffuser (L* = 100, a* = b* = 0 at every angle) gives 1/pi
 * under both.  The range is examined at FLOP_BASE_SAMPLES equally spaced
 * angles plus the fitted angles and the hold points.
 */
#define FLOP_BASE_SAMPLES 1024

enum flop_norm { FLOP_NORM_PEAK = 0, FLOP_NORM_WHITE = 1 };

typedef struct flop_base {
	flop_curve curve;
	lab_space space;
	enum flop_norm norm;
	double cmax;            /* the divisor C_max */
	double scale;           /* factor on rho (1 unless energy needs less) */
	double diffuse[3];      /* BRTDfunc front diffuse reals: pi times the
	                           Lambertian part of the written BRDF (0 from
	                           flop_base_init; coat_split, coat.h) */
	double cmax_gamma;      /* angle of the largest channel value */
	double clamped;         /* fraction of the range with a channel < 0 */
	double rgb_min;         /* most negative channel (0 when in gamut) */
	double rgb_min_gamma;   /* where it occurs */
} flop_base;

/* ERR_INPUT when the colour is black (C_max <= 0) over the whole range. */
int flop_base_init(flop_base *b, const flop_curve *c, const lab_space *space,
	enum flop_norm norm, err_rec *e);

/* rho (1/sr) per channel at aspect angle gamma (degrees, >= 0), times
 * b->scale (1 from flop_base_init). */
void flop_base_at(const flop_base *b, double gamma, double rho[3]);

/* cos gamma = 2 (n.l)(n.v) - l.v for unit n, l (toward the light), v
 * (toward the viewer), clamped to [-1, 1]. */
double flop_aspect_cos(vec3 n, vec3 l, vec3 v);

/* rho (1/sr) for unit directions in the local frame (normal +z); 0 when l
 * or v is below the horizon. */
void flop_base_eval(const flop_base *b, vec3 l, vec3 v, double rho[3]);

/*
 * The real arguments of cal/flop.cal (BRTDfunc functions flop_r, flop_g,
 * flop_b), i.e. A10 on after BRTDfunc's nine diffuse coefficients, in the
 * layout documented there: interpolant, range, CIELAB white, XYZ -> RGB
 * matrix, C_max, the base's scale, FLOP_CAL_COAT_SLOTS zeros for the
 * coat (coat_cal_args), then the curve: 12 reals for a quadratic,
 * 1 + 7 nfit for the monotone cubic.  Returns the number written.
 */
#define FLOP_CAL_COAT_SLOTS 5
#define FLOP_CAL_MAXARGS (17 + FLOP_CAL_COAT_SLOTS + 1 + 7 * FLOP_MAX_ANGLES)
int flop_cal_args(const flop_base *b, double args[FLOP_CAL_MAXARGS]);

#endif
