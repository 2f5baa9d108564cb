/*
 * gen.h -- the geometry of the surface generators: a sampled parametric
 * surface as polygons with vertex normals (psurf), and the smoothed step
 * normals of a surface of revolution (revolve).  The tools evaluate the
 * expressions and write the Radiance text; this is the geometry between.
 */
#ifndef GONIO_GEN_H
#define GONIO_GEN_H

#include "base/err.h"
#include "base/num.h"

/* ---- parametric surfaces ------------------------------------------------ */

/* The sampled surface: (m + 1) x (n + 1) points, s major. */
typedef struct gen_grid {
	const vec3 *pt;
	long m, n;
	double eps;             /* corners closer than this are the same */
} gen_grid;

/* A polygon of a cell, as indices of grid points. */
typedef struct gen_poly {
	long v[4];
	int nv;
} gen_poly;

/* The index of grid point (i, j). */
long gen_grid_at(const gen_grid *g, long i, long j);

/* A triangle with area, as the scene reader judges polygons: twice its
 * area above 1e-9 of the square of its size. */
int gen_tri_ok(vec3 a, vec3 b, vec3 c);

/*
 * The polygons of cell (i, j), corners in the order (s0,t0) (s1,t0)
 * (s1,t1) (s0,t1), so the normal follows dP/ds x dP/dt.  Coincident
 * corners (a pole, a seam) leave a triangle; a cell that is not planar
 * (a corner further than 1e-6 of its size from the plane through its
 * centroid), or any cell when triangles_only, is split in two along its
 * shorter diagonal.  Returns the number of polygons (0 to 2).
 */
int gen_cell_polys(const gen_grid *g, long i, long j, int triangles_only,
	gen_poly out[2]);

/* A value as the output writes it (%.12g), so what is computed from the
 * vertices is computed from what a renderer reads. */
double gen_as_written(double x);

/* Triangle p as written, and its normal e1 x e2 (not unit); 0 when it
 * keeps an area after rounding, -1 when not. */
int gen_written_tri(const gen_grid *g, const gen_poly *p, vec3 v[3],
	vec3 *nf);

/* The surface without offset at (s, t); a status (and message) where it
 * is not defined. */
typedef int (*gen_surf_fn)(void *ud, double s, double t, vec3 *p,
	err_rec *e);

/* Vertex normals: unit, or absent (have[k] 0) where the surface's own
 * normal is undefined and no triangle touches the point. */
typedef struct gen_normals {
	vec3 *n;
	unsigned char *have;
} gen_normals;

/*
 * The vertex normals of the grid from the surface's derivatives (central
 * differences, one-sided of second order at the ends of [0, 1] or where
 * the surface is undefined on one side); where those fail (a pole, a
 * collapsed edge: a derivative below 1e-7 of scale, the surface's size,
 * or the two nearly parallel), the normalised sum of the unit normals of
 * the triangles at the point, gathered over the grid points the cells
 * merge into it.  Free with gen_normals_free (also after an error).
 */
int gen_vertex_normals(const gen_grid *g, gen_surf_fn surf, void *ud,
	double scale, gen_normals *nm, err_rec *e);
void gen_normals_free(gen_normals *nm);

/* A smoothed triangle: its corners as written, the barycentric
 * coordinates of a point P of its plane, b_k = w[k].P + w0[k] (k = 1, 2
 * for corners 1, 2), and the shading normals at the corners. */
typedef struct gen_tri {
	vec3 v[3];
	vec3 w[2];
	double w0[2];
	vec3 n[3];
} gen_tri;

/* Triangle p (which gen_written_tri accepts) with the normals nm; a
 * corner normal on the face's other side (a fold) is the face's. */
void gen_smooth_tri(const gen_grid *g, const gen_normals *nm,
	const gen_poly *p, gen_tri *t);

/* ---- surfaces of revolution ---------------------------------------------- */

/* A step's normal in the profile's (radial, z) plane, oriented as the
 * primitive written for it: (dz, -dr) normalised (outward for a cone or
 * cylinder, inward for a cup or tube). */
typedef struct gen_seg {
	int ok;                 /* a cone, cup, cylinder or tube (rings stay
	                           flat: creases for their neighbours) */
	double m[2];            /* its own normal */
	double n0[2], n1[2];    /* smoothed normals at its two ends */
} gen_seg;

/*
 * The normals of steps 1..nseg of the profile z[0..nseg], r[0..nseg]
 * (steps below eps are rounding): neighbours whose normals differ by at
 * most 60 degrees share the normalised sum of their normals at their
 * joint; where a step ends on the axis it goes on as its mirror image, so
 * a smooth pole has the axis as its normal and a sharp apex its crease.
 */
void gen_rev_normals(const double *z, const double *r, long nseg,
	double eps, gen_seg *sn);

/* 1 when a step's end normals differ from its own (it needs a texfunc). */
int gen_rev_smoothed(const gen_seg *s);

#endif
