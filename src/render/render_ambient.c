/*
 * render_ambient.c -- the irradiance cache: Ward's interpolation of
 * hemisphere samples taken at a few points, with rotational and
 * translational gradients.
 *
 * A record holds, at point p with normal n, the cosine-weighted mean
 * radiance over the hemisphere (irradiance / pi), the harmonic mean
 * distance R of what its rays hit, and the gradients of that mean for a
 * turn of the normal and a move of the point.  Elsewhere the value is
 * the mean of the records near enough, each extrapolated by its
 * gradients, weighted by
 *
 *   w = 1 / eps,  eps = |x - p| / R + sqrt(1 - n(x) . n),
 *
 * and a record counts only where eps < a (-aa).  R is clamped to
 * [Rmin, 64 Rmin] (Rmin = scene size / (a -ar), so no two records need to
 * be nearer than size / -ar) and to half the scene size.
 *
 * The gradients come from the same samples, taken on an M x N grid of
 * cells in (sin^2 theta, phi), M about sqrt(n / pi):
 *   turning the normal from n_record to n changes the mean by
 *     (1 / MN) sum L tan theta (n x w) / |n x w|  . (n_record x n),
 *     w the cell centre's direction, tan theta the ring's mean;
 *   moving the point by dx changes which cell sees what: a ring boundary
 *   at theta_j sweeps L_j - L_{j-1} over a cosine-weighted solid angle
 *   (2 pi / N) sin theta cos^2 theta |dx| cos(phi - phi_dx) / r, an
 *   azimuth boundary L_k - L_{k-1} over (sin theta_+ - sin theta_-)
 *   |dx_perp| / r, r the nearer of the two cells' hit distances.
 *
 * Determinism: render_image fills the cache in waves of tiles; the
 * tiles of a wave read the records of earlier waves and add their own to
 * a private cache, merged in tile order when the wave ends.  So the
 * records and the picture do not depend on the thread count.
 */
#include "render_int.h"

#include <stdlib.h>
#include <string.h>

#define AMB_MAX_DEPTH 40        /* octree levels */
#define AMB_DEEP_MIN_DIVS 16    /* fewest rays for a record past the first
                                   bounce */

typedef struct amb_node {
	int child[8];           /* 0: none (node 0 is the root) */
	int *rec;               /* records kept here */
	int nrec, caprec;
} amb_node;

struct rt_amb_cache {
	vec3 lo;                /* root cube */
	double size;
	amb_node *nodes;
	int nnodes, capnodes;
	rt_amb_rec *recs;
	int nrecs, caprecs;
};

rt_amb_cache *
rt_amb_new(vec3 lo, double size)
{
	rt_amb_cache *a = calloc(1, sizeof *a);

	if (a == NULL)
		return NULL;
	a->lo = lo;
	a->size = size;
	a->nodes = calloc(1, sizeof *a->nodes);
	if (a->nodes == NULL) {
		free(a);
		return NULL;
	}
	a->nnodes = a->capnodes = 1;
	return a;
}

rt_amb_cache *
rt_amb_new_like(const rt_amb_cache *a)
{
	return rt_amb_new(a->lo, a->size);
}

void
rt_amb_free(rt_amb_cache *a)
{
	int i;

	if (a == NULL)
		return;
	for (i = 0; i < a->nnodes; i++)
		free(a->nodes[i].rec);
	free(a->nodes);
	free(a->recs);
	free(a);
}

int
rt_amb_count(const rt_amb_cache *a)
{
	return a != NULL ? a->nrecs : 0;
}

const rt_amb_rec *
rt_amb_get(const rt_amb_cache *a, int i)
{
	return &a->recs[i];
}

static int
node_add_rec(amb_node *nd, int r)
{
	if (nd->nrec == nd->caprec) {
		int nc = nd->caprec ? 2 * nd->caprec : 4;
		int *nr = realloc(nd->rec, (size_t)nc * sizeof *nr);

		if (nr == NULL)
			return -1;
		nd->rec = nr;
		nd->caprec = nc;
	}
	nd->rec[nd->nrec++] = r;
	return 0;
}

static int
new_node(rt_amb_cache *a)
{
	if (a->nnodes == a->capnodes) {
		int nc = 2 * a->capnodes;
		amb_node *nn = realloc(a->nodes, (size_t)nc * sizeof *nn);

		if (nn == NULL)
			return -1;
		a->nodes = nn;
		a->capnodes = nc;
	}
	memset(&a->nodes[a->nnodes], 0, sizeof *a->nodes);
	return a->nnodes++;
}

/* File record r, whose influence reaches q from its point, in every node
 * of the deepest level whose cells are at least 2 q wide that its box
 * overlaps (at most 8). */
static int
insert_at(rt_amb_cache *a, int node, vec3 lo, double size, int depth, int r,
	double q)
{
	const vec3 p = a->recs[r].p;
	double half = size / 2;
	int k;

	if (half < 2 * q || depth >= AMB_MAX_DEPTH)
		return node_add_rec(&a->nodes[node], r);
	for (k = 0; k < 8; k++) {
		vec3 clo = v3(lo.x + (k & 1 ? half : 0), lo.y + (k & 2 ? half : 0),
			lo.z + (k & 4 ? half : 0));
		int ch;

		if (p.x + q < clo.x || p.x - q > clo.x + half ||
		    p.y + q < clo.y || p.y - q > clo.y + half ||
		    p.z + q < clo.z || p.z - q > clo.z + half)
			continue;
		ch = a->nodes[node].child[k];
		if (ch == 0) {
			if ((ch = new_node(a)) < 0)
				return -1;
			a->nodes[node].child[k] = ch;
		}
		if (insert_at(a, ch, clo, half, depth + 1, r, q) != 0)
			return -1;
	}
	return 0;
}

/* Keep a copy of rec; -1 when out of memory (the record is then only
 * used where it was made). */
int
rt_amb_insert(rt_amb_cache *a, const rt_amb_rec *rec, double acc)
{
	const vec3 p = rec->p;
	double q = acc * rec->rad;
	int r;

	if (a->nrecs == a->caprecs) {
		int nc = a->caprecs ? 2 * a->caprecs : 256;
		rt_amb_rec *nr = realloc(a->recs, (size_t)nc * sizeof *nr);

		if (nr == NULL)
			return -1;
		a->recs = nr;
		a->caprecs = nc;
	}
	r = a->nrecs++;
	a->recs[r] = *rec;
	/* outside the root cube (it holds the scene's bounds): the root */
	if (p.x < a->lo.x || p.y < a->lo.y || p.z < a->lo.z ||
	    p.x > a->lo.x + a->size || p.y > a->lo.y + a->size ||
	    p.z > a->lo.z + a->size)
		return node_add_rec(&a->nodes[0], r);
	return insert_at(a, 0, a->lo, a->size, 0, r, q);
}

/* Add the records of src to dst, in src's order. */
int
rt_amb_merge(rt_amb_cache *dst, const rt_amb_cache *src, double acc)
{
	int i;

	for (i = 0; i < src->nrecs; i++)
		if (rt_amb_insert(dst, &src->recs[i], acc) != 0)
			return -1;
	return 0;
}

/* Add what record r says at (x, n) to sum, weighted, if it applies. */
static void
consider(const rt_amb_rec *r, vec3 x, vec3 n, int level, double acc,
	double sum[3], double *wsum)
{
	vec3 dx = v3_sub(x, r->p), nn = v3_add(n, r->n), rot;
	double nd = v3_dot(n, r->n), eps, w, ext[3];
	int i;

	if (r->level > level || nd <= 0)
		return;
	eps = v3_len(dx) / r->rad + sqrt(fmax(0, 1 - nd));
	if (eps >= acc)
		return;
	/* a record in front of the point sees what the point may not */
	if (v3_dot(dx, nn) * 0.5 < -0.05 * r->rad)
		return;
	rot = v3_cross(r->n, n);
	for (i = 0; i < 3; i++) {
		ext[i] = r->val[i] + v3_dot(r->grot[i], rot) +
			v3_dot(r->gpos[i], dx);
		if (ext[i] < 0)
			ext[i] = 0;
	}
	w = 1 / fmax(eps, 1e-9);
	for (i = 0; i < 3; i++)
		sum[i] += w * ext[i];
	*wsum += w;
}

void
rt_amb_lookup(const rt_amb_cache *a, vec3 x, vec3 n, int level, double acc,
	double sum[3], double *wsum)
{
	vec3 lo = a->lo;
	double size = a->size;
	int node = 0, depth, i;

	for (depth = 0;; depth++) {
		const amb_node *nd = &a->nodes[node];
		double half = size / 2;
		int k = 0;

		for (i = 0; i < nd->nrec; i++)
			consider(&a->recs[nd->rec[i]], x, n, level, acc, sum, wsum);
		if (depth >= AMB_MAX_DEPTH)
			return;
		if (x.x > lo.x + half) {
			k |= 1;
			lo.x += half;
		}
		if (x.y > lo.y + half) {
			k |= 2;
			lo.y += half;
		}
		if (x.z > lo.z + half) {
			k |= 4;
			lo.z += half;
		}
		if ((node = nd->child[k]) == 0)
			return;
		size = half;
	}
}

/* ---- making a record ----------------------------------------------------- */

/* The grid of an n-ray record: M rings in sin^2 theta, N azimuths. */
static void
amb_grid(int n, int *m, int *nphi)
{
	int mm = (int)(sqrt(n / NUM_PI) + 0.5);

	if (mm < 1)
		mm = 1;
	*m = mm;
	*nphi = n / mm > 0 ? n / mm : 1;
}

static vec3
hemi_dir(vec3 n, vec3 u, vec3 v, double sin2, double phi)
{
	double st = sqrt(sin2), ct = sqrt(fmax(0, 1 - sin2));

	return v3_add(v3_scale(n, ct), v3_add(v3_scale(u, st * cos(phi)),
		v3_scale(v, st * sin(phi))));
}

int
rt_amb_record(rt_thread *t, vec3 p, vec3 n, int level, int ndiv, int depth,
	double weight, int crtype, int skip, rt_amb_rec *rec)
{
	int m, nphi, j, k, ch;
	double *lum, *dist, invsum = 0, total;
	vec3 u, v;

	amb_grid(ndiv, &m, &nphi);
	lum = malloc((size_t)m * (size_t)nphi * 4 * sizeof *lum);
	if (lum == NULL)
		return -1;
	dist = lum + 3 * (size_t)m * (size_t)nphi;
	memset(rec, 0, sizeof *rec);
	rec->p = p;
	rec->n = n;
	rec->level = level;
	rt_frame(n, &u, &v);
	for (j = 0; j < m; j++)
		for (k = 0; k < nphi; k++) {
			double s2 = (j + rt_rand(&t->rng)) / m;
			double phi = 2 * NUM_PI * (k + rt_rand(&t->rng)) / nphi;
			double *l = lum + 3 * ((size_t)j * nphi + k), r;

			t->st.ambient++;
			rt_trace_dist(t, p, hemi_dir(n, u, v, s2, phi), depth + 1,
				weight, crtype | RT_CR_AMBIENT, level + 1, skip, l, &r);
			dist[(size_t)j * nphi + k] = r;
			if (r < HUGE_VAL && r > 0)
				invsum += 1 / r;
			for (ch = 0; ch < 3; ch++)
				rec->val[ch] += l[ch];
		}
	total = (double)m * nphi;
	for (ch = 0; ch < 3; ch++)
		rec->val[ch] /= total;

	/* the gradients, from cell centres */
	for (j = 0; j < m; j++) {
		double s2c = (j + 0.5) / m;
		double s2lo = (double)j / m, stlo = sqrt(s2lo);
		double ctlo2 = 1 - s2lo, s2hi = (double)(j + 1) / m;
		double sthi = sqrt(s2hi);
		/* the ring's mean of tan theta over sin^2 theta, exactly: the
		 * centre's would miss the last ring's by a factor 1 / sqrt 2 */
		double tanm = m * (asin(sthi) - sqrt(s2hi * (1 - s2hi)) -
			asin(stlo) + sqrt(s2lo * ctlo2));

		for (k = 0; k < nphi; k++) {
			size_t i = (size_t)j * nphi + k;
			size_t ik = (size_t)j * nphi + (k + nphi - 1) % nphi;
			double phic = 2 * NUM_PI * (k + 0.5) / nphi;
			double phib = 2 * NUM_PI * k / nphi;
			vec3 wc = hemi_dir(n, u, v, s2c, phic);
			vec3 rot = v3_scale(v3_cross(n, wc), tanm /
				(sqrt(s2c) * total));
			vec3 uk = v3_add(v3_scale(u, cos(phic)), v3_scale(v, sin(phic)));
			vec3 vb = v3_add(v3_scale(u, -sin(phib)), v3_scale(v, cos(phib)));
			double rmin;

			for (ch = 0; ch < 3; ch++)
				rec->grot[ch] = v3_add(rec->grot[ch],
					v3_scale(rot, lum[3 * i + ch]));
			/* the azimuth boundary with cell k - 1 */
			rmin = fmin(dist[i], dist[ik]);
			if (nphi > 1 && rmin < HUGE_VAL && rmin > 0) {
				double f = (sthi - stlo) / (rmin * NUM_PI);

				for (ch = 0; ch < 3; ch++)
					rec->gpos[ch] = v3_add(rec->gpos[ch], v3_scale(vb,
						f * (lum[3 * i + ch] - lum[3 * ik + ch])));
			}
			/* the ring boundary with cell j - 1 */
			if (j > 0) {
				size_t ij = i - (size_t)nphi;

				rmin = fmin(dist[i], dist[ij]);
				if (rmin < HUGE_VAL && rmin > 0) {
					double f = 2 * stlo * ctlo2 / (nphi * rmin);

					for (ch = 0; ch < 3; ch++)
						rec->gpos[ch] = v3_add(rec->gpos[ch],
							v3_scale(uk, f * (lum[3 * i + ch] -
							lum[3 * ij + ch])));
				}
			}
		}
	}
	free(lum);
	rec->rad = invsum > 0 ? total / invsum : HUGE_VAL;
	return 0;
}

/* Clamp a record's radius to the cache's range and its gradients so that
 * they change the value by at most itself within reach. */
static void
amb_clamp(const render_ctx *c, rt_amb_rec *r)
{
	double rad = r->rad, lim;
	int ch;

	if (rad > c->amb_rmax)
		rad = c->amb_rmax;
	if (rad < c->amb_rmin) {
		/* a record spread wider than its samples say: its position
		 * gradient would extrapolate too far */
		double s = rad / c->amb_rmin;

		for (ch = 0; ch < 3; ch++)
			r->gpos[ch] = v3_scale(r->gpos[ch], s);
		rad = c->amb_rmin;
	}
	r->rad = rad;
	lim = c->o.aa * rad;
	for (ch = 0; ch < 3; ch++) {
		double g = v3_len(r->gpos[ch]) * lim;

		if (g > r->val[ch] && g > 0)
			r->gpos[ch] = v3_scale(r->gpos[ch], r->val[ch] / g);
		g = v3_len(r->grot[ch]) * c->o.aa;
		if (g > r->val[ch] && g > 0)
			r->grot[ch] = v3_scale(r->grot[ch], r->val[ch] / g);
	}
}

void
rt_amb_value(rt_thread *t, vec3 p, vec3 n, int depth, double weight,
	int crtype, int level, int skip, double val[3])
{
	const render_ctx *c = t->c;
	double sum[3] = { 0, 0, 0 }, wsum = 0;
	rt_amb_rec rec;
	int ndiv = c->o.ad;

	if (t->amb_read != NULL)
		rt_amb_lookup(t->amb_read, p, n, level, c->o.aa, sum, &wsum);
	if (t->amb_write != NULL)
		rt_amb_lookup(t->amb_write, p, n, level, c->o.aa, sum, &wsum);
	if (wsum > 0) {
		t->st.amb_reused++;
		val[0] = sum[0] / wsum;
		val[1] = sum[1] / wsum;
		val[2] = sum[2] / wsum;
		return;
	}
	/* past the first bounce a record counts for less: fewer rays */
	if (level > 0) {
		double d = ceil(c->o.ad * weight);

		ndiv = d < c->o.ad ? (int)d : c->o.ad;
		if (ndiv < AMB_DEEP_MIN_DIVS)
			ndiv = c->o.ad < AMB_DEEP_MIN_DIVS ? c->o.ad :
				AMB_DEEP_MIN_DIVS;
	}
	if (rt_amb_record(t, p, n, level, ndiv, depth, weight, crtype, skip,
		&rec) != 0) {
		val[0] = val[1] = val[2] = 0;
		return;
	}
	t->st.amb_records++;
	memcpy(val, rec.val, sizeof rec.val);
	amb_clamp(c, &rec);
	if (t->amb_write != NULL)
		(void)rt_amb_insert(t->amb_write, &rec, c->o.aa);
}
