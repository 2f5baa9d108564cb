/*
 * render.c -- setting up a scene for tracing (primitives, materials, light
 * sources, the analysis of which effects it needs) and the pixel loop over
 * a row queue shared by the threads.
 */
#include "render_int.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cal/cal.h"

#define RT_MAX_THREADS 256

void
render_opts_default(render_opts *o)
{
	memset(o, 0, sizeof *o);
	o->samples = 1;
	o->threads = 0;
	o->ab = 0;
	o->ad = 64;
	o->aa = 0.2;
	o->ar = 64;
	o->st = 0.15;
	o->light_samples = 4;
	o->lr = 7;
	o->lw = 1e-4;
	o->seed = 0;
	o->raypath = ".";
}

static __attribute__((format(printf, 2, 3))) void
add_plan(render_ctx *c, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	if (c->nplan >= RT_PLAN_MAX)
		return;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	c->plan[c->nplan] = strdup(buf);
	if (c->plan[c->nplan] != NULL)
		c->nplan++;
}

static vec3
vget(const double *a)
{
	return v3(a[0], a[1], a[2]);
}

static void
bounds_sphere(rt_prim *p, vec3 c, double r)
{
	p->lo = v3(c.x - r, c.y - r, c.z - r);
	p->hi = v3(c.x + r, c.y + r, c.z + r);
}

/* Polygon: Newell normal, plane through the vertex centroid, 2-D vertices
 * in an in-plane frame. */
static void
make_polygon(rt_prim *p, const scene_prim *sp, double *pv)
{
	int i, nv = sp->nreal / 3;
	vec3 n = v3(0, 0, 0), cen = v3(0, 0, 0), e;
	double area = 0;

	for (i = 0; i < nv; i++) {
		vec3 a = vget(sp->real + 3 * i), b = vget(sp->real + 3 * ((i + 1) % nv));

		n.x += (a.y - b.y) * (a.z + b.z);
		n.y += (a.z - b.z) * (a.x + b.x);
		n.z += (a.x - b.x) * (a.y + b.y);
		cen = v3_add(cen, a);
	}
	v3_normalize(&n);
	cen = v3_scale(cen, 1.0 / nv);
	/* first axis along the longest edge from vertex 0 side */
	e = v3_sub(vget(sp->real + 3), vget(sp->real));
	e = v3_sub(e, v3_scale(n, v3_dot(e, n)));
	if (v3_normalize(&e) != 0)
		rt_frame(n, &e, &p->v);
	p->kind = RT_POLYGON;
	p->flat = 1;
	p->n = n;
	p->c = cen;
	p->u = e;
	p->v = v3_cross(n, e);
	p->nv = nv;
	p->umin = p->vmin = HUGE_VAL;
	p->umax = p->vmax = -HUGE_VAL;
	p->lo = v3(HUGE_VAL, HUGE_VAL, HUGE_VAL);
	p->hi = v3(-HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
	for (i = 0; i < nv; i++) {
		vec3 a = v3_sub(vget(sp->real + 3 * i), cen), q;
		double x = v3_dot(a, p->u), y = v3_dot(a, p->v);

		pv[2 * i] = x;
		pv[2 * i + 1] = y;
		p->umin = fmin(p->umin, x);
		p->umax = fmax(p->umax, x);
		p->vmin = fmin(p->vmin, y);
		p->vmax = fmax(p->vmax, y);
		q = v3_add(cen, v3_add(v3_scale(p->u, x), v3_scale(p->v, y)));
		p->lo = v3(fmin(p->lo.x, q.x), fmin(p->lo.y, q.y), fmin(p->lo.z, q.z));
		p->hi = v3(fmax(p->hi.x, q.x), fmax(p->hi.y, q.y), fmax(p->hi.z, q.z));
	}
	for (i = 0; i < nv; i++) {
		int j = (i + 1) % nv;

		area += pv[2 * i] * pv[2 * j + 1] - pv[2 * j] * pv[2 * i + 1];
	}
	p->area = fabs(area) / 2;
}

/* Does a texture apply to a surface whose chain starts at modifier m and
 * ends at material mat (between them, or modifying the material)? */
static int
has_texture(const scene *s, int m, int mat)
{
	return m != mat || (mat >= 0 && s->mat[mat].modifier >= 0);
}

static int
build_prims(render_ctx *c, err_rec *e)
{
	const scene *s = c->s;
	int i, npv = 0, n = 0;
	double scale = 0;

	for (i = 0; i < s->nsurf; i++)
		if (s->surf[i].kind == SCENE_POLYGON)
			npv += s->surf[i].nreal / 3;
	c->prims = calloc((size_t)s->nsurf + 1, sizeof *c->prims);
	c->pv = malloc(2 * ((size_t)npv + 1) * sizeof *c->pv);
	if (c->prims == NULL || c->pv == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for the scene");
	npv = 0;
	for (i = 0; i < s->nsurf; i++) {
		const scene_prim *sp = &s->surf[i];
		const double *a = sp->real;
		rt_prim *p = &c->prims[n];

		p->surf = i;
		p->mat = scene_chain_material(s, sp->modifier);
		p->textured = has_texture(s, sp->modifier, p->mat);
		switch (sp->kind) {
		case SCENE_SPHERE:
		case SCENE_BUBBLE:
			p->kind = RT_SPHERE;
			p->inward = sp->kind == SCENE_BUBBLE;
			p->c = vget(a);
			p->r = a[3];
			p->area = 4 * NUM_PI * p->r * p->r;
			bounds_sphere(p, p->c, p->r);
			break;
		case SCENE_POLYGON:
			p->vfirst = npv;
			make_polygon(p, sp, c->pv + 2 * npv);
			npv += p->nv;
			break;
		case SCENE_CONE:
		case SCENE_CUP:
		case SCENE_CYLINDER:
		case SCENE_TUBE: {
			vec3 p0 = vget(a), p1 = vget(a + 3), lo0, hi0;
			int cyl = sp->kind == SCENE_CYLINDER || sp->kind == SCENE_TUBE;

			p->kind = RT_CONE;
			p->inward = sp->kind == SCENE_CUP || sp->kind == SCENE_TUBE;
			p->c = p0;
			p->n = v3_sub(p1, p0);
			p->len = v3_len(p->n);
			p->n = v3_scale(p->n, 1 / p->len);
			p->r0 = a[6];
			p->r1 = cyl ? a[6] : a[7];
			p->area = NUM_PI * (p->r0 + p->r1) *
				sqrt(num_sq(p->r1 - p->r0) + p->len * p->len);
			bounds_sphere(p, p0, p->r0);
			lo0 = p->lo;
			hi0 = p->hi;
			bounds_sphere(p, p1, p->r1);
			p->lo = v3(fmin(lo0.x, p->lo.x), fmin(lo0.y, p->lo.y),
				fmin(lo0.z, p->lo.z));
			p->hi = v3(fmax(hi0.x, p->hi.x), fmax(hi0.y, p->hi.y),
				fmax(hi0.z, p->hi.z));
			break;
		}
		case SCENE_RING:
			p->kind = RT_RING;
			p->flat = 1;
			p->c = vget(a);
			p->n = vget(a + 3);
			v3_normalize(&p->n);
			p->r0 = fmin(a[6], a[7]);
			p->r1 = fmax(a[6], a[7]);
			p->area = NUM_PI * (p->r1 * p->r1 - p->r0 * p->r0);
			bounds_sphere(p, p->c, p->r1);
			break;
		default:
			continue;       /* distant sources are not in the BVH */
		}
		scale = fmax(scale, fmax(fmax(fabs(p->lo.x), fabs(p->hi.x)),
			fmax(fmax(fabs(p->lo.y), fabs(p->hi.y)),
			fmax(fabs(p->lo.z), fabs(p->hi.z)))));
		n++;
	}
	c->nprims = n;
	c->eps = RT_EPS_REL * fmax(scale, 1e-3);
	if (rt_bvh_build(&c->bvh, c->prims, n) != ERR_OK)
		return err_set(e, ERR_NOMEM, "out of memory for the BVH");
	return ERR_OK;
}

static void mark_alternates(render_ctx *c);

/* The latest modifier called name before modifier i, as Radiance's
 * lastmod finds it (the reader checked that there is one), or -1 for
 * void. */
static int
find_before(const scene *s, int i, const char *name)
{
	int j;

	if (strcmp(name, "void") == 0)
		return -1;
	for (j = i - 1; j >= 0; j--)
		if (strcmp(s->mat[j].name, name) == 0)
			return j;
	return -1;
}

static int
build_mats(render_ctx *c, err_rec *e)
{
	const scene *s = c->s;
	int i;

	c->nmats = s->nmat;
	c->mats = calloc((size_t)s->nmat + 1, sizeof *c->mats);
	if (c->mats == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for materials");
	/* used: every modifier on a surface's chain, including the
	 * textures that modify its material */
	for (i = 0; i < s->nsurf; i++) {
		int m;

		for (m = s->surf[i].modifier; m >= 0; m = s->mat[m].modifier)
			c->mats[m].used = 1;
	}
	for (i = 0; i < s->nmat; i++) {
		const scene_prim *sp = &s->mat[i];
		rt_mat *m = &c->mats[i];
		const double *a = sp->real;

		m->def = sp;
		switch (sp->kind) {
		case SCENE_PLASTIC:
		case SCENE_METAL:
			m->kind = sp->kind == SCENE_PLASTIC ? RT_PLASTIC : RT_METAL;
			memcpy(m->col, a, sizeof m->col);
			m->spec = a[3];
			m->alpha2 = a[4] * a[4];
			break;
		case SCENE_MIRROR:
			m->kind = RT_MIRROR;
			memcpy(m->col, a, sizeof m->col);
			break;
		case SCENE_LIGHT:
		case SCENE_GLOW:
			m->kind = sp->kind == SCENE_LIGHT ? RT_LIGHT : RT_GLOW;
			memcpy(m->emit, a, sizeof m->emit);
			m->maxrad = sp->kind == SCENE_GLOW ? a[3] : 0;
			break;
		case SCENE_SPOTLIGHT:
			m->kind = RT_LIGHT;
			memcpy(m->emit, a, sizeof m->emit);
			m->spot = 1;
			m->spot_cos = cos(a[3] / 2 * NUM_DEGREE);
			m->aim = vget(a + 4);
			m->flen = v3_len(m->aim);
			m->aim = v3_scale(m->aim, 1 / m->flen);
			break;
		case SCENE_ILLUM: {
			int j = sp->nstr == 1 ? find_before(s, i, sp->str[0]) : -1;

			m->kind = RT_ILLUM;
			memcpy(m->emit, a, sizeof m->emit);
			m->alt = j >= 0 ? scene_chain_material(s, j) : -1;
			break;
		}
		case SCENE_MIXFUNC:
		case SCENE_MIXTEX:
			m->kind = sp->kind == SCENE_MIXFUNC ? RT_MIXFUNC : RT_MIXTEX;
			m->side[0] = find_before(s, i, sp->str[0]);
			m->side[1] = find_before(s, i, sp->str[1]);
			break;
		case SCENE_PLASFUNC:
		case SCENE_METFUNC:
			m->kind = sp->kind == SCENE_PLASFUNC ? RT_PLASFUNC :
				RT_METFUNC;
			memcpy(m->col, a, sizeof m->col);
			m->spec = a[3];
			break;
		case SCENE_BRTDFUNC:
			m->kind = RT_BRTDFUNC;
			break;
		case SCENE_PLASTIC2:
		case SCENE_METAL2:
			m->kind = sp->kind == SCENE_PLASTIC2 ? RT_PLASTIC2 :
				RT_METAL2;
			memcpy(m->col, a, sizeof m->col);
			m->spec = a[3];
			m->au = a[4];
			m->av = a[5];
			break;
		case SCENE_GLASS:
			m->kind = RT_GLASS;
			memcpy(m->col, a, sizeof m->col);
			m->rindex = sp->nreal == 4 ? a[3] : 1.52;
			break;
		case SCENE_TRANS:
			m->kind = RT_TRANS;
			memcpy(m->col, a, sizeof m->col);
			m->spec = a[3];
			m->alpha2 = a[4] * a[4];
			m->trans = a[5];
			m->tspec = a[6];
			break;
		case SCENE_TEXFUNC:
			m->kind = RT_TEXFUNC;
			break;
		case SCENE_COLORFUNC:
			m->kind = RT_COLORFUNC;
			break;
		case SCENE_BRIGHTFUNC:
			m->kind = RT_BRIGHTFUNC;
			break;
		case SCENE_BRIGHTDATA:
			m->kind = RT_BRIGHTDATA;
			break;
		case SCENE_COLORDATA:
			m->kind = RT_COLORDATA;
			break;
		case SCENE_COLORPICT:
			m->kind = RT_COLORPICT;
			break;
		default:
			return err_set_at(e, ERR_INPUT, sp->loc.file, sp->loc.line,
				"'%s' is not a material", sp->name);
		}
	}
	mark_alternates(c);
	return ERR_OK;
}

/* An illum's alternate material shades every ray not aimed at it, a
 * mixture's sides what they mix; both name modifiers defined before
 * them, so one pass from the last modifier down marks them all. */
static void
mark_alternates(render_ctx *c)
{
	int i, k, m;

	for (i = c->nmats - 1; i >= 0; i--) {
		const rt_mat *x = &c->mats[i];

		if (!x->used)
			continue;
		for (k = 0; k < 3; k++) {
			if (x->kind == RT_ILLUM)
				m = k == 0 ? x->alt : -1;
			else if (x->kind == RT_MIXFUNC || x->kind == RT_MIXTEX)
				m = k < 2 ? x->side[k] : -1;
			else
				m = -1;
			for (; m >= 0; m = c->s->mat[m].modifier)
				c->mats[m].used = 1;
		}
	}
}

static int
is_source_mat(const rt_mat *m)
{
	return m->kind == RT_LIGHT || m->kind == RT_ILLUM ||
		(m->kind == RT_GLOW && m->maxrad > 0);
}

static int
cmp_distant(const void *a, const void *b)
{
	const rt_source *x = a, *y = b;

	if (x->omega != y->omega)
		return x->omega < y->omega ? -1 : 1;
	return x->def < y->def ? -1 : x->def > y->def;
}

static int
build_sources(render_ctx *c, err_rec *e)
{
	const scene *s = c->s;
	int i, prim = 0;

	c->srcs = calloc((size_t)s->nsurf + 1, sizeof *c->srcs);
	c->distant = calloc((size_t)s->nsurf + 1, sizeof *c->distant);
	if (c->srcs == NULL || c->distant == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for light sources");
	for (i = 0; i < s->nsurf; i++) {
		const scene_prim *sp = &s->surf[i];
		int mi = scene_chain_material(s, sp->modifier);
		const rt_mat *m = &c->mats[mi];
		rt_source src;
		int this_prim = prim;

		memset(&src, 0, sizeof src);
		if (sp->kind != SCENE_SOURCE)
			prim++;
		src.mat = mi;
		src.surf = i;
		src.patterned = has_texture(s, sp->modifier, mi);
		src.def = sp;
		src.skip_from = -1;
		if (sp->kind == SCENE_SOURCE) {
			double half = sp->real[3] / 2 * NUM_DEGREE;

			if (m->kind != RT_LIGHT && m->kind != RT_GLOW &&
			    m->kind != RT_ILLUM)
				return err_set_at(e, ERR_INPUT, sp->loc.file,
					sp->loc.line, "source '%s' needs a light, glow "
					"or illum material, not %s '%s'", sp->name,
					scene_kind_name(m->def->kind), m->def->name);
			src.kind = RT_SRC_DISTANT;
			src.prim = -1;
			src.dir = vget(sp->real);
			v3_normalize(&src.dir);
			src.cos_half = cos(half);
			/* 2 pi (1 - cos), without cancellation for small angles */
			src.omega = 4 * NUM_PI * num_sq(sin(half / 2));
			src.centre_only = 2 * half <= RT_DISTANT_SPLIT;
			c->distant[c->ndistant++] = src;
			if (is_source_mat(m))
				c->srcs[c->nsrcs++] = src;
			continue;
		}
		if (!is_source_mat(m))
			continue;
		src.prim = this_prim;
		src.maxrad = m->kind == RT_GLOW ? m->maxrad : 0;
		src.centre = c->prims[this_prim].c;
		switch (sp->kind) {
		case SCENE_SPHERE:
			src.kind = RT_SRC_SPHERE;
			break;
		case SCENE_POLYGON:
			src.kind = RT_SRC_POLYGON;
			break;
		case SCENE_RING:
			src.kind = RT_SRC_RING;
			break;
		case SCENE_CYLINDER:
			src.kind = RT_SRC_CYLINDER;
			src.centre = v3_add(src.centre, v3_scale(
				c->prims[this_prim].n, c->prims[this_prim].len / 2));
			break;
		default:
			return err_set_at(e, ERR_INPUT, sp->loc.file, sp->loc.line,
				"%s '%s' cannot be a light source (%s '%s'): use a "
				"sphere, polygon, ring, cylinder or source",
				scene_kind_name(sp->kind), sp->name,
				scene_kind_name(m->def->kind), m->def->name);
		}
		c->srcs[c->nsrcs++] = src;
	}
	qsort(c->distant, (size_t)c->ndistant, sizeof *c->distant, cmp_distant);
	return ERR_OK;
}

/* Only the lit surface itself could be in the way: a plane never shadows
 * its own points, and the boundary of a convex solid (sphere, cone,
 * cylinder) never shadows light that leaves it outward. */
static void
analyse_shadows(render_ctx *c)
{
	int k;

	for (k = 0; k < c->nsrcs; k++) {
		rt_source *s = &c->srcs[k];
		int others = c->nprims - (s->prim >= 0), i;
		const char *what = s->kind == RT_SRC_DISTANT ? "source" : "light";

		if (others == 0) {
			s->no_shadow = 2;
			add_plan(c, "shadow rays toward %s '%s': off (nothing in the "
				"scene can occlude it)", what, s->def->name);
		} else if (others == 1) {
			for (i = 0; i < c->nprims; i++)
				if (i != s->prim)
					break;
			s->no_shadow = 1;
			s->skip_from = i;
			add_plan(c, "shadow rays toward %s '%s': off from '%s', its "
				"only possible occluder, which cannot shadow itself "
				"(%s)", what, s->def->name,
				c->s->surf[c->prims[i].surf].name, c->prims[i].flat ?
				"it is planar" : "where the light leaves it outward");
		}
	}
}

static void
analyse(render_ctx *c)
{
	int i, spec = 0, glossy = 0;

	for (i = 0; i < c->nmats; i++) {
		const rt_mat *m = &c->mats[i];

		if (!m->used)
			continue;
		switch (m->kind) {
		case RT_MIRROR:
			spec = 1;
			break;
		case RT_PLASTIC:
		case RT_METAL:
			if (m->alpha2 <= RT_FTINY && m->spec > RT_FTINY)
				spec = 1;
			if (m->alpha2 > RT_FTINY && m->spec - RT_FTINY > c->o.st)
				glossy = 1;
			break;
		case RT_PLASTIC2:
		case RT_METAL2:
			if (m->spec > RT_FTINY && m->spec - RT_FTINY > c->o.st)
				glossy = 1;
			break;
		case RT_GLASS:
			spec = 1;
			c->has_trans = 1;
			break;
		case RT_ILLUM:
		case RT_MIXFUNC:
			/* other sources' shadow rays pass it, or meet its
			 * alternate material; a mixture may have a void side */
			c->has_trans = 1;
			break;
		case RT_TRANS: {
			/* what is not reflected specularly: at most 1 - spec */
			double ts = m->trans * m->tspec * (1 - m->spec);

			if (m->alpha2 <= RT_FTINY && (m->spec > RT_FTINY ||
			    ts > RT_FTINY))
				spec = 1;
			if (m->alpha2 <= RT_FTINY && ts > RT_FTINY)
				c->has_trans = 1;
			if (m->alpha2 > RT_FTINY && (m->spec - RT_FTINY > c->o.st ||
			    ts - RT_FTINY > c->o.st))
				glossy = 1;
			break;
		}
		case RT_BRTDFUNC: {
			int j;

			for (j = 0; j < 6; j++)
				if (strcmp(m->def->str[j], "0") != 0)
					spec = 1;
			break;
		}
		default:
			break;
		}
	}
	c->do_direct = c->nsrcs > 0;
	c->do_specular = spec;
	c->do_glossy = glossy;
	c->do_ambient = c->o.ab > 0;
	if (!c->do_direct)
		add_plan(c, "direct light: off (the scene has no light sources)");
	if (!spec)
		add_plan(c, "mirror rays: off (no mirror, glass, smooth plastic, "
			"metal or trans, or BRTDfunc mirror or transmission)");
	if (!glossy)
		add_plan(c, "glossy rays: off (no rough plastic or metal with spec "
			"above -st %g)", c->o.st);
	if (!c->do_ambient)
		add_plan(c, "ambient rays: off (-ab 0)");
	else if (!(c->o.aa > 0))
		add_plan(c, "irradiance cache: off (-aa 0): every ambient value "
			"is sampled");
	if (c->o.simulate_all)
		add_plan(c, "shadow analysis: off (-simulate all): every shadow "
			"ray is traced");
	else
		analyse_shadows(c);
}

/* The irradiance cache: a cube round the scene's bounds, and the record
 * radius range from -aa and -ar (render_ambient.c). */
static int
setup_cache(render_ctx *c, err_rec *e)
{
	vec3 lo = v3(-1, -1, -1), hi = v3(1, 1, 1);
	double size;

	if (!c->do_ambient || !(c->o.aa > 0))
		return ERR_OK;
	if (c->bvh.nnodes > 0) {
		lo = c->bvh.nodes[0].lo;
		hi = c->bvh.nodes[0].hi;
	}
	size = fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
	if (!(size > 0 && isfinite(size)))
		size = 1;
	c->amb_rmax = size / 2;
	c->amb_rmin = c->o.ar > 0 ? size / (c->o.aa * c->o.ar) : 0;
	if (c->o.ar > 0 && RT_AMB_RMAX_FACTOR * c->amb_rmin < c->amb_rmax)
		c->amb_rmax = RT_AMB_RMAX_FACTOR * c->amb_rmin;
	if (c->amb_rmin > c->amb_rmax)
		c->amb_rmin = c->amb_rmax;
	/* a little larger, so that points on the bounds fall inside */
	lo = v3_sub(lo, v3(0.01 * size, 0.01 * size, 0.01 * size));
	c->amb = rt_amb_new(lo, 1.02 * size);
	if (c->amb == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for the irradiance "
			"cache");
	c->amb_on = 1;
	return ERR_OK;
}

static int
check_opts(const render_opts *o, err_rec *e)
{
	if (o->samples < 1 || o->samples > 1 << 20)
		return err_set(e, ERR_INPUT, "samples per pixel %d not in [1, %d]",
			o->samples, 1 << 20);
	if (o->ab < 0 || o->ab > 100)
		return err_set(e, ERR_INPUT, "-ab %d not in [0, 100]", o->ab);
	if (o->ad < 1 || o->ad > 1 << 20)
		return err_set(e, ERR_INPUT, "-ad %d not in [1, %d]", o->ad,
			1 << 20);
	if (o->light_samples < 1 || o->light_samples > 1 << 16)
		return err_set(e, ERR_INPUT, "-ls %d not in [1, %d]",
			o->light_samples, 1 << 16);
	if (o->lr < 0 || o->lr > 1000)
		return err_set(e, ERR_INPUT, "-lr %d not in [0, 1000]", o->lr);
	if (!(o->lw >= 0 && o->lw < 1))
		return err_set(e, ERR_INPUT, "-lw %g not in [0, 1)", o->lw);
	if (o->lr == 0 && !(o->lw > 0))
		return err_set(e, ERR_INPUT, "-lr 0 (no depth limit) needs -lw > 0");
	if (!(o->st >= 0 && o->st <= 1))
		return err_set(e, ERR_INPUT, "-st %g not in [0, 1]", o->st);
	if (!(o->aa >= 0 && o->aa <= 1))
		return err_set(e, ERR_INPUT, "-aa %g not in [0, 1]", o->aa);
	if (o->ar < 0 || o->ar > 1 << 20)
		return err_set(e, ERR_INPUT, "-ar %d not in [0, %d]", o->ar,
			1 << 20);
	if (!(isfinite(o->av[0]) && isfinite(o->av[1]) && isfinite(o->av[2])))
		return err_set(e, ERR_INPUT, "-av must be finite");
	return ERR_OK;
}

int
render_new(render_ctx **out, const scene *s, const render_opts *o,
	err_rec *e)
{
	render_ctx *c;
	int rc;

	*out = NULL;
	if ((rc = check_opts(o, e)) != ERR_OK)
		return rc;
	c = calloc(1, sizeof *c);
	if (c == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	c->s = s;
	c->o = *o;
	c->gmd = brdf_find("ward-gmd");
	if (c->gmd == NULL || c->gmd->lobe == NULL || c->gmd->sample == NULL) {
		render_free(c);
		return err_set(e, ERR_SYSTEM, "the model registry lacks ward-gmd");
	}
	if ((rc = build_mats(c, e)) != ERR_OK ||
	    (rc = build_prims(c, e)) != ERR_OK ||
	    (rc = build_sources(c, e)) != ERR_OK ||
	    (rc = rt_func_prepare(c, e)) != ERR_OK) {
		render_free(c);
		return rc;
	}
	analyse(c);
	if ((rc = setup_cache(c, e)) != ERR_OK) {
		render_free(c);
		return rc;
	}
	*out = c;
	return ERR_OK;
}

void
render_free(render_ctx *c)
{
	int i;

	if (c == NULL)
		return;
	rt_func_free(c);
	rt_amb_free(c->amb);
	rt_bvh_free(&c->bvh);
	free(c->prims);
	free(c->pv);
	free(c->mats);
	free(c->srcs);
	free(c->distant);
	for (i = 0; i < c->nplan; i++)
		free(c->plan[i]);
	for (i = 0; i < c->nwarn; i++)
		free(c->warn[i]);
	free(c);
}

int
render_plan_count(const render_ctx *c)
{
	return c->nplan;
}

const char *
render_plan_line(const render_ctx *c, int i)
{
	return i >= 0 && i < c->nplan ? c->plan[i] : NULL;
}

int
render_warning_count(const render_ctx *c)
{
	return c->nwarn;
}

const char *
render_warning_line(const render_ctx *c, int i)
{
	return i >= 0 && i < c->nwarn ? c->warn[i] : NULL;
}

void
render_get_stats(const render_ctx *c, render_stats *st)
{
	*st = c->st;
}

static void
stats_add(render_stats *a, const render_stats *b)
{
	a->primary += b->primary;
	a->shadow += b->shadow;
	a->shadow_skipped += b->shadow_skipped;
	a->specular += b->specular;
	a->glossy += b->glossy;
	a->ambient += b->ambient;
	a->amb_records += b->amb_records;
	a->amb_reused += b->amb_reused;
	a->func_errors += b->func_errors;
	a->func_error_pixels += b->func_error_pixels;
}

const err_rec *
render_func_error(const render_ctx *c)
{
	return c->func_failed ? &c->func_err : NULL;
}

/* Keep a thread's first fatal function error as the context's first. */
static void
keep_func_error(render_ctx *c, const rt_thread *t)
{
	if (t->func_failed && !c->func_failed) {
		c->func_err = t->func_err;
		c->func_failed = 1;
	}
}

/* ---- the pixel loop ------------------------------------------------------ */

/*
 * Work comes in tiles: without the irradiance cache, rows, all of them
 * one wave; with it, RT_AMB_TILE pixels square, a row of tiles a wave.
 * The tiles of a wave read the records of earlier waves and keep their
 * own apart; the last to finish merges them in tile order and opens the
 * next wave, so the records do not depend on which thread took what.
 */
typedef struct job {
	render_ctx *c;
	const render_view *v;
	int xres, yres;
	float *rgb;
	render_progress_fn progress;
	void *ud;
	pthread_mutex_t lock;
	pthread_cond_t wave_done;
	int tw, th, ntx, ntiles;        /* tile size, tiles across, in all */
	int per_wave;
	int next_tile, wave_start, wave_end, tiles_done;
	long pixels_done;
	rt_amb_cache **local;           /* the wave's tiles' records */
	int failed;
} job;

static void
render_pixel(rt_thread *t, const job *j, int x, int y)
{
	const render_ctx *c = t->c;
	int ns = c->o.samples, k = (int)sqrt((double)ns), s;
	double sum[3] = { 0, 0, 0 };
	float *px = j->rgb + 3 * ((size_t)y * (size_t)j->xres + (size_t)x);

	t->pixel_failed = 0;
	rt_rng_seed(&t->rng, (uint64_t)c->o.seed,
		(uint64_t)y * (uint64_t)j->xres + (uint64_t)x);
	for (s = 0; s < ns; s++) {
		double jx = 0.5, jy = 0.5, rgb[3];
		vec3 org, dir;

		if (ns > 1 && s < k * k) {
			jx = (s % k + rt_rand(&t->rng)) / k;
			jy = (s / k + rt_rand(&t->rng)) / k;
		} else if (ns > 1) {
			jx = rt_rand(&t->rng);
			jy = rt_rand(&t->rng);
		}
		/* row 0 is the top of the picture, v = 1 in view coordinates */
		render_view_ray(j->v, (x + jx) / j->xres,
			(j->yres - 1 - y + jy) / j->yres, &org, &dir);
		t->st.primary++;
		rt_trace(t, org, dir, 0, 1.0, 0, 0, -1, rgb);
		sum[0] += rgb[0];
		sum[1] += rgb[1];
		sum[2] += rgb[2];
	}
	if (t->pixel_failed)
		t->st.func_error_pixels++;
	px[0] = (float)(sum[0] / ns);
	px[1] = (float)(sum[1] / ns);
	px[2] = (float)(sum[2] / ns);
}

/* The pixels of a tile: [x0, x1) x [y0, y1). */
static void
tile_rect(const job *j, int tile, int *x0, int *y0, int *x1, int *y1)
{
	*x0 = tile % j->ntx * j->tw;
	*y0 = tile / j->ntx * j->th;
	*x1 = *x0 + j->tw < j->xres ? *x0 + j->tw : j->xres;
	*y1 = *y0 + j->th < j->yres ? *y0 + j->th : j->yres;
}

/* Render one tile; 0 when a function error stops the picture. */
static int
render_tile(rt_thread *t, job *j, int tile)
{
	int x0, y0, x1, y1, x, y, stop = !j->c->o.keep_going;

	tile_rect(j, tile, &x0, &y0, &x1, &y1);
	t->amb_write = NULL;
	if (j->local != NULL) {
		/* out of memory: the tile's records are used once */
		j->local[tile - j->wave_start] = rt_amb_new_like(j->c->amb);
		t->amb_write = j->local[tile - j->wave_start];
	}
	for (y = y0; y < y1; y++)
		for (x = x0; x < x1; x++) {
			if (stop && t->func_failed)
				return 0;
			render_pixel(t, j, x, y);
		}
	return !(stop && t->func_failed);
}

/* The wave's tiles are done (lock held): keep their records, in order. */
static void
end_wave(job *j)
{
	int i;

	if (j->local != NULL)
		for (i = 0; i < j->wave_end - j->wave_start; i++) {
			if (j->local[i] != NULL)
				(void)rt_amb_merge(j->c->amb, j->local[i], j->c->o.aa);
			rt_amb_free(j->local[i]);
			j->local[i] = NULL;
		}
	j->wave_start = j->wave_end;
	j->wave_end = j->wave_end + j->per_wave < j->ntiles ?
		j->wave_end + j->per_wave : j->ntiles;
	pthread_cond_broadcast(&j->wave_done);
}

static void *
worker(void *arg)
{
	job *j = arg;
	rt_thread t;

	memset(&t, 0, sizeof t);
	t.c = j->c;
	t.func_state = rt_func_thread_new(j->c);
	t.amb_read = j->c->amb;
	pthread_mutex_lock(&j->lock);
	while (!j->failed && j->next_tile < j->ntiles) {
		int tile, ok, x0, y0, x1, y1;

		if (j->next_tile >= j->wave_end) {
			pthread_cond_wait(&j->wave_done, &j->lock);
			continue;
		}
		tile = j->next_tile++;
		pthread_mutex_unlock(&j->lock);
		ok = render_tile(&t, j, tile);
		pthread_mutex_lock(&j->lock);
		if (!ok) {
			/* a function error ends the picture: no more tiles */
			j->failed = 1;
			pthread_cond_broadcast(&j->wave_done);
			break;
		}
		tile_rect(j, tile, &x0, &y0, &x1, &y1);
		j->pixels_done += (long)(x1 - x0) * (y1 - y0);
		if (j->progress)
			j->progress(j->ud, (int)(j->pixels_done / j->xres), j->yres);
		if (++j->tiles_done == j->wave_end)
			end_wave(j);
	}
	pthread_mutex_unlock(&j->lock);
	rt_func_thread_free(t.func_state);
	pthread_mutex_lock(&j->lock);
	stats_add(&j->c->st, &t.st);
	keep_func_error(j->c, &t);
	pthread_mutex_unlock(&j->lock);
	return NULL;
}

/*
 * A worker's stack: the .cal evaluator's bound (cal_stack_bytes) plus the
 * ray recursion, under 8 KiB a level (gcc -fstack-usage: rt_trace with its
 * shaders inlined, ambient and direct, about 2 KiB at -O2) for -lr levels
 * (no limit, -lr 0: 1000), and 1 MiB for the rest.
 */
static size_t
rt_stack_bytes(const render_ctx *c)
{
	size_t levels = c->o.lr > 0 ? (size_t)c->o.lr + 1 : 1000;

	return cal_stack_bytes(NULL) + levels * (8u << 10) + (1u << 20);
}

int
render_image(render_ctx *c, const render_view *v, int xres, int yres,
	float *rgb, render_progress_fn progress, void *ud, err_rec *e)
{
	pthread_t tid[RT_MAX_THREADS];
	pthread_attr_t attr;
	int nthreads = c->o.threads, started = 0, i, rc;
	double t0 = rt_clock_seconds();
	job j;

	if ((rc = render_view_check(v, e)) != ERR_OK)
		return rc;
	if (xres < 1 || yres < 1)
		return err_set(e, ERR_INPUT, "resolution %d x %d is empty", xres,
			yres);
	if (nthreads <= 0) {
		long n = sysconf(_SC_NPROCESSORS_ONLN);

		nthreads = n > 0 ? (int)n : 1;
	}
	if (nthreads > RT_MAX_THREADS)
		nthreads = RT_MAX_THREADS;
	memset(&j, 0, sizeof j);
	j.c = c;
	j.v = v;
	j.xres = xres;
	j.yres = yres;
	j.rgb = rgb;
	j.progress = progress;
	j.ud = ud;
	if (c->amb_on) {
		j.tw = j.th = RT_AMB_TILE;
		j.ntx = (xres + j.tw - 1) / j.tw;
		j.ntiles = j.ntx * ((yres + j.th - 1) / j.th);
		j.per_wave = j.ntx;
		j.local = calloc((size_t)j.ntx, sizeof *j.local);
		if (j.local == NULL)
			return err_set(e, ERR_NOMEM, "out of memory");
	} else {
		j.tw = xres;
		j.th = 1;
		j.ntx = 1;
		j.ntiles = j.per_wave = yres;
	}
	j.wave_end = j.per_wave;
	if (nthreads > j.per_wave)
		nthreads = j.per_wave;
	if (pthread_mutex_init(&j.lock, NULL) != 0) {
		free(j.local);
		return err_set(e, ERR_SYSTEM, "cannot create a mutex");
	}
	if (pthread_cond_init(&j.wave_done, NULL) != 0) {
		pthread_mutex_destroy(&j.lock);
		free(j.local);
		return err_set(e, ERR_SYSTEM, "cannot create a condition");
	}
	/* Every worker gets a stack that holds a .cal evaluation at its limits
	 * on top of the ray recursion, whatever the caller's stack (ulimit -s
	 * sets the main thread's and the default for new ones); the caller
	 * only waits.  Fewer threads than asked for only take longer. */
	if (pthread_attr_init(&attr) != 0) {
		pthread_cond_destroy(&j.wave_done);
		pthread_mutex_destroy(&j.lock);
		free(j.local);
		return err_set(e, ERR_SYSTEM, "cannot set up threads");
	}
	if (pthread_attr_setstacksize(&attr, rt_stack_bytes(c)) == 0)
		for (i = 0; i < nthreads; i++) {
			if (pthread_create(&tid[i], &attr, worker, &j) != 0)
				break;
			started++;
		}
	pthread_attr_destroy(&attr);
	for (i = 0; i < started; i++)
		pthread_join(tid[i], NULL);
	pthread_cond_destroy(&j.wave_done);
	pthread_mutex_destroy(&j.lock);
	if (j.local != NULL)
		for (i = 0; i < j.per_wave; i++)
			rt_amb_free(j.local[i]);
	free(j.local);
	if (started == 0)
		return err_set(e, ERR_SYSTEM, "cannot start a rendering thread");
	if (j.failed) {
		if (e != NULL)
			*e = c->func_err;
		return c->func_err.code;
	}
	c->st.seconds += rt_clock_seconds() - t0;
	return ERR_OK;
}

int
render_ray(render_ctx *c, vec3 org, vec3 dir, unsigned long seed,
	double rgb[3], err_rec *e)
{
	rt_thread t;

	if (v3_normalize(&dir) != 0)
		return err_set(e, ERR_INPUT, "ray direction is zero");
	memset(&t, 0, sizeof t);
	t.c = c;
	t.func_state = rt_func_thread_new(c);
	t.amb_write = c->amb;   /* one ray at a time: records kept at once */
	rt_rng_seed(&t.rng, (uint64_t)c->o.seed, (uint64_t)seed);
	t.st.primary++;
	rt_trace(&t, org, dir, 0, 1.0, 0, 0, -1, rgb);
	rt_func_thread_free(t.func_state);
	if (t.pixel_failed)
		t.st.func_error_pixels++;
	stats_add(&c->st, &t.st);
	keep_func_error(c, &t);
	if (t.func_failed && !c->o.keep_going) {
		if (e != NULL)
			*e = t.func_err;
		return t.func_err.code;
	}
	return ERR_OK;
}
