/* json.h - QA runs and profiles as JSON (jansson), for storing, printing
 * and loading.  The numeric structs stay in qa.h. */
#ifndef TR_QA_JSON_H
#define TR_QA_JSON_H

#include <jansson.h>

#include "qa/qa.h"

#define TR_QA_RULESET_NAME	"transreg-qa"

/* The whole run: ruleset, verdict, profile, results (metrics, tables),
 * derived quantities.  NaN becomes null.  New reference, or NULL when
 * out of memory. */
json_t	*tr_qa_run_json(const struct tr_qa_run *run);
/* Parts of it, for storing apart. */
json_t	*tr_qa_profile_json(const struct tr_qa_profile *p);
json_t	*tr_qa_result_metrics_json(const struct tr_qa_result *r);
json_t	*tr_qa_derived_json(const struct tr_qa_derived *d);

/* Load a profile: name "default" is tr_qa_profile_init(); anything else
 * is a JSON file of {"profile": "LABEL", "parameters": {field: value}}
 * overriding the defaults (docs/qa.md lists the fields and their ranges).
 * label (len bytes) gets "default" or the file's LABEL.  Unknown fields,
 * wrong types and values out of range are errors naming the field. */
int	tr_qa_profile_load(const char *name, struct tr_qa_profile *p,
	    char *label, size_t len, struct tr_err *err);

#endif
