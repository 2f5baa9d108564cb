/*
 * render_func.h -- plasfunc, metfunc, BRTDfunc, texfunc and the patterns
 * colorfunc and brightfunc through the .cal evaluator: the ray variables
 * a function sees and the calls the shader makes.
 */
#ifndef GONIO_RENDER_FUNC_H
#define GONIO_RENDER_FUNC_H

#include "render_int.h"

/* What a function sees of the ray and the surface (world coordinates). */
typedef struct rt_func_ray {
	vec3 d;                 /* Dx Dy Dz */
	vec3 p;                 /* Px Py Pz */
	vec3 n;                 /* Nx Ny Nz */
	double rdot;            /* Rdot */
	vec3 np;                /* NxP NyP NzP */
	double rdotp;           /* RdotP */
	double col[3];          /* CrP CgP CbP */
	double t;               /* T */
} rt_func_ray;

/* Set the ray variables for material m, in its shading state or (shadow
 * nonzero) its state for shadow rays; nonzero on failure. */
int rt_func_set_ray(rt_thread *t, const rt_mat *m, int shadow,
	const rt_func_ray *r);

/* BRDF of m toward unit l for a sample of solid angle omega: plasfunc,
 * metfunc fill f[0] (= f[1] = f[2]), BRTDfunc the three channels.
 * Nonzero on a compute error. */
int rt_func_brdf(rt_thread *t, const rt_mat *m, vec3 l, double omega,
	double f[3]);

/* BRTDfunc coefficients: which 0 the mirror (rrefl grefl brefl), 1 the
 * straight transmission (rtrns gtrns btrns).  Nonzero on a compute error. */
int rt_func_coef(rt_thread *t, const rt_mat *m, int shadow, int which,
	double c[3]);

/* The vector of texfunc m (its normal perturbation) or of plastic2 or
 * metal2 m (its orientation) for the ray r (r->np the normal as perturbed
 * so far), in world coordinates (through the transform arguments);
 * nonzero, with *out zero, on a compute error. */
int rt_func_vector(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	vec3 *out);

/* The expression values of texfunc, plastic2, metal2 (the vector in the
 * function's own coordinates), colorfunc (v[0..2]) or brightfunc (v[0])
 * m for the ray r; nonzero, with v zero, on a failure. */
int rt_func_values(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double v[3]);

/* Data files and pictures (render_pattern.c). */
#define RT_DATA_MAXDIM 5
typedef struct rt_data {
	int nd;
	struct rt_data_dim {
		double org, siz;        /* first point, last minus first */
		int ne;                 /* points */
		double *p;              /* listed points, or NULL: even */
	} dim[RT_DATA_MAXDIM];
	double *val;            /* values, the last dimension fastest */
} rt_data;

/* Read the data file at path (name for messages). */
int rt_data_load(const char *path, const char *name, rt_data **out,
	err_rec *e);
/* Read a picture as three 2-D arrays (up, across). */
int rt_pict_load(const char *path, rt_data *out[3], err_rec *e);
void rt_data_free(rt_data *d);
/* Interpolated value at the point pt (nd coordinates). */
double rt_data_value(const rt_data *d, const double *pt);

/* The colour of brightdata (c[0]), colordata or colorpict m for the ray
 * r: its data at the coordinates its expressions give, through its
 * functions; nonzero on a failure (c unchanged). */
int rt_func_data_colour(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double c[3]);

/* Multiply pcol by pattern m's colour for the ray r (render_pattern.c);
 * nonzero, leaving pcol, on a failure. */
int rt_pattern_apply(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double pcol[3]);

/* Does material m let shadow rays through (BRTDfunc transmission)? */
int rt_func_transmits(const rt_mat *m);

#endif
