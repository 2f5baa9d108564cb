/*
 * cub_int.h -- internals of the cubature module that the tests look at:
 * the rule table, the error estimator and a single-region rule application.
 */
#ifndef GONIO_CUB_INT_H
#define GONIO_CUB_INT_H

#include "cubature/cub.h"

#define CUB_NPTS 37             /* points of the basic rule */
#define CUB_NORBITS 8           /* fully symmetric orbits */
#define CUB_NNULL 7             /* null rules */

/*
 * The degree-13 rule on [-1,1]^2 (reference area 4).  Weights are per point
 * of an orbit; null[j] are orbit weights of null rule j (degrees 7, 7, 5, 5,
 * 3, 3, 1), each with the basic rule's norm sqrt(sum_k m_k w_k^2).
 * pt is ordered: centre; the two axis orbits as (+a,0), (-a,0), (0,+a),
 * (0,-a); then the diagonal and the general orbits.  Generated table:
 * see scripts/cubgen.c.
 */
typedef struct cub_rule13 {
	double weight[CUB_NORBITS];
	double null[CUB_NNULL][CUB_NORBITS];
	unsigned char orbit_size[CUB_NORBITS];
	double gen[CUB_NORBITS][2];
	double pt[CUB_NPTS][2];
	unsigned char pt_orbit[CUB_NPTS];
} cub_rule13;

extern const cub_rule13 cub_rule;

/* Degrees of the null rules, in table order. */
extern const int cub_null_degree[CUB_NNULL];

/* Ratio by which one axis's fourth difference must exceed the other's
 * before a region is halved across that axis only. */
#define CUB_ANISO_RATIO 1.818
/* Largest aspect ratio a 2-way split may create. */
#define CUB_MAX_ASPECT 4.0

/*
 * Error estimate on the reference square from the rule sum q and the null
 * rule sums n[0..6] (Cubpack's estimator; see cub.c).  Scale by area / 4.
 */
double cub_null_error(double q, const double *n);

/* One region's rule evaluation. */
typedef struct cub_est {
	double val[CUB_MAX_FDIM];   /* integral over the region */
	double err[CUB_MAX_FDIM];   /* rule error plus folded integrand error */
	double rule_err[CUB_MAX_FDIM];  /* the rule's part: what splitting
	                                 * the region can reduce */
	double d4[CUB_MAX_FDIM][2]; /* fourth differences across x and y
	                             * (0 when both are at rounding level) */
} cub_est;

/* Apply the rule to f over r; returns the integrand's non-zero status. */
int cub_rule_apply(cub_integrand f, void *ctx, unsigned fdim,
	const cub_rect *r, cub_est *out);

#endif
