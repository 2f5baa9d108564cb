/*
 * lab.h -- colorimetry: CIELAB, XYZ, linear RGB, chromatic adaptation and
 * colour differences.
 *
 * Conventions.  XYZ is scaled so that the reference white has Y = 1; linear
 * RGB so that the white of its primaries is (1, 1, 1).  Every white and
 * every matrix is derived from CIE xy chromaticities (one consistent set,
 * below), never typed in: a white is (x/y, 1, (1 - x - y)/y), an RGB matrix
 * follows from its primaries and white.
 *
 * Whites (CIE 1931 2° and CIE 1964 10° observers):
 *   d65/2  0.31270 0.32900    d65/10 0.31382 0.33100
 *   d50/2  0.34567 0.35850    d50/10 0.34773 0.35952
 * d65/2 is the white of sRGB, so the sRGB matrix derived here agrees with
 * the published IEC 61966-2-1 forward matrix to 4 decimals.
 *
 * Primaries:
 *   srgb      R 0.640 0.330  G 0.300 0.600  B 0.150 0.060  white d65/2
 *   radiance  R 0.640 0.330  G 0.290 0.600  B 0.150 0.060  white E (1/3, 1/3)
 *
 * A lab_space joins a CIELAB white to a set of primaries.  When the two
 * whites differ, XYZ is carried from the CIELAB white to the RGB white by
 * the Bradford transform, so that the CIELAB white (L* = 100, a* = b* = 0)
 * is RGB (1, 1, 1) in every space: a perfect diffuser stays neutral.
 *
 * All functions are pure; none allocates.
 */
#ifndef GONIO_LAB_H
#define GONIO_LAB_H

#include "base/err.h"

/* CIE constants of the L* function: epsilon = 216/24389, kappa = 24389/27. */
#define LAB_EPSILON (216.0 / 24389.0)
#define LAB_KAPPA   (24389.0 / 27.0)

/* A 3 x 3 matrix, m[row][column] (a struct, so const works in C). */
typedef struct lab_mat3 {
	double m[3][3];
} lab_mat3;

typedef struct lab_primaries {
	const char *name;       /* "srgb", "radiance" */
	double xy[4][2];        /* chromaticities of R, G, B and the white */
} lab_primaries;

typedef struct lab_space {
	double white[3];        /* CIELAB reference white, XYZ with Y = 1 */
	double rgb_white[3];    /* white of the primaries, XYZ with Y = 1 */
	lab_mat3 xyz_to_rgb;    /* from XYZ relative to white (adapted) */
	lab_mat3 rgb_to_xyz;    /* the inverse */
	double luminance[3];    /* Y of unit R, G, B (rgb_white's frame) */
	char white_name[16];
	char primaries_name[16];
} lab_space;

/* ---- whites and primaries ------------------------------------------------ */

/* XYZ (Y = 1) of the chromaticity (x, y); y must be > 0. */
void lab_white_from_xy(double x, double y, double xyz[3]);

/* Look up a white by name ("d65/2", "D65/10", "d50/2", "d50/10"; the case
 * does not matter, "d65" alone means "d65/2").  ERR_INPUT for others. */
int lab_white_lookup(const char *name, double xyz[3], err_rec *e);

/* The table's name of a white ("d65" gives "d65/2"), or NULL if unknown. */
const char *lab_white_canonical(const char *name);

/* The names lab_white_lookup accepts, comma-separated, for usage text. */
const char *lab_white_names(void);

/* Look up primaries by name ("srgb", "radiance").  ERR_INPUT for others. */
int lab_primaries_lookup(const char *name, const lab_primaries **out,
	err_rec *e);

/* RGB -> XYZ matrix of a set of primaries: column j is primary j scaled so
 * that R = G = B = 1 is the primaries' white with Y = 1.  ERR_INPUT when the
 * primaries are collinear or a chromaticity has y <= 0. */
int lab_rgb_matrix(const lab_primaries *p, lab_mat3 *rgb_to_xyz,
	err_rec *e);

/* ---- 3 x 3 helpers --------------------------------------------------------- */

/* out = m v (out may alias v). */
void lab_mat3_apply(const lab_mat3 *m, const double v[3], double out[3]);
/* out = a b (out may alias a or b). */
void lab_mat3_mul(const lab_mat3 *a, const lab_mat3 *b, lab_mat3 *out);
/* inv = m^-1 (may alias m); ERR_INPUT (inv untouched) when m is singular. */
int lab_mat3_invert(const lab_mat3 *m, lab_mat3 *inv);

/* Bradford chromatic adaptation from src_white to dst_white (XYZ): XYZ
 * under src maps to XYZ under dst, src_white maps to dst_white exactly. */
void lab_bradford(const double src_white[3], const double dst_white[3],
	lab_mat3 *m);

/* ---- CIELAB ------------------------------------------------------------------ */

/* CIELAB -> XYZ relative to white (CIE 15, with the linear part near black). */
void lab_to_xyz(const double lab[3], const double white[3], double xyz[3]);
/* XYZ -> CIELAB relative to white. */
void lab_from_xyz(const double xyz[3], const double white[3], double lab[3]);

/* Colour spaces: white by name (lab_white_lookup), primaries by name
 * (lab_primaries_lookup).  ERR_INPUT for an unknown name. */
int lab_space_init(lab_space *s, const char *white, const char *primaries,
	err_rec *e);
/* CIELAB -> linear RGB in s (channels may come out negative: out of gamut). */
void lab_to_rgb(const lab_space *s, const double lab[3], double rgb[3]);
/* Linear RGB -> CIELAB in s. */
void lab_from_rgb(const lab_space *s, const double rgb[3], double lab[3]);

/* sRGB transfer function for display, linear -> encoded (0..1 in, out). */
double lab_srgb_encode(double linear);

/* ---- colour differences ------------------------------------------------------ */

/* CIE 1976 Delta E*ab (Euclidean distance in CIELAB). */
double lab_de76(const double lab1[3], const double lab2[3]);
/* CIEDE2000 with kL = kC = kH = 1 (Sharma, Wu & Dalal 2005 conventions for
 * the mean hue and the hue difference). */
double lab_de2000(const double lab1[3], const double lab2[3]);

#endif
