/*
 * flop_plan.h -- what a fit of multi-angle readings does, and its reports:
 * which samples (name patterns, illuminations), which interpolants at which
 * angles and how they are scored (leave one out, or the angles not
 * fitted), the CIELAB white (given, or the column headers'), the clear
 * coat, and what each output needs (one interpolant or several, the
 * albedo or not); then the fit of every chosen sample and the text of
 * each output: the fit table, a readable report, pooled hold-out errors,
 * tables for plotting, Radiance materials.
 *
 * A plan is a plain value: the strings it points to (white, primaries,
 * patterns, the material name) must outlive it.  Setters check what they
 * are given and leave the plan as it was on error (ERR_INPUT, message in
 * e).  The writers return ERR_SYSTEM when the stream fails.
 */
#ifndef GONIO_FLOP_PLAN_H
#define GONIO_FLOP_PLAN_H

#include <stdio.h>

#include "base/err.h"
#include "colour/coat.h"
#include "colour/flop.h"
#include "colour/lab.h"
#include "meter/meter.h"

#define FLOP_PLAN_PATTERNS 64

/* What a run writes. */
enum flop_output {
	FLOP_OUT_TABLE,         /* one tab-separated row a sample and interpolant */
	FLOP_OUT_HUMAN,         /* the same, readable */
	FLOP_OUT_SUMMARY,       /* hold-out errors pooled per interpolant, angle */
	FLOP_OUT_CURVES,        /* the readings and curves every curve_step */
	FLOP_OUT_POLAR,         /* the BRDF in the plane of incidence */
	FLOP_OUT_RAD            /* Radiance BRTDfunc materials */
};

enum flop_coat { FLOP_COAT_NONE, FLOP_COAT_MIRROR, FLOP_COAT_GLOSSY };

typedef struct flop_plan {
	enum flop_kind kinds[FLOP_NKINDS];  /* the interpolants, in order */
	int nkinds;
	int kinds_named;        /* given, not the default */
	double angles[FLOP_MAX_ANGLES];     /* the fit angles */
	int nangles;            /* 0: every positive angle, left out in turn */
	enum flop_clamp clamp;
	const char *white;      /* CIELAB white */
	int white_named;        /* given, not the default */
	const char *primaries;
	enum flop_norm norm;
	const char *include[FLOP_PLAN_PATTERNS], *exclude[FLOP_PLAN_PATTERNS];
	int ninclude, nexclude; /* shell patterns on the sample or panel name */
	double illums[FLOP_MAX_ANGLES];     /* only these illuminations */
	int nillums;
	enum flop_coat coat;
	double ior, alpha;      /* the coat's index; the glossy lobe's slope */
	const meter_instrument *gloss_ins;  /* alpha from this reading ... */
	double gloss;           /* ... of the first surface, when not NULL */
	enum coat_ss ss;        /* how the base lies under the coat */
	double coat_gloss;      /* the first surface's 20 degree gloss
	                           (flop_plan_resolve_coat) */
	enum flop_output output;
	double curve_step;      /* FLOP_OUT_CURVES: degrees */
	double polar_theta;     /* FLOP_OUT_POLAR: the light's, degrees */
	const char *name;       /* FLOP_OUT_RAD: the material's, or NULL for
	                           the sample's */
	int energy;             /* the albedo is computed (and kept <= 1) */
} flop_plan;

/*
 * The defaults: pchip and the paper's quadratic (the default beside the
 * paper's) at every positive angle, the paper's clamp and normalisation,
 * white d65/2, sRGB, no coat (index 1.5, base seen through it when there
 * is one), the fit table.
 */
void flop_plan_init(flop_plan *p);

/*
 * Setters from text, as a command line or a settings file gives them;
 * what names the setting in messages ("-angles: 'x' is not a number").
 *   interp     interpolant names, comma-separated, or "all"
 *   angles     fit angles, comma-separated (at least 2), or "all"
 *   white      the CIELAB white (lab_white_lookup); it overrides the
 *              column headers'
 *   primaries  the RGB primaries (lab_primaries_lookup)
 *   illums     illumination angles, comma-separated, added to the others
 *   base       the base under a coat: sum, through or bare
 */
int flop_plan_interp(flop_plan *p, const char *what, const char *list,
	err_rec *e);
int flop_plan_angles(flop_plan *p, const char *what, const char *list,
	err_rec *e);
int flop_plan_white(flop_plan *p, const char *what, const char *name,
	err_rec *e);
int flop_plan_primaries(flop_plan *p, const char *what, const char *name,
	err_rec *e);
int flop_plan_illums(flop_plan *p, const char *what, const char *list,
	err_rec *e);
int flop_plan_base(flop_plan *p, const char *what, const char *form,
	err_rec *e);
/* The clear coat; a second, different one is refused.  mirror takes the
 * word "mirror"; alpha a glossy coat's RMS slope (COAT_ALPHA_MIN to
 * COAT_ALPHA_MAX); gloss a glossy coat by the reading of its first
 * surface on instrument ins (0.01 to 2000; the slope is solved for it by
 * flop_plan_resolve_coat). */
int flop_plan_coat(flop_plan *p, const char *what, enum flop_coat form,
	err_rec *e);
int flop_plan_mirror(flop_plan *p, const char *what, const char *word,
	err_rec *e);
int flop_plan_alpha(flop_plan *p, const char *what, const char *text,
	err_rec *e);
int flop_plan_gloss(flop_plan *p, const char *what,
	const meter_instrument *ins, const char *text, err_rec *e);
/* The material's name: one word a Radiance reader reads back
 * (radw_check_word). */
int flop_plan_name(flop_plan *p, const char *what, const char *name,
	err_rec *e);

/*
 * Set the output and what it needs: a material, or a table for plotting
 * without named interpolants, shows one interpolant (the default, or the
 * first named); pooled errors and curves need no albedo.
 */
void flop_plan_output(flop_plan *p, enum flop_output out);

/* 1 when s is chosen: its name or its panel's matches an include pattern
 * (or there is none) and no exclude pattern, at a chosen illumination. */
int flop_plan_selects(const flop_plan *p, const flop_sample *s);
/* Keep the chosen samples of set, in order; returns how many. */
int flop_plan_select(const flop_plan *p, flop_set *set);

/*
 * The white of the readings: the plan's when named (*how tells whether the
 * column headers said another), else the headers' (ERR_INPUT, located at
 * the header, when it is not a known white), else the default.
 */
enum flop_white_from { FLOP_WHITE_PLAN, FLOP_WHITE_HEADERS,
	FLOP_WHITE_HEADERS_NO_OBSERVER, FLOP_WHITE_CONTRADICTED };
int flop_plan_resolve_white(flop_plan *p, const flop_set *set,
	enum flop_white_from *how, err_rec *e);

/* The glossy coat's slope for its reading (gloss_ins), and the 20 degree
 * gloss of the first surface. */
int flop_plan_resolve_coat(flop_plan *p, err_rec *e);

/* Everything reported for one sample and one interpolant. */
typedef struct flop_result {
	const flop_sample *s;
	flop_curve curve;
	flop_holdout hold;
	int loo;                /* hold-out by leaving one out, else the rest */
	double fi;              /* flop index ... */
	int fi_measured;        /* ... from the readings, else the curve */
	flop_base base;
	coat co;                /* when the plan has a coat */
	coat_energy energy;     /* when p->energy */
	coat_split_info split;  /* the diffuse part for indirect light */
} flop_result;

/*
 * Fit s with one interpolant, score it, build its base coat (and coat),
 * keep the albedo <= 1 when p->energy, split the bare base for indirect
 * light.  An error of the plan's fit angles carries no file; the others
 * name the sample's file and line.
 */
int flop_plan_fit(const flop_plan *p, const lab_space *sp,
	const flop_sample *s, enum flop_kind kind, flop_result *r, err_rec *e);

/* Every sample of set with every interpolant of the plan, sample by
 * sample, in the plan's colour space (white and primaries): *out
 * (malloc'ed, free it) holds *n results. */
int flop_plan_run(const flop_plan *p, const flop_set *set,
	flop_result **out, int *n, err_rec *e);

/* Every hold-out angle of the results, ascending; returns how many. */
int flop_plan_holdout_angles(const flop_result *r, int n,
	double out[FLOP_MAX_ANGLES]);

/*
 * The output of the plan for the results (p->output), to fp.  source
 * names the writer in a material's first comment ("flopfit").
 */
int flop_report_write(FILE *fp, const flop_plan *p, const flop_result *r,
	int n, const char *source, err_rec *e);

/* "albedo at most A at T degree incidence", and the scaling that kept
 * it at most 1, after lead, one line. */
void flop_report_energy(FILE *fp, const char *lead, const flop_result *r);

/* The name of r's material: the plan's, else the sample's made one
 * Radiance word (radw_word_make: blanks, quotes, '!' and a leading '#'
 * become '_'). */
void flop_report_material_name(const flop_plan *p, const flop_result *r,
	char *out, size_t size);

#endif
