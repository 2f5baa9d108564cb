/*
 * meter_diag.c -- diagnostics: the partitions the cubature ended with, for
 * pictures and tests (glossfit -regions, -inner-regions).
 */
#include "meter.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "meter_int.h"

int
meter_flux_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, meter_work *w, meter_region **out, size_t *n,
	int *outer_is_source, double *flux, err_rec *e)
{
	meter_opts eff = *o;
	double fs, es, err;
	long ev;
	int rc, st;
	flux_trace tr;
	size_t i;

	*out = NULL;
	*n = 0;
	/* the tolerances of a reading: relative, and absolute in GU */
	rc = meter_mirror_flux(geom, 0.0, geom->std_ior, o, w, &fs, &es, &ev, e);
	if (rc != ERR_OK)
		return rc;
	memset(&tr, 0, sizeof tr);
	eff.max_evals = meter_budget(o);
	rc = meter_flux_tol(geom, g, b, &eff, o->rel_tol, o->abs_tol / 100.0 * fs, w,
		flux, &err, &ev, &st, &tr, e);
	if (rc != ERR_OK)
		return rc;
	if (tr.regions == 0)
		return err_set(e, ERR_LIMIT, "the budget allows no outer region");
	*out = malloc(tr.regions * sizeof **out);
	if (*out == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	for (i = 0; i < tr.regions; i++) {
		meter_region *m = &(*out)[i];
		cub_rect r;
		double d;
		int k;

		cub_work_region(&w->outer, i, &r, &m->val, &m->err);
		for (k = 0; k < 2; k++) {
			m->lo[k] = axis_map_x(&tr.map[k], r.lo[k], &d);
			m->hi[k] = axis_map_x(&tr.map[k], r.hi[k], &d);
		}
	}
	*n = tr.regions;
	*outer_is_source = tr.outer_is_source;
	return ERR_OK;
}

int
meter_inner_regions(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, const double *point, meter_work *w,
	meter_region **out, size_t *n, meter_inner *info, err_rec *e)
{
	flux_ctx *c;
	cub_result res;
	meter_opts eff = *o;
	double fs, es, abs_flux, jac, cos_s, p[2] = { 0.0, 0.0 };
	long ev;
	int rc;
	size_t i, nreg;

	*out = NULL;
	*n = 0;
	memset(info, 0, sizeof *info);
	rc = meter_geom_check(geom, fabs(g), e);
	if (rc != ERR_OK)
		return rc;
	/* the tolerances of a reading: relative, and absolute in GU */
	rc = meter_mirror_flux(geom, 0.0, geom->std_ior, o, w, &fs, &es, &ev, e);
	if (rc != ERR_OK)
		return rc;
	abs_flux = o->abs_tol / 100.0 * fs;
	c = calloc(1, sizeof *c);
	if (c == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	eff.max_evals = meter_budget(o);
	rc = meter_flux_prepare(c, geom, g, b, &eff, o->rel_tol, &abs_flux, w, e);
	if (rc == ERR_OK && c->ks == 0.0)
		rc = err_set(e, ERR_INPUT, "the material has no lobe: no inner "
			"integral");
	if (rc == ERR_OK && c->power_tail)
		rc = err_set(e, ERR_INPUT, "%s has power-law tails: its inner "
			"integrals run in polar cells, not rectangles",
			b->model->name);
	if (rc == ERR_OK && point != NULL) {
		if (!(fabs(point[0]) <= c->src.hx && fabs(point[1]) <= c->src.hy))
			rc = err_set(e, ERR_INPUT, "the outer point (%g, %g) deg "
				"lies outside the %s (%g x %g deg)",
				atan(point[0]) / NUM_DEGREE,
				atan(point[1]) / NUM_DEGREE,
				c->swapped ? "receptor" : "source",
				2.0 * atan(c->src.hx) / NUM_DEGREE,
				2.0 * atan(c->src.hy) / NUM_DEGREE);
		p[0] = point[0];
		p[1] = point[1];
	}
	if (rc == ERR_OK) {
		rc = meter_inner_flux(c, p[0], p[1], &jac, &cos_s, &res);
		if (rc == METER_ABORT_BUDGET)
			rc = err_set(e, ERR_LIMIT, "the budget allows no inner "
				"integral");
		else if (rc != 0)
			rc = c->inner_rc;
		else if (cos_s <= 0.0)
			rc = err_set(e, ERR_INPUT, "the outer point lies below the "
				"sample's horizon");
	}
	/* a half-aperture integral is shown whole: each region and its
	 * mirror image across the plane of incidence */
	nreg = rc != ERR_OK ? 0 : c->inner_half ? 2 * res.regions : res.regions;
	if (rc == ERR_OK && (*out = malloc(nreg * sizeof **out)) == NULL)
		rc = err_set(e, ERR_NOMEM, "out of memory");
	if (rc != ERR_OK) {
		meter_flux_ctx_free(c);
		return rc;
	}
	for (i = 0; i < res.regions; i++) {
		meter_region *m = &(*out)[i];
		cub_rect r;
		double d;
		int k;

		cub_work_region(&w->inner, i, &r, &m->val, &m->err);
		for (k = 0; k < 2; k++) {
			m->lo[k] = axis_map_x(&c->map[k], r.lo[k], &d);
			m->hi[k] = axis_map_x(&c->map[k], r.hi[k], &d);
		}
		if (c->inner_half) {
			meter_region *mm = &(*out)[res.regions + i];

			*mm = *m;
			mm->lo[1] = 0.0 - m->hi[1];     /* never -0 */
			mm->hi[1] = 0.0 - m->lo[1];
		}
	}
	*n = nreg;
	info->inner_is_receptor = !c->swapped;
	info->point[0] = p[0];
	info->point[1] = p[1];
	if (aperture_coords(&c->rec, mirror_about(c->frame.n, c->s_world),
	    &info->mirror[0], &info->mirror[1]) != 0)
		info->mirror[0] = info->mirror[1] = NUM_NAN;
	meter_inner_widths(c, cos_s, info->width);
	info->val = res.val[0];
	info->err = res.err[0];
	info->evals = res.evals;
	info->status = res.status;
	meter_flux_ctx_free(c);
	return ERR_OK;
}
