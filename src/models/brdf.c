/*
 * brdf.c -- the model registry and the material-level evaluation that is
 * common to all models (diffuse part, specularity, metal colouring).
 */
#include "brdf.h"

#include <string.h>

#include "brdf_int.h"

static const brdf_model *const registry[] = {
	&brdf_lambert, &brdf_phong, &brdf_ward, &brdf_ward_duer,
	&brdf_ward_gmd, &brdf_cook_torrance, &brdf_ggx,
	&brdf_gltf, &brdf_gltf_metal, &brdf_mitsuba_ggx, &brdf_mitsuba_beckmann,
	&brdf_metal_ggx, &brdf_pbrt_coated,
};

int
brdf_count(void)
{
	return (int)(sizeof registry / sizeof registry[0]);
}

const brdf_model *
brdf_at(int i)
{
	return i >= 0 && i < brdf_count() ? registry[i] : NULL;
}

const brdf_model *
brdf_find(const char *name)
{
	int i;

	for (i = 0; i < brdf_count(); i++)
		if (strcmp(registry[i]->name, name) == 0)
			return registry[i];
	return NULL;
}

int
brdf_param_index(const brdf_model *m, const char *name)
{
	int i;

	for (i = 0; i < m->nparams; i++)
		if (strcmp(m->params[i].name, name) == 0)
			return i;
	return -1;
}

void
brdf_inst_init(brdf_inst *b, const brdf_model *m)
{
	int i;

	memset(b, 0, sizeof *b);
	b->model = m;
	b->colour[0] = b->colour[1] = b->colour[2] = 0.5;
	b->spec = m->has_lobe ? m->spec_default : 0.0;
	for (i = 0; i < m->nparams; i++)
		b->p[i] = m->params[i].def;
}

void
brdf_inst_set(brdf_inst *b, int i, double value)
{
	b->p[i] = value;
	b->set |= 1u << i;
}

int
brdf_inst_finish(brdf_inst *b, err_rec *e)
{
	const brdf_model *m = b->model;
	int i;

	for (i = 0; i < m->nparams; i++) {
		int src = m->params[i].same_as;

		if (src >= 0 && !(b->set & (1u << i)))
			b->p[i] = b->p[src];
	}
	if (m->whole_param > 0) {
		int k = m->whole_param - 1;
		double w[3];

		brdf_weights(BRDF_WEIGHT_SRGB, w);
		if (!(b->set & (1u << k)))
			b->p[k] = w[0] * b->colour[0] + w[1] * b->colour[1] +
				w[2] * b->colour[2];
		if (b->spec != 1.0 || b->metal)
			return err_set(e, ERR_INPUT, "%s: the lobe is the whole BRDF: "
				"specularity 1 and no -metal (the model says what is "
				"diffuse and what is metal)", m->name);
	}
	for (i = 0; i < 3; i++)
		if (!(b->colour[i] >= 0.0 && b->colour[i] <= 1.0))
			return err_set(e, ERR_INPUT, "%s: colour %g is out of "
				"range [0, 1]", m->name, b->colour[i]);
	if (!(b->spec >= 0.0 && b->spec <= 1.0))
		return err_set(e, ERR_INPUT, "%s: specularity %g is out of "
			"range [0, 1]", m->name, b->spec);
	if (!m->has_lobe && b->spec != 0.0)
		return err_set(e, ERR_INPUT, "%s has no specular lobe: "
			"specularity must be 0", m->name);
	for (i = 0; i < m->nparams; i++) {
		const brdf_param *q = &m->params[i];

		if (!(b->p[i] >= q->lo && b->p[i] <= q->hi))
			return err_set(e, ERR_INPUT, "%s: %s %g is out of "
				"range [%g, %g]", m->name, q->name, b->p[i],
				q->lo, q->hi);
	}
	return ERR_OK;
}

int
brdf_isotropic(const brdf_inst *b)
{
	const brdf_model *m = b->model;

	return !m->anisotropic || b->p[m->roughness] == b->p[m->roughness + 1];
}

double
brdf_lobe(const brdf_inst *b, vec3 l, vec3 v)
{
	const brdf_model *m = b->model;

	return m->lobe_ctx != NULL ? m->lobe_ctx(b->ctx, b->p, l, v) :
	    m->lobe(b->p, l, v);
}

double
brdf_spec(const brdf_inst *b, vec3 l, vec3 v)
{
	if (b->spec == 0.0 || !b->model->has_lobe)
		return 0.0;
	return b->spec * brdf_lobe(b, l, v);
}

void
brdf_eval_rgb(const brdf_inst *b, vec3 l, vec3 v, double rgb[3])
{
	double f = brdf_spec(b, l, v), kd = (1.0 - b->spec) / NUM_PI;
	int i;

	if (l.z <= 0.0 || v.z <= 0.0) {
		rgb[0] = rgb[1] = rgb[2] = 0.0;
		return;
	}
	for (i = 0; i < 3; i++)
		rgb[i] = b->colour[i] * kd + (b->metal ? b->colour[i] * f : f);
}

void
brdf_weights(int weighting, double w[3])
{
	if (weighting == BRDF_WEIGHT_RADIANCE) {
		w[0] = 0.265; w[1] = 0.670; w[2] = 0.065;
	} else {
		w[0] = 0.2126; w[1] = 0.7152; w[2] = 0.0722;
	}
}
