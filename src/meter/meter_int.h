/*
 * meter_int.h -- internals shared by the meter's files: the piecewise
 * coordinate maps that tell the cubature where lobes and steps are
 * (meter_map.c, tested directly), the apertures and the sample's frame,
 * and the nested flux integral that meter_flux.c runs and meter_diag.c
 * looks into.
 */
#ifndef GONIO_METER_INT_H
#define GONIO_METER_INT_H

#include <math.h>
#include <stddef.h>

#include "base/num.h"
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

/* ---- apertures and the sample's frame --------------------------------- */

/* An aperture: centre direction, tangent axes, half-widths (tan units). */
typedef struct aperture {
	vec3 c, e_par, e_perp;
	double hx, hy;
} aperture;

/* Aperture centred at polar angle a (degrees, signed: positive on the
 * specular side, +x) in the plane of incidence. */
static inline aperture
aperture_at(double a_deg, const double size[2])
{
	aperture ap;
	double a = a_deg * NUM_DEGREE;

	ap.c = v3(sin(a), 0.0, cos(a));
	ap.e_perp = v3(0.0, 1.0, 0.0);
	ap.e_par = v3_cross(ap.e_perp, ap.c);
	ap.hx = tan(0.5 * size[0] * NUM_DEGREE);
	ap.hy = tan(0.5 * size[1] * NUM_DEGREE);
	return ap;
}

/* Direction for tangent-plane point (x, y) and its solid-angle Jacobian. */
static inline vec3
aperture_dir(const aperture *ap, double x, double y, double *jac)
{
	double q = 1.0 + x * x + y * y, inv = 1.0 / sqrt(q);

	*jac = inv / q;
	return v3_scale(v3_add(ap->c, v3_add(v3_scale(ap->e_par, x),
		v3_scale(ap->e_perp, y))), inv);
}

/* Tangent-plane coordinates of direction d; -1 when d is not in front. */
static inline int
aperture_coords(const aperture *ap, vec3 d, double *x, double *y)
{
	double dc = v3_dot(d, ap->c);

	if (dc <= NUM_TINY_COS)
		return -1;
	*x = v3_dot(d, ap->e_par) / dc;
	*y = v3_dot(d, ap->e_perp) / dc;
	return 0;
}

/*
 * Tangent-plane x at which the plane z' = 0 of normal n crosses the
 * aperture (directions there are tangent to the sample), or NUM_NAN when the
 * line is parallel.  n has no y component, so the horizon is a line of
 * constant x.
 */
static inline double
aperture_horizon_x(const aperture *ap, vec3 n)
{
	double a = v3_dot(ap->c, n), b = v3_dot(ap->e_par, n);

	return fabs(b) > NUM_TINY_COS ? -a / b : NUM_NAN;
}

typedef struct sample_frame {
	vec3 n, tx, ty;         /* sample normal and tangents, world coords */
} sample_frame;

static inline sample_frame
sample_frame_of(const meter_geom *g)
{
	double t = g->tilt * NUM_DEGREE, r = g->rotation * NUM_DEGREE;
	sample_frame f;
	vec3 t1;

	f.n = v3(sin(t), 0.0, cos(t));
	t1 = v3(cos(t), 0.0, -sin(t));
	f.tx = v3_add(v3_scale(t1, cos(r)), v3_scale(v3(0, 1, 0), sin(r)));
	f.ty = v3_cross(f.n, f.tx);
	return f;
}

static inline vec3
to_local(const sample_frame *f, vec3 d)
{
	return v3(v3_dot(d, f->tx), v3_dot(d, f->ty), v3_dot(d, f->n));
}

/* Mirror of d about the sample normal. */
static inline vec3
mirror_about(vec3 n, vec3 d)
{
	return v3_sub(v3_scale(n, 2.0 * v3_dot(d, n)), d);
}

/* ---- the nested flux integral (meter_flux.c) ------------------------- */

/* The integrand aborts with this when the reading's budget is spent. */
#define METER_ABORT_BUDGET 7

/* Inner integrals already done, by outer point (ux, |uy|): a mirrored
 * point reuses its partner's.  Open addressing, at most half full. */
typedef struct memo_entry {
	double ux, uy, val, err;
	int used;
} memo_entry;

typedef struct outer_memo {
	memo_entry *slot;
	size_t cap, n;          /* cap is 0 or a power of two */
} outer_memo;


typedef struct flux_ctx {
	const brdf_inst *b;
	double ks;              /* luminance of s S times the Fresnel scale */
	aperture src, rec;
	sample_frame frame;
	double width[2];        /* lobe deviations (radians) along the
	                         * apertures' x (in the plane) and y */
	int mirror_lobe;
	int power_tail;         /* the model's lobe has power-law tails */
	int polar;              /* the current inner cells are polar */
	double polar_c[2];      /* their centre, the mirror point */
	double polar_w[2];      /* the lobe's deviations there, x and y */
	double polar_ylo;       /* the receptor's lower y edge (0: half) */
	double rec_horizon;     /* receptor x of the horizon, or NaN */
	cub_work *inner;
	cub_opts inner_opts;
	cub_rect cells[MAP_MAX_EDGES * MAP_MAX_EDGES];
	long inner_cap;         /* budget of one inner integral */
	long used, budget;      /* evaluations so far, and allowed */
	int budget_hit;         /* an inner integral stopped on its budget */
	/* the current source direction and the receptor maps about it */
	vec3 s_world, s_local;
	axis_map map[2];
	/* the source maps (fixed for one flux) */
	axis_map src_map[2];
	int inner_rc;
	err_rec *e;
	int swapped;            /* the receptor is integrated outside */
	int symmetric;          /* about the plane of incidence (y = 0) */
	int inner_half;         /* the current inner integral covers y >= 0 */
	double inner_abs;       /* absolute tolerance of a whole inner integral */
	outer_memo memo;
	double diffuse, diffuse_err;    /* the diffuse part, integrated apart */
	long diffuse_evals;
} flux_ctx;

/* What meter_flux_tol tells meter_flux_regions about the outer partition. */
typedef struct flux_trace {
	int outer_is_source;
	axis_map map[2];        /* outer u -> tangent-plane coordinates */
	size_t regions;
} flux_trace;


void meter_flux_ctx_free(flux_ctx *c);
void meter_inner_widths(const flux_ctx *c, double cos_s, double w[2]);
int meter_inner_flux(flux_ctx *c, double px, double py, double *jac,
	double *cos_s, cub_result *res);
int meter_flux_prepare(flux_ctx *c, const meter_geom *g, double offset,
	const brdf_inst *b, const meter_opts *o, double rel, double *abs_flux,
	meter_work *w, err_rec *e);
int meter_flux_tol(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, double rel, double abs_flux, meter_work *w,
	double *flux, double *err, long *evals, int *status,
	flux_trace *trace, err_rec *e);

#endif
