/*
 * render_glass.c -- Radiance's glass (a thin sheet: two parallel
 * dielectric faces and every reflection between them) and trans (plastic
 * that lets part of what it does not reflect specularly through, some of
 * it straight or in a Gaussian lobe, the rest diffusely), as glass.c and
 * normal.c describe them.
 */
#include "render_shade.h"

#include <string.h>

/* Tries for one sampled transmitted direction above the surface. */
#define RT_TRANS_TRIES 10

/*
 * Thin glass seen at cosine pdot: per face Fresnel reflectances r1e
 * (perpendicular polarisation) and r1m (parallel) at the refracted cosine
 * cos2; a pass through the sheet keeps col^(1 / cos2) (col is the
 * transmission at normal incidence); the sheet's coefficients sum the
 * series of inner reflections, half from each polarisation.
 */
static void
glass_coef(const rt_mat *m, double pdot, double tc[3], double rc[3])
{
	double n = m->rindex, c2, r1e, r1m;
	int i;

	pdot = fmax(pdot, RT_FTINY);
	c2 = sqrt((1 - 1 / (n * n)) + pdot * pdot / (n * n));
	r1e = num_sq((pdot - n * c2) / (pdot + n * c2));
	r1m = num_sq((1 / pdot - n / c2) / (1 / pdot + n / c2));
	for (i = 0; i < 3; i++) {
		double d = pow(fmax(m->col[i], 1e-15), 1 / c2), d2 = d * d;

		tc[i] = 0.5 * num_sq(1 - r1e) * d / (1 - r1e * r1e * d2) +
			0.5 * num_sq(1 - r1m) * d / (1 - r1m * r1m * d2);
		rc[i] = 0.5 * r1e * (1 + (1 - 2 * r1e) * d2) / (1 - r1e * r1e * d2) +
			0.5 * r1m * (1 + (1 - 2 * r1m) * d2) / (1 - r1m * r1m * d2);
	}
}

/* Radiance counts glass as opaque when its colour is black. */
static int
glass_transmits(const rt_mat *m)
{
	return fmax(m->col[0], fmax(m->col[1], m->col[2])) > 1e-15;
}

void
rt_shade_glass(rt_thread *t, const rt_mat *m, const shade_pt *sp,
	int depth, double weight, int crtype, int abdepth, double out[3])
{
	const render_ctx *c = t->c;
	double tc[3], rc[3], rgb[3], w;
	vec3 dir;
	int i;

	glass_coef(m, sp->pdot, tc, rc);
	for (i = 0; i < 3; i++)
		tc[i] *= sp->pcol[i];   /* patterns colour the transmission */
	if (glass_transmits(m)) {
		w = weight * rt_bright(tc);
		dir = sp->d;
		if (sp->bent && !(crtype & RT_CR_AMBIENT)) {
			/* a texture bends the ray by what a prism of the
			 * perturbation would (glass.c) */
			dir = v3_add(sp->d, v3_scale(sp->pert, 2 * (1 - m->rindex)));
			if (v3_normalize(&dir) != 0)
				dir = sp->d;
		}
		if (rt_child_ok(c, depth, w)) {
			t->st.specular++;
			rt_trace(t, sp->p, dir, depth + 1, w, crtype, abdepth,
				rt_spawn_skip(sp), rgb);
			rt_add_scaled(out, tc, rgb, 1);
		}
	}
	w = weight * rt_bright(rc);
	if (rt_child_ok(c, depth, w)) {
		dir = v3_add(sp->d, v3_scale(sp->n, 2 * sp->pdot));
		if (v3_normalize(&dir) == 0) {
			t->st.specular++;
			rt_trace(t, sp->p, dir, depth + 1, w, crtype, abdepth,
				rt_spawn_skip(sp), rgb);
			rt_add_scaled(out, rc, rgb, 1);
		}
	}
}

/* The specularity after Radiance's Fresnel estimate for a smooth
 * surface seen at cosine pdot; *fest the estimate (0 when none). */
static double
trans_rspec(const rt_mat *m, double pdot, double *fest)
{
	*fest = 0;
	if (m->alpha2 <= RT_FTINY && m->spec >= RT_FRESNEL_MIN_SPEC) {
		*fest = RT_FRESNEL(pdot);
		return m->spec + *fest * (1 - m->spec);
	}
	return m->spec;
}

int
rt_shadow_glass(const rt_mat *m, const shade_pt *sp, double tr[3])
{
	double rc[3], fest, ts;
	int i;

	if (m->kind == RT_GLASS) {
		if (!glass_transmits(m))
			return 0;
		glass_coef(m, sp->pdot, tr, rc);
		for (i = 0; i < 3; i++)
			tr[i] *= sp->pcol[i];
		return 1;
	}
	/* trans: only its straight transmission passes shadow rays */
	if (m->alpha2 > RT_FTINY)
		return 0;
	ts = m->trans * (1 - trans_rspec(m, fmax(sp->pdot, 0.001), &fest)) *
		m->tspec;
	if (ts <= RT_FTINY)
		return 0;
	for (i = 0; i < 3; i++)
		tr[i] = m->col[i] * sp->pcol[i] * ts;
	return 1;
}

/* One transmitted direction from Radiance's Gaussian about nd->prdir
 * (normal.c's gaussamp), below the surface whose side facing the ray is
 * side; 0 when every try came out above it. */
static int
sample_trans(rt_thread *t, const normal_dat *nd, vec3 side, vec3 *dir)
{
	vec3 u, v;
	int k;

	rt_frame(nd->sp->n, &u, &v);
	for (k = 0; k < RT_TRANS_TRIES; k++) {
		double phi = 2 * NUM_PI * rt_rand(&t->rng), u2 = rt_rand(&t->rng);
		double d = u2 <= RT_FTINY ? 1 : sqrt(nd->au2 * -log(u2));

		*dir = v3_add(nd->prdir, v3_scale(v3_add(v3_scale(u, cos(phi)),
			v3_scale(v, sin(phi))), d));
		if (v3_dot(*dir, side) >= -RT_FTINY)
			continue;
		if (v3_normalize(dir) == 0)
			return 1;
	}
	return 0;
}

void
rt_shade_trans(rt_thread *t, const rt_mat *m, const shade_pt *sp,
	int depth, double weight, int crtype, int abdepth, double out[3])
{
	const render_ctx *c = t->c;
	double pdot = fmax(sp->pdot, 0.001), fest, tcoef[3], w, rgb[3];
	vec3 side = sp->rod < 0 ? v3_scale(sp->ng, -1) : sp->ng, dir;
	normal_dat nd;
	int i, tblt;

	memset(&nd, 0, sizeof nd);
	nd.sp = sp;
	for (i = 0; i < 3; i++)
		nd.mcol[i] = m->col[i] * sp->pcol[i];
	nd.au2 = nd.av2 = m->alpha2;
	nd.pure = m->alpha2 <= RT_FTINY;
	nd.rspec = trans_rspec(m, pdot, &fest);
	nd.fresnel = fest != 0;
	nd.trans = m->trans * (1 - nd.rspec);
	nd.tspec = nd.trans * m->tspec;
	nd.tdiff = nd.trans - nd.tspec;
	nd.rdiff = 1 - nd.trans - nd.rspec;
	nd.refl = nd.rspec > RT_FTINY;
	for (i = 0; i < 3; i++) {
		nd.scol[i] = nd.rspec;
		tcoef[i] = nd.mcol[i] * nd.tspec;
	}
	rt_frame(sp->n, &nd.u, &nd.v);
	nd.prdir = sp->d;
	if (sp->bent && !(crtype & RT_CR_AMBIENT)) {
		/* a texture tilts the transmitted direction against itself */
		dir = v3_sub(sp->d, sp->pert);
		if (v3_dot(dir, side) < -RT_FTINY && v3_normalize(&dir) == 0)
			nd.prdir = dir;
	}
	tblt = !nd.pure && c->o.st >= nd.tspec - RT_FTINY;
	w = weight * rt_bright(tcoef);
	if (nd.tspec > RT_FTINY && !tblt && rt_child_ok(c, depth, w)) {
		int sampled = !nd.pure;

		if (!sampled || sample_trans(t, &nd, side, &dir)) {
			if (!sampled)
				dir = nd.prdir;
			if (sampled)
				t->st.glossy++;
			else
				t->st.specular++;
			rt_trace(t, sp->p, dir, depth + 1, w, sampled ?
				crtype | RT_CR_GLOSSY : crtype, abdepth,
				rt_spawn_skip(sp), rgb);
			rt_add_scaled(out, tcoef, rgb, 1);
		}
	}
	if (nd.tdiff > RT_FTINY) {
		/* diffuse transmission from the other side, with the
		 * transmitted lobe below the threshold folded in (none when
		 * all transmission is specular, as in normal.c) */
		double acoef[3];

		for (i = 0; i < 3; i++)
			acoef[i] = nd.mcol[i] * (tblt ? nd.trans : nd.tdiff);
		rt_ambient(t, sp, v3_scale(sp->n, -1), acoef, depth, weight,
			crtype, abdepth, out);
	}
	rt_shade_lobe(t, &nd, sp, pdot, depth, weight, crtype, abdepth, out);
}
