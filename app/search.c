/* search.c - a product of the catalog's search as JSON, one shape for
 * the API's product list and 'transreg list --json'. */
#include <math.h>

#include "app/app.h"
#include "export/record.h"
#include "qa/summary.h"

static json_t *
num_or_null(double v)
{
	return isnan(v) ? json_null() : json_real(v);
}

json_t *
tr_app_search_row_json(const struct tr_search_row *w, const char *url)
{
	json_t *row, *sum;
	int c;

	row = json_pack("{s:s, s:s, s:s, s:{s:s, s:s}, s:i, s:s, s:s, s:o, "
	    "s:o, s:o, s:i}", "product", w->slug, "name", w->name, "type",
	    w->type, "manufacturer", "slug", w->manufacturer, "name",
	    w->manufacturer_name, "version", w->version, "status", w->status,
	    "created_at", w->created_at, "qa", tr_record_str(w->qa_verdict),
	    "t0", num_or_null(w->t0), "tdd", num_or_null(w->tdd), "versions",
	    w->n_versions);
	if (row == NULL)
		return NULL;
	if (url != NULL)
		json_object_set_new(row, "url", json_string(url));
	sum = json_object();
	for (c = 0; c < TR_SEARCH_SUM_COLS; c++)
		if (!isnan(w->sum[c]))
			json_object_set_new(sum, tr_summary_name(c),
			    json_real(w->sum[c]));
	json_object_set_new(row, "summary", sum);
	return row;
}
