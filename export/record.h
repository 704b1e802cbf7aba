/* record.h - JSON views of the data model (jansson), shared by 'show',
 * the JSON record export and the HTTP API.  NaN and "unknown"
 * (< 0) numbers become null. */
#ifndef TR_EXPORT_RECORD_H
#define TR_EXPORT_RECORD_H

#include <jansson.h>

#include "common/model.h"

/* New references; NULL only when out of memory. */
json_t	*tr_record_provenance(const struct tr_provenance *p);
/* A measurement set's summary: kind, side, layout, format, counts,
 * per-incidence sample counts and angle ranges, provenance. */
json_t	*tr_record_set(const struct tr_gonio_set *set);
/* A sphere curve with every point and its provenance. */
json_t	*tr_record_curve(const struct tr_sphere_curve *c);
/* Raw files: path, size, sha256. */
json_t	*tr_record_raw_files(const struct tr_submission *s);
/* Set "measurements", "sphere_curves", "raw_files", "bsdf_xml" and
 * "summary" of root from s
 * (as 'show --json' and the API's version detail give them). */
void	 tr_record_add_data(json_t *root, const struct tr_submission *s);
/* The BSDF XML document as a JSON object (its blocks, header fields,
 * comments and summary), or null when the version has none. */
json_t	*tr_record_bsdf(const struct tr_submission *s);
/* The summary (qa/summary.h, tr_summary_of_sub) as {"t_vis_front": ...,
 * "sources": {column: where from}, "not_derived": {column: why}}: of
 * the BSDF XML document, else of the gonio sets and sphere curves. */
json_t	*tr_record_summary(const struct tr_submission *s);
/* Smallest and largest of v[0..n-1] (both 0 when n == 0). */
void	 tr_record_range(const double *v, size_t n, double *lo, double *hi);
/* A number, or null when not finite or < 0 (unknown). */
json_t	*tr_record_num(double v);
/* A string, or null. */
json_t	*tr_record_str(const char *s);

#endif
