/*
 * render_geom.c -- ray intersection with Radiance's surfaces and the
 * bounding volume hierarchy over them.
 */
#include "render_int.h"

#include <stdlib.h>
#include <string.h>

/* Leaves hold at most this many primitives. */
#define BVH_LEAF 4
#define BVH_STACK 128
/* Splits are chosen by the surface area heuristic over this many bins of
 * centroids; deeper than BVH_SAH_DEPTH levels (the traversal stack's limit
 * leaves room for twice as many) the median split keeps the tree shallow
 * whatever the scene. */
#define BVH_BINS 16
#define BVH_SAH_DEPTH 48
/* Fewer prims than this are split at the median (measured: the heuristic
 * made a ten-prim scene slower). */
#define BVH_SAH_MIN 16

void
rt_frame(vec3 n, vec3 *u, vec3 *v)
{
	/* pick the axis least aligned with n to stay well conditioned */
	vec3 a = fabs(n.x) < 0.6 ? v3(1, 0, 0) :
		fabs(n.y) < 0.6 ? v3(0, 1, 0) : v3(0, 0, 1);

	*u = v3_cross(a, n);
	v3_normalize(u);
	*v = v3_cross(n, *u);
}

int
rt_poly_inside(const double *pv, int nv, double x, double y)
{
	int i, j, in = 0;

	for (i = 0, j = nv - 1; i < nv; j = i++) {
		double xi = pv[2 * i], yi = pv[2 * i + 1];
		double xj = pv[2 * j], yj = pv[2 * j + 1];

		if ((yi > y) != (yj > y) &&
		    x < (xj - xi) * (y - yi) / (yj - yi) + xi)
			in = !in;
	}
	return in;
}

static int
sphere_hit(const rt_prim *p, vec3 o, vec3 d, double tmin, double tmax,
	double *t)
{
	vec3 oc = v3_sub(o, p->c);
	double b = v3_dot(oc, d), c = v3_dot(oc, oc) - p->r * p->r;
	double disc = b * b - c, s, t0, t1;

	if (disc < 0)
		return 0;
	s = sqrt(disc);
	/* stable pair of roots */
	t0 = b > 0 ? -b - s : -b + s;
	t1 = t0 != 0 ? c / t0 : 0;
	if (t0 > t1) {
		double tmp = t0;

		t0 = t1;
		t1 = tmp;
	}
	if (t0 > tmin && t0 < tmax) {
		*t = t0;
		return 1;
	}
	if (t1 > tmin && t1 < tmax) {
		*t = t1;
		return 1;
	}
	return 0;
}

static int
cone_hit(const rt_prim *p, vec3 o, vec3 d, double tmin, double tmax,
	double *t)
{
	vec3 q = v3_sub(o, p->c), a = p->n;
	double qa = v3_dot(q, a), da = v3_dot(d, a);
	vec3 qp = v3_sub(q, v3_scale(a, qa)), dp = v3_sub(d, v3_scale(a, da));
	double k = (p->r1 - p->r0) / p->len, rq = p->r0 + k * qa;
	double A = v3_dot(dp, dp) - k * k * da * da;
	double B = 2 * (v3_dot(qp, dp) - k * rq * da);
	double C = v3_dot(qp, qp) - rq * rq;
	double roots[2];
	int nr = 0, i;

	if (fabs(A) < 1e-14 * (fabs(B) + fabs(C) + 1e-300)) {
		if (B == 0)
			return 0;
		roots[nr++] = -C / B;
	} else {
		double disc = B * B - 4 * A * C, s, r0;

		if (disc < 0)
			return 0;
		s = sqrt(disc);
		r0 = B > 0 ? (-B - s) / (2 * A) : (-B + s) / (2 * A);
		roots[0] = r0;
		roots[1] = r0 != 0 ? C / (A * r0) : -B / A;
		if (roots[0] > roots[1]) {
			double tmp = roots[0];

			roots[0] = roots[1];
			roots[1] = tmp;
		}
		nr = 2;
	}
	for (i = 0; i < nr; i++) {
		double s = qa + roots[i] * da;

		if (roots[i] > tmin && roots[i] < tmax && s >= 0 && s <= p->len &&
		    p->r0 + k * s >= 0) {
			*t = roots[i];
			return 1;
		}
	}
	return 0;
}

static int
plane_t(vec3 c, vec3 n, vec3 o, vec3 d, double tmin, double tmax,
	double *t)
{
	double dn = v3_dot(d, n), tt;

	if (dn == 0)
		return 0;
	tt = v3_dot(v3_sub(c, o), n) / dn;
	if (!(tt > tmin && tt < tmax))
		return 0;
	*t = tt;
	return 1;
}

int
rt_prim_intersect(const rt_prim *p, const double *pv, vec3 o, vec3 d,
	double tmin, double tmax, double *t)
{
	double tt;

	switch (p->kind) {
	case RT_SPHERE:
		return sphere_hit(p, o, d, tmin, tmax, t);
	case RT_CONE:
		return cone_hit(p, o, d, tmin, tmax, t);
	case RT_RING: {
		vec3 x;
		double r2;

		if (!plane_t(p->c, p->n, o, d, tmin, tmax, &tt))
			return 0;
		x = v3_sub(v3_add(o, v3_scale(d, tt)), p->c);
		r2 = v3_dot(x, x);
		if (r2 < p->r0 * p->r0 || r2 > p->r1 * p->r1)
			return 0;
		*t = tt;
		return 1;
	}
	case RT_POLYGON: {
		vec3 x;
		double px, py;

		if (!plane_t(p->c, p->n, o, d, tmin, tmax, &tt))
			return 0;
		x = v3_sub(v3_add(o, v3_scale(d, tt)), p->c);
		px = v3_dot(x, p->u);
		py = v3_dot(x, p->v);
		if (px < p->umin || px > p->umax || py < p->vmin || py > p->vmax)
			return 0;
		if (!rt_poly_inside(pv + 2 * p->vfirst, p->nv, px, py))
			return 0;
		*t = tt;
		return 1;
	}
	}
	return 0;
}

vec3
rt_prim_outward(const rt_prim *p, vec3 x)
{
	vec3 n;

	switch (p->kind) {
	case RT_SPHERE:
		n = v3_sub(x, p->c);
		v3_normalize(&n);
		return n;
	case RT_CONE: {
		vec3 q = v3_sub(x, p->c);
		double s = v3_dot(q, p->n), k = (p->r1 - p->r0) / p->len;
		vec3 w = v3_sub(q, v3_scale(p->n, s)), u;

		if (v3_normalize(&w) != 0)
			rt_frame(p->n, &w, &u);   /* at an apex: any radial */
		/* gradient of |radial| - r(s) */
		n = v3_sub(w, v3_scale(p->n, k));
		v3_normalize(&n);
		return n;
	}
	default:
		return p->n;
	}
}

vec3
rt_prim_normal(const rt_prim *p, vec3 x)
{
	vec3 n = rt_prim_outward(p, x);

	return p->inward ? v3_scale(n, -1) : n;
}

/* ---- BVH ------------------------------------------------------------------ */

typedef struct bvh_build {
	const rt_prim *prims;
	int *order;
	rt_bvh_node *nodes;
	int nnodes, cap;
	int axis;
} bvh_build;

static double
centroid(const rt_prim *p, int axis)
{
	return axis == 0 ? p->lo.x + p->hi.x :
		axis == 1 ? p->lo.y + p->hi.y : p->lo.z + p->hi.z;
}

/* qsort has no context pointer; sort (centroid, index) pairs instead. */
typedef struct keyed {
	double key;
	int prim;
} keyed;

static int
cmp_keyed(const void *a, const void *b)
{
	const keyed *x = a, *y = b;

	if (x->key < y->key)
		return -1;
	if (x->key > y->key)
		return 1;
	return x->prim - y->prim;       /* deterministic order */
}

static vec3
vmin3(vec3 a, vec3 b)
{
	return v3(fmin(a.x, b.x), fmin(a.y, b.y), fmin(a.z, b.z));
}

static vec3
vmax3(vec3 a, vec3 b)
{
	return v3(fmax(a.x, b.x), fmax(a.y, b.y), fmax(a.z, b.z));
}

/* Surface area of a box, up to the factor 2. */
static double
half_area(vec3 lo, vec3 hi)
{
	vec3 d = v3_sub(hi, lo);

	return d.x * d.y + d.y * d.z + d.z * d.x;
}

static double
axis_of(vec3 v, int axis)
{
	return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
}

/*
 * The surface area heuristic over BVH_BINS bins of centroids along axis
 * (centroid range [c0, c0 + ext), ext > 0): the number of prims that go
 * left under the best split, or 0 when no split separates anything.  The
 * prims are reordered, left ones first, keeping their order within each
 * side.
 */
static int
sah_split(bvh_build *b, keyed *tmp, int first, int count, int axis,
	double c0, double ext)
{
	int nb[BVH_BINS] = { 0 }, i, j, best = -1, nleft, k;
	vec3 blo[BVH_BINS], bhi[BVH_BINS], llo, lhi, rlo, rhi;
	double left_area[BVH_BINS], best_cost = HUGE_VAL;
	int left_n[BVH_BINS];

	for (i = 0; i < count; i++) {
		const rt_prim *p = &b->prims[b->order[first + i]];
		double c = centroid(p, axis);

		k = (int)((c - c0) / ext * BVH_BINS);
		k = k < 0 ? 0 : k >= BVH_BINS ? BVH_BINS - 1 : k;
		tmp[i].key = k;
		tmp[i].prim = b->order[first + i];
		if (nb[k]++ == 0) {
			blo[k] = p->lo;
			bhi[k] = p->hi;
		} else {
			blo[k] = vmin3(blo[k], p->lo);
			bhi[k] = vmax3(bhi[k], p->hi);
		}
	}
	/* sweep from the left: areas and counts of bins 0 .. j-1 */
	nleft = 0;
	for (j = 1; j < BVH_BINS; j++) {
		k = j - 1;
		if (nb[k] > 0) {
			llo = nleft == 0 ? blo[k] : vmin3(llo, blo[k]);
			lhi = nleft == 0 ? bhi[k] : vmax3(lhi, bhi[k]);
			nleft += nb[k];
		}
		left_n[j] = nleft;
		left_area[j] = nleft > 0 ? half_area(llo, lhi) : 0;
	}
	/* and from the right, costing each split */
	k = 0;                  /* prims right of the split */
	for (j = BVH_BINS - 1; j >= 1; j--) {
		if (nb[j] > 0) {
			rlo = k == 0 ? blo[j] : vmin3(rlo, blo[j]);
			rhi = k == 0 ? bhi[j] : vmax3(rhi, bhi[j]);
			k += nb[j];
		}
		if (left_n[j] > 0 && k > 0) {
			double cost = left_area[j] * left_n[j] +
				half_area(rlo, rhi) * k;

			if (cost < best_cost) {
				best_cost = cost;
				best = j;
			}
		}
	}
	if (best < 0)
		return 0;
	nleft = 0;
	for (i = 0; i < count; i++)
		if ((int)tmp[i].key < best)
			b->order[first + nleft++] = tmp[i].prim;
	k = nleft;
	for (i = 0; i < count; i++)
		if ((int)tmp[i].key >= best)
			b->order[first + k++] = tmp[i].prim;
	return nleft;
}

/* Fill node idx with prims order[first .. first+count); inner nodes get
 * their two children as consecutive nodes, left at ->first. */
static void
build_node(bvh_build *b, keyed *tmp, int idx, int first, int count,
	int depth)
{
	rt_bvh_node *nd = &b->nodes[idx];
	const rt_prim *p0 = &b->prims[b->order[first]];
	vec3 lo = p0->lo, hi = p0->hi, clo, chi, ext;
	int i, axis, half, left;

	clo = chi = v3(centroid(p0, 0), centroid(p0, 1), centroid(p0, 2));
	for (i = first; i < first + count; i++) {
		const rt_prim *p = &b->prims[b->order[i]];
		vec3 cc = v3(centroid(p, 0), centroid(p, 1), centroid(p, 2));

		lo = vmin3(lo, p->lo);
		hi = vmax3(hi, p->hi);
		clo = vmin3(clo, cc);
		chi = vmax3(chi, cc);
	}
	nd->lo = lo;
	nd->hi = hi;
	if (count <= BVH_LEAF) {
		nd->first = first;
		nd->count = count;
		return;
	}
	ext = v3_sub(chi, clo);
	axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
	half = 0;
	if (count > BVH_SAH_MIN && depth < BVH_SAH_DEPTH &&
	    axis_of(ext, axis) > 0)
		half = sah_split(b, tmp, first, count, axis,
			axis_of(clo, axis), axis_of(ext, axis) * (1 + 1e-12));
	if (half == 0) {
		/* median split along the widest spread of centroids */
		for (i = 0; i < count; i++) {
			tmp[i].key = centroid(&b->prims[b->order[first + i]], axis);
			tmp[i].prim = b->order[first + i];
		}
		qsort(tmp, (size_t)count, sizeof *tmp, cmp_keyed);
		for (i = 0; i < count; i++)
			b->order[first + i] = tmp[i].prim;
		half = count / 2;
	}
	left = b->nnodes;
	b->nnodes += 2;
	nd->first = left;
	nd->count = 0;
	build_node(b, tmp, left, first, half, depth + 1);
	build_node(b, tmp, left + 1, first + half, count - half, depth + 1);
}

int
rt_bvh_build(rt_bvh *bv, const rt_prim *prims, int n)
{
	bvh_build b;
	keyed *tmp;
	int i;

	memset(bv, 0, sizeof *bv);
	if (n == 0)
		return ERR_OK;
	b.prims = prims;
	b.order = malloc((size_t)n * sizeof *b.order);
	b.cap = 2 * n;
	b.nodes = malloc((size_t)b.cap * sizeof *b.nodes);
	tmp = malloc((size_t)n * sizeof *tmp);
	if (b.order == NULL || b.nodes == NULL || tmp == NULL) {
		free(b.order);
		free(b.nodes);
		free(tmp);
		return ERR_NOMEM;
	}
	for (i = 0; i < n; i++)
		b.order[i] = i;
	b.nnodes = 1;
	build_node(&b, tmp, 0, 0, n, 0);
	free(tmp);
	bv->nodes = b.nodes;
	bv->nnodes = b.nnodes;
	bv->order = b.order;
	bv->nprims = n;
	return ERR_OK;
}

void
rt_bvh_free(rt_bvh *b)
{
	free(b->nodes);
	free(b->order);
	memset(b, 0, sizeof *b);
}

/* fmin and fmax with their NaN rule (a NaN loses), inlined: the libm
 * calls were a third of the time of a shadow-ray-bound render.  A NaN
 * comes from 0 * inf, a ray in a slab's plane. */
static inline double
min_num(double a, double b)
{
	return b < a || a != a ? b : a;
}

static inline double
max_num(double a, double b)
{
	return b > a || a != a ? b : a;
}

static int
box_hit(const rt_bvh_node *nd, vec3 o, vec3 inv, double tmin, double tmax)
{
	double t0, t1, a, b;

	a = (nd->lo.x - o.x) * inv.x;
	b = (nd->hi.x - o.x) * inv.x;
	t0 = min_num(a, b);
	t1 = max_num(a, b);
	a = (nd->lo.y - o.y) * inv.y;
	b = (nd->hi.y - o.y) * inv.y;
	t0 = max_num(t0, min_num(a, b));
	t1 = min_num(t1, max_num(a, b));
	a = (nd->lo.z - o.z) * inv.z;
	b = (nd->hi.z - o.z) * inv.z;
	t0 = max_num(t0, min_num(a, b));
	t1 = min_num(t1, max_num(a, b));
	/* a little slack so rounding never loses a hit on a box face */
	return t1 * (1 + 1e-12) >= t0 && t1 >= tmin && t0 <= tmax;
}

static vec3
inverse_dir(vec3 d)
{
	/* 1/0 = inf is what the slab test wants; avoid -0 giving -inf */
	return v3(1.0 / (d.x == 0 ? 0.0 : d.x), 1.0 / (d.y == 0 ? 0.0 : d.y),
		1.0 / (d.z == 0 ? 0.0 : d.z));
}

int
rt_bvh_closest(const rt_bvh *b, const rt_prim *prims, const double *pv,
	vec3 o, vec3 d, double tmin, double tmax, int skip, rt_hit *h)
{
	int stack[BVH_STACK], sp = 0, found = 0;
	vec3 inv = inverse_dir(d);

	if (b->nnodes == 0)
		return 0;
	stack[sp++] = 0;
	while (sp > 0) {
		const rt_bvh_node *nd = &b->nodes[stack[--sp]];
		int i;

		if (!box_hit(nd, o, inv, tmin, tmax))
			continue;
		if (nd->count > 0) {
			for (i = nd->first; i < nd->first + nd->count; i++) {
				int pi = b->order[i];
				double t;

				if (pi == skip)
					continue;
				if (rt_prim_intersect(&prims[pi], pv, o, d, tmin, tmax,
					&t)) {
					tmax = t;
					h->t = t;
					h->prim = pi;
					found = 1;
				}
			}
		} else if (sp + 2 <= BVH_STACK) {
			stack[sp++] = nd->first;
			stack[sp++] = nd->first + 1;
		}
	}
	return found;
}

int
rt_bvh_any(const rt_bvh *b, const rt_prim *prims, const double *pv,
	vec3 o, vec3 d, double tmin, double tmax, int skip1, int skip2)
{
	int stack[BVH_STACK], sp = 0;
	vec3 inv = inverse_dir(d);

	if (b->nnodes == 0)
		return 0;
	stack[sp++] = 0;
	while (sp > 0) {
		const rt_bvh_node *nd = &b->nodes[stack[--sp]];
		int i;

		if (!box_hit(nd, o, inv, tmin, tmax))
			continue;
		if (nd->count > 0) {
			for (i = nd->first; i < nd->first + nd->count; i++) {
				int pi = b->order[i];
				double t;

				if (pi == skip1 || pi == skip2)
					continue;
				if (rt_prim_intersect(&prims[pi], pv, o, d, tmin, tmax,
					&t))
					return 1;
			}
		} else if (sp + 2 <= BVH_STACK) {
			stack[sp++] = nd->first;
			stack[sp++] = nd->first + 1;
		}
	}
	return 0;
}
