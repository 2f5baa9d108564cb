/*
 * report.h -- readings as glossmeter reports them: the instruments a run
 * reads, reshaped by geometry options, and the rows of its tables.
 *
 * Writers write to the caller's stream and return ERR_SYSTEM when it
 * reports an error; they never open or close it.  No state.
 */
#ifndef GONIO_REPORT_H
#define GONIO_REPORT_H

#include <stdio.h>

#include "base/err.h"
#include "meter/meter.h"

/* Geometry options: each one given replaces one field of every
 * instrument (the D4039 haze index takes only the standard, the
 * rotation and the tilt: it is defined on the D523 geometries). */
typedef struct report_geom {
	double theta, src[2], rec[2], offset, std_ior, rotation, tilt;
	int have_theta, have_src, have_rec, have_offset, have_std, have_rot,
	    have_tilt;
} report_geom;

/* 1 when any geometry option was given. */
int report_geom_any(const report_geom *g);

#define REPORT_MAX_INSTR 32

typedef struct report_sel {
	meter_instrument ins[REPORT_MAX_INSTR];
	int n;
} report_sel;

/*
 * The n instruments mi (NULL stands for custom; mi NULL: every
 * instrument), reshaped by g; a gloss instrument given a side offset
 * becomes a haze one.  Each geometry is checked; the message names the
 * instrument.
 */
int report_select(const meter_instrument *const *mi, int n,
	const report_geom *g, report_sel *out, err_rec *e);

/* "converged", "budget" or "undefined". */
const char *report_status_name(int status);

/* The factor the meter scaled the lobe by at instrument m (1 when it
 * did not; NaN for D4039's two angles). */
double report_fresnel(const meter_instrument *m, const brdf_inst *b,
	const meter_opts *o);

/* The header of a reading table: tab-separated, or (human) columns. */
int report_header(FILE *fp, const meter_opts *o, int human, err_rec *e);
/* One reading's row (and, with o->sides, a haze or DOI reading's
 * sides). */
int report_row(FILE *fp, const meter_instrument *m, const meter_reading *r,
	const brdf_inst *b, const meter_opts *o, int human, err_rec *e);

/* The material of a human-readable table: model, values, Fresnel
 * scaling, weights; title (may be NULL) and note (NULL or "") first. */
int report_material(FILE *fp, const brdf_inst *b, const char *title,
	const char *note, const meter_opts *o, err_rec *e);

/*
 * A sweep of param (spec, rough or a parameter name, as
 * fit_quantity_find) of base from lo to hi: *which the quantity, and
 * *log_scale whether the values are spaced logarithmically (scale 1
 * linear, 2 log, 0 the parameter's own: log for roughness-like ones).
 * Refuses log spacing without positive bounds and bounds the model
 * refuses, before anything is read.
 */
int report_sweep_plan(const brdf_inst *base, const char *param, double lo,
	double hi, int scale, int *which, int *log_scale, err_rec *e);
/* The sweep table's header: param, then each reading and its error. */
int report_sweep_header(FILE *fp, const char *param, const report_sel *sel,
	err_rec *e);
/* A tab, the reading, a tab, its error (dashes when not finite). */
void report_sweep_cell(FILE *fp, const meter_reading *r);

/* The k-th of n sweep values from lo to hi, spaced logarithmically when
 * log_scale. */
double report_sweep_value(double lo, double hi, long n, long k,
	int log_scale);

#endif
