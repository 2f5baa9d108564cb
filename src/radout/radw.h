/*
 * radw.h -- writing Radiance material primitives.
 *
 * Every writer emits one primitive in Radiance's scene syntax
 * (radiance.md section 1):
 *
 *     modifier type identifier
 *     nS s1 s2 ..
 *     0
 *     nR r1 r2 ..
 *
 * Identifiers, modifiers and strings must be non-empty and free of
 * whitespace, quotes and '!' (ERR_INPUT).  Reals must be finite (ERR_INPUT)
 * and are written with 12 significant digits, six to a line.  A write
 * the stream refuses is ERR_SYSTEM; what a buffered stream only reports at
 * fflush or fclose is the caller's to check (afile_commit does).  The
 * writers never open, close or seek the stream: atomic files are the
 * caller's business (base/afile.h).  No state.
 *
 * Material layouts (R G B the colour, spec the specularity, in [0, 1]):
 *   plastic / metal      0 | 0 | 5 R G B spec rough
 *   plastic2 / metal2    4 ux uy uz funcfile | 0 | 6 R G B spec urough vrough
 *   plasfunc / metfunc   2+ refl funcfile | 0 | 4+ R G B spec A5 ..
 *   BRTDfunc             10+ rrefl grefl brefl rtrns gtrns btrns
 *                            rbrtd gbrtd bbrtd funcfile
 *                        | 0 | 9+ rfdif gfdif bfdif rbdif gbdif bbdif
 *                                rtdif gtdif btdif A10 ..
 * funcfile "." means no file.
 */
#ifndef GONIO_RADW_H
#define GONIO_RADW_H

#include <stdio.h>

#include "base/err.h"
#include "models/brdf.h"

/* Largest number of string or real arguments a primitive may have. */
#define RADW_MAX_ARGS 256

/* 1 when s reads back as one Radiance word: not empty, no whitespace,
 * quote or '!', and no '#' first (where a modifier starts a line, that
 * is a comment).  The writers refuse identifiers and strings that are
 * not. */
int radw_word_ok(const char *s);

/* s as such a word in out (size > 1): each character radw_word_ok
 * refuses replaced by '_', "_" for an empty s; truncated to fit. */
void radw_word_make(const char *s, char *out, size_t size);

/* The check every writer applies to a modifier, type, identifier or
 * string: what names it in the message ("material", "name"). */
int radw_check_word(const char *what, const char *s, err_rec *e);

/* Comment lines: "# " before each line of text (which may hold '\n'). */
int radw_comment(FILE *fp, const char *text, err_rec *e);

/* Any primitive; str and real may be NULL when their counts are 0. */
int radw_primitive(FILE *fp, const char *modifier, const char *type,
	const char *id, int nstr, const char *const *str, int nreal,
	const double *real, err_rec *e);

/* plastic (metal = 0) or metal, modifier void.  rough >= 0 is alpha. */
int radw_plastic(FILE *fp, const char *id, int metal, const double rgb[3],
	double spec, double rough, err_rec *e);

/* plastic2 or metal2: u the direction of urough, funcfile "." or a file
 * defining u's expressions (here: numbers, so "."). */
int radw_plastic2(FILE *fp, const char *id, int metal, const double u[3],
	const double rgb[3], double spec, double urough, double vrough,
	err_rec *e);

/* plasfunc or metfunc: refl is the function's name in funcfile, args the
 * reals after R G B spec (A5 ..). */
int radw_func(FILE *fp, const char *id, int metal, const char *refl,
	const char *funcfile, const double rgb[3], double spec,
	const double *args, int nargs, err_rec *e);

/* The arguments of a BRTDfunc; mirror and straight-transmission
 * coefficients are expressions ("0" for none), brtd function names. */
typedef struct radw_brtd {
	const char *mirror[3];      /* rrefl grefl brefl */
	const char *trans[3];       /* rtrns gtrns btrns */
	const char *brtd[3];        /* rbrtd gbrtd bbrtd */
	const char *funcfile;
	double front[3];            /* diffuse reflectance, front */
	double back[3];             /* diffuse reflectance, back */
	double diffuse_trans[3];    /* diffuse transmittance */
	const double *args;         /* A10 .. */
	int nargs;
} radw_brtd;

/* BRTDfunc with modifier void.  Expressions may contain no whitespace
 * (write "0.1*Rdot", not "0.1 * Rdot"): Radiance splits strings there. */
int radw_brtdfunc(FILE *fp, const char *id, const radw_brtd *b, err_rec *e);

/*
 * A model instance as a Radiance material.  ward-gmd is Radiance's own
 * plastic or metal (plastic2 / metal2 when anisotropic).  Models Radiance
 * lacks become plasfunc or metfunc with a function of the shipped cal/
 * files -- phong.cal (phong), ward.cal (ward, ward_duer), microfacet.cal
 * (cook_torrance, ggx) -- and the parameters as real arguments A5 ..
 * after R G B spec, so no per-material file is needed.
 *
 * radw_brdf_form says how b is written: *type is the Radiance material
 * type; for plasfunc and metfunc, *file and *func name the shipped .cal
 * file and function (NULL otherwise), and args[0..*nargs-1] (at most 8)
 * are the reals after R G B spec -- A5 .. for the function, rough (and
 * urough, vrough) for plastic and metal.  u is the tangent of anisotropic
 * lobes (the alpha_x axis), in world coordinates; NULL means (1, 0, 0).
 */
int radw_brdf_form(const brdf_inst *b, const double u[3],
	const char **type, const char **file, const char **func,
	double *args, int *nargs, err_rec *e);

/* Write b as Radiance material id (one primitive, modifier void), after a
 * comment naming the .cal file it needs, if any. */
int radw_brdf_material(FILE *fp, const brdf_inst *b, const char *id,
	const double u[3], err_rec *e);

#endif
