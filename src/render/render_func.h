/*
 * render_func.h -- plasfunc, metfunc, BRTDfunc and texfunc through the
 * .cal evaluator: the ray variables a function sees and the calls the
 * shader makes.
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

/* Does material m let shadow rays through (BRTDfunc transmission)? */
int rt_func_transmits(const rt_mat *m);

#endif
