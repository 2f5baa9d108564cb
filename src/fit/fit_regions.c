/*
 * fit_regions.c -- the integration regions of a reading reported beside
 * a fit, as text tables in degrees (glossfit -regions, -inner-regions):
 * what the figures of the regions are drawn from.
 */
#include "fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/num.h"

/* Regions as rows: tangent-plane bounds in degrees, share, error. */
static int
region_rows(FILE *fp, const meter_region *reg, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (fprintf(fp, "%.9g\t%.9g\t%.9g\t%.9g\t%.9g\t%.3g\n",
		    atan(reg[i].lo[0]) / NUM_DEGREE, atan(reg[i].hi[0]) / NUM_DEGREE,
		    atan(reg[i].lo[1]) / NUM_DEGREE, atan(reg[i].hi[1]) / NUM_DEGREE,
		    reg[i].val, reg[i].err) < 0)
			return -1;
	return 0;
}

static int
write_failed(err_rec *e)
{
	return err_set(e, ERR_SYSTEM, "cannot write the regions");
}

int
fit_write_regions(FILE *fp, const brdf_inst *b, const meter_instrument *ins,
	const fit_opts *o, err_rec *e)
{
	meter_opts mo;
	meter_work w;
	meter_region *reg = NULL;
	size_t n = 0;
	double flux;
	int outer_src, rc;

	fit_report_opts(o, &mo);
	meter_work_init(&w);
	rc = meter_flux_regions(&ins->geom, ins->offset, b, &mo, &w, &reg, &n,
		&outer_src, &flux, e);
	meter_work_free(&w);
	/* the diffuse part is integrated apart: the regions carry the lobe's
	 * share of the flux */
	if (rc == ERR_OK && (fprintf(fp, "# %s, receptor at offset %g: outer "
	    "integral over the %s, %zu regions with the lobe's share of the "
	    "flux %.9g\n", ins->id, ins->offset, outer_src ? "source" :
	    "receptor", n, flux) < 0 || fprintf(fp, "# x_lo\tx_hi\ty_lo\ty_hi "
	    "(degrees in the aperture, x in the plane of incidence)\tflux\t"
	    "error\n") < 0 || region_rows(fp, reg, n) != 0))
		rc = write_failed(e);
	free(reg);
	return rc;
}

int
fit_write_inner_regions(FILE *fp, const brdf_inst *b,
	const meter_instrument *ins, const fit_opts *o, const double at_deg[2],
	err_rec *e)
{
	meter_opts mo;
	meter_work w;
	meter_region *reg = NULL;
	meter_inner in;
	size_t n = 0;
	double at[2];
	const char *inner, *outer;
	int rc;

	fit_report_opts(o, &mo);
	at[0] = tan(at_deg[0] * NUM_DEGREE);
	at[1] = tan(at_deg[1] * NUM_DEGREE);
	meter_work_init(&w);
	rc = meter_inner_regions(&ins->geom, ins->offset, b, &mo, at, &w, &reg,
		&n, &in, e);
	meter_work_free(&w);
	inner = rc == ERR_OK && in.inner_is_receptor ? "receptor" : "source";
	outer = rc == ERR_OK && in.inner_is_receptor ? "source" : "receptor";
	if (rc == ERR_OK && (fprintf(fp, "# %s, receptor at offset %g: inner "
	    "integral over the %s for the %s point (%g, %g) deg, %zu regions "
	    "adding up to %.9g (error %.3g)\n", ins->id, ins->offset, inner,
	    outer, at_deg[0], at_deg[1], n, in.val, in.err) < 0 ||
	    fprintf(fp, "# mirror %.9g %.9g deviation %.6g %.6g (degrees)\n",
	    atan(in.mirror[0]) / NUM_DEGREE, atan(in.mirror[1]) / NUM_DEGREE,
	    atan(in.width[0]) / NUM_DEGREE, atan(in.width[1]) / NUM_DEGREE) < 0 ||
	    fprintf(fp, "# x_lo\tx_hi\ty_lo\ty_hi (degrees in the %s, x in the "
	    "plane of incidence)\tshare\terror\n", inner) < 0 ||
	    region_rows(fp, reg, n) != 0))
		rc = write_failed(e);
	free(reg);
	return rc;
}
