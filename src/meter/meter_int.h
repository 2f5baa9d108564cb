/*
 * meter_int.h -- internals of the meter shared with its tests: the
 * piecewise coordinate maps that tell the cubature where lobes and steps
 * are.
 */
#ifndef GONIO_METER_INT_H
#define GONIO_METER_INT_H

#include <stddef.h>

#include "meter/meter.h"

#define MAP_MAX_SEGS 16
#define MAP_MAX_FEATURES 4
/* Cell edges of one axis: an odd map mirrors its segments. */
#define MAP_MAX_EDGES (2 * MAP_MAX_SEGS + 1)

/*
 * A map of one axis [lo, hi] onto an interval of u, piecewise: each
 * segment is either linear (x = x0 + (u - u0)) or a tangent map about a
 * feature at c with scale s (x = c + s tan(t), t = u - u0 + t0), which
 * spreads a feature of width ~s (a narrow lobe, a blurred step) over a
 * broad smooth bump or ramp in u.  Segment ends are the cells' edges.
 */
typedef struct map_seg {
	double u0, u1;          /* u range */
	double x0, x1;          /* x range */
	double c, s, t0;        /* tangent map, when s > 0 */
} map_seg;

typedef struct axis_map {
	map_seg seg[MAP_MAX_SEGS];
	int n;
	int odd;                /* segments cover [0, hi]; u < 0 maps to
				 * x(-u) = -x(u): a map symmetric about 0 */
} axis_map;

typedef struct map_feature {
	double c;               /* where */
	double s;               /* map scale, > 0 */
	double reach;           /* segments within this distance are mapped */
} map_feature;

/*
 * Build the map of [lo, hi] with segment boundaries at the sorted cuts
 * inside it (others ignored; near-duplicates merged), each segment mapped
 * about the nearest feature within reach, or linear.  Returns the number
 * of segments (>= 1).
 */
int axis_map_build(axis_map *m, double lo, double hi, const double *cuts,
	int ncut, const map_feature *f, int nf);

/*
 * The odd map of [-hi, hi] from cuts and features on [0, hi]: x(-u) is
 * exactly -x(u), so a cubature rule's mirrored points map to mirrored
 * points.  Returns the number of segments of the half.
 */
int axis_map_build_odd(axis_map *m, double hi, const double *cuts,
	int ncut, const map_feature *f, int nf);

/* x and dx/du at u (clamped to the map's range). */
double axis_map_x(const axis_map *m, double u, double *dxdu);

/*
 * The map's cell edges in u, ascending, into u[MAP_MAX_EDGES]; returns
 * their number (cells + 1).  An odd map's middle segment is
 * one cell across 0 when its map is itself odd (linear or centred on 0).
 */
int axis_map_edges(const axis_map *m, double *u);

/* One region of an integral's final partition. */
typedef struct meter_region {
	double lo[2], hi[2];    /* tangent-plane rectangle (x par, y perp) */
	double val, err;        /* its share of the integral and its error */
} meter_region;

/*
 * The sample flux into the receptor at offset g with a reading's
 * tolerances (o->rel_tol, and o->abs_tol GU of the standard's flux), and
 * the regions the adaptive cubature ended with over the aperture it
 * integrated outside (*outer_is_source: the source, else the receptor),
 * in that aperture's tangent-plane coordinates.  *out is allocated (free
 * it); their values add up to the lobe's share of *flux (the diffuse
 * part is integrated apart, without regions).  For pictures and tests.
 */
int meter_flux_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, meter_work *w, meter_region **out, size_t *n,
	int *outer_is_source, double *flux, err_rec *e);

/* What meter_inner_regions reports besides the regions. */
typedef struct meter_inner {
	int inner_is_receptor;  /* else the source: the meter swapped them */
	double point[2];        /* the outer point, outer tangent plane */
	double mirror[2];       /* its mirror image in the inner tangent plane
	                         * (NaN when behind it) */
	double width[2];        /* the lobe's deviations there, x and y, that
	                         * scale the inner maps */
	double val, err;        /* the inner integral and its error estimate */
	long evals;
	int status;             /* enum cub_status */
} meter_inner;

/*
 * One inner integral of the flux into the receptor at offset g, as the
 * reading runs it (its tolerances, maps and cells): for the outer
 * aperture's tangent-plane point (NULL: its centre), the lobe's cosine-
 * weighted BRDF integrated over the inner aperture -- the share of light
 * from that direction the lobe reflects into it (without the diffuse
 * part).  *out gets the final partition in the inner aperture's
 * tangent-plane coordinates with each region's share of info->val
 * (allocated: free it).  The outer point must lie in the outer aperture
 * and above the horizon.  For pictures and tests.
 */
int meter_inner_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, const double *point, meter_work *w,
	meter_region **out, size_t *n, meter_inner *info, err_rec *e);

#endif
