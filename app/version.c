/* version.c - what a stored version becomes: the context every export
 * is written from, and the QA report, each with the QA run behind it. */
#include <string.h>

#include "app/app.h"

int
tr_app_export_ctx(const struct tr_version *v, const char *slug, int flags,
    struct tr_qa_run *run, struct tr_export_ctx *ec, struct tr_err *err)
{
	int rc;

	if ((rc = tr_qa_run_checks(&v->sub, NULL, run, err)) < 0)
		return rc;
	memset(ec, 0, sizeof(*ec));
	ec->sub = &v->sub;
	ec->slug = slug;
	ec->version = v->version;
	ec->status = v->status;
	ec->created_at = v->created_at;
	ec->qa = run;
	ec->flags = flags;
	return 0;
}

static void
report_info(const struct tr_version *v, const char *slug, const char *label,
    int per_incidence_scale, struct tr_report_info *info)
{
	memset(info, 0, sizeof(*info));
	info->per_incidence_scale = per_incidence_scale;
	info->product = slug;
	info->version = v->version;
	info->created_at = v->created_at;
	info->profile = label;
}

/* QA under prof, then the report: written into dir when dir is not NULL,
 * else built into out. */
static int
report(const struct tr_version *v, const char *slug,
    const struct tr_qa_profile *prof, const char *label, int per_inc,
    const char *dir,
    void (*wrote)(const char *path, void *arg), void *arg,
    struct tr_export_out *out, struct tr_report_map **maps, size_t *n_maps,
    struct tr_err *err)
{
	struct tr_report_info info;
	struct tr_qa_run run;
	int rc;

	memset(&run, 0, sizeof(run));
	if ((rc = tr_qa_run_checks(&v->sub, prof, &run, err)) == 0) {
		report_info(v, slug, label, per_inc, &info);
		rc = dir != NULL ? tr_report_write(dir, &v->sub, &run, &info,
		    wrote, arg, err) : tr_report_build_maps(out, maps, n_maps,
		    &v->sub, &run, &info, err);
	}
	tr_qa_run_release(&run);
	return rc;
}

int
tr_app_report_write(const char *dir, const struct tr_version *v,
    const char *slug, const struct tr_qa_profile *prof, const char *label,
    int per_incidence_scale, void (*wrote)(const char *path, void *arg),
    void *arg, struct tr_err *err)
{
	return report(v, slug, prof, label, per_incidence_scale, dir, wrote,
	    arg, NULL, NULL, NULL, err);
}

int
tr_app_report_build(struct tr_export_out *out, struct tr_report_map **maps,
    size_t *n_maps, const struct tr_version *v, const char *slug,
    const struct tr_qa_profile *prof, const char *label,
    int per_incidence_scale, struct tr_err *err)
{
	return report(v, slug, prof, label, per_incidence_scale, NULL, NULL,
	    NULL, out, maps, n_maps, err);
}
