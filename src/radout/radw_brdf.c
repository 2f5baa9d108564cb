/*
 * radw_brdf.c -- a reflection model instance as the Radiance material
 * that renders it (the forms are described in radw.h).
 */
#include "radw.h"

#include <stdio.h>
#include <string.h>

typedef struct rad_form {
	const char *model;
	const char *file;       /* NULL: Radiance's own plastic / metal */
	const char *func;
} rad_form;

static const rad_form rad_forms[] = {
	{ "lambert", NULL, NULL },
	{ "ward-gmd", NULL, NULL },
	{ "phong", "phong.cal", "phong" },
	{ "ward", "ward.cal", "ward" },
	{ "ward-duer", "ward.cal", "ward_duer" },
	{ "cook-torrance", "microfacet.cal", "cook_torrance" },
	{ "ggx", "microfacet.cal", "ggx" },
};

static const double default_u[3] = { 1.0, 0.0, 0.0 };

int
radw_brdf_form(const brdf_inst *b, const double u[3],
	const char **type, const char **file, const char **func,
	double *args, int *nargs, err_rec *e)
{
	const brdf_model *m = b->model;
	const rad_form *rf = NULL;
	size_t i;
	int aniso;

	if (u == NULL)
		u = default_u;
	for (i = 0; i < sizeof rad_forms / sizeof rad_forms[0]; i++)
		if (strcmp(rad_forms[i].model, m->name) == 0)
			rf = &rad_forms[i];
	if (rf == NULL)
		return err_set(e, ERR_INPUT, "no Radiance form for model '%s'",
			m->name);
	*file = rf->file;
	*func = rf->func;
	*nargs = 0;
	aniso = brdf_param_index(m, "alpha_y") == 1 && b->p[1] != b->p[0];
	if (!m->has_lobe) {
		*type = "plastic";
		args[(*nargs)++] = 0.0;
		return ERR_OK;
	}
	if (rf->file == NULL) {         /* ward-gmd: Radiance's own */
		*type = aniso ? (b->metal ? "metal2" : "plastic2") :
			(b->metal ? "metal" : "plastic");
		args[(*nargs)++] = b->p[0];
		if (aniso)
			args[(*nargs)++] = b->p[1];
		return ERR_OK;
	}
	*type = b->metal ? "metfunc" : "plasfunc";
	if (strcmp(rf->file, "ward.cal") == 0) {
		args[(*nargs)++] = b->p[0];
		if (aniso) {
			args[(*nargs)++] = b->p[1];
			for (i = 0; i < 3; i++)
				args[(*nargs)++] = u[i];
		}
	} else {
		for (i = 0; i < (size_t)m->nparams; i++)
			args[(*nargs)++] = b->p[i];
	}
	return ERR_OK;
}

int
radw_brdf_material(FILE *fp, const brdf_inst *b, const char *id,
	const double u[3], err_rec *e)
{
	const char *type, *file, *func;
	double args[8];
	int nargs, rc;

	if (u == NULL)
		u = default_u;
	rc = radw_brdf_form(b, u, &type, &file, &func, args, &nargs, e);
	if (rc != ERR_OK)
		return rc;
	if (file != NULL) {
		char note[256];

		snprintf(note, sizeof note, "%s: %s of %s, found on RAYPATH "
			"(gonio's cal folder)", b->model->name, func, file);
		if ((rc = radw_comment(fp, note, e)) != ERR_OK)
			return rc;
		return radw_func(fp, id, b->metal, func, file, b->colour, b->spec,
			args, nargs, e);
	}
	if (nargs == 2)
		return radw_plastic2(fp, id, b->metal, u, b->colour, b->spec,
			args[0], args[1], e);
	return radw_plastic(fp, id, b->metal, b->colour, b->spec, args[0], e);
}
