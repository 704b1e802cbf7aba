/* integrate.c - the directional-hemispherical integral of one incidence
 * with the default profile's quadrature (num/quad.h). */
#include "num/quad.h"
#include "qa/qa_int.h"

int
tr_qa_hemispherical(const struct tr_incidence *inc, enum tr_layout layout,
    double *integral, double *covered_frac, struct tr_err *err)
{
	struct tr_num_quad q;
	struct tr_qa_profile p;
	int rc;

	tr_qa_profile_init(&p);
	if ((rc = tr_num_quad_build(&q, inc, layout, p.max_hole_deg, err)) < 0)
		return rc;
	if (integral != NULL)
		*integral = tr_num_quad_integrate(&q, inc->value);
	if (covered_frac != NULL)
		*covered_frac = q.covered_sr / TR_NUM_PI;
	tr_num_quad_release(&q);
	return 0;
}
