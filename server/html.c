/* html.c - the HTML catalog: the product list with its search form, a
 * product version's page (versions, provenance, the QA table, the
 * report's plots and maps, downloads), the report's SVG plots and
 * PNG and EXR maps, and the style sheet.  Plain server-rendered HTML and CSS, no JavaScript.  Every text
 * and attribute from the registry or the request goes through
 * tr_xmlw_text (export/xmlw.c), the project's one escaper. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "app/app.h"
#include "common/hash.h"
#include "common/xmlw.h"
#include "export/btdfmap.h"
#include "export/export.h"
#include "export/qaview.h"
#include "export/report.h"
#include "export/svg.h"
#include "qa/qa.h"
#include "qa/summary.h"
#include "server/server_int.h"

static const char css[] =
    "body{font-family:system-ui,sans-serif;margin:0;color:#1d232a;"
    "background:#f6f7f9;line-height:1.45}\n"
    "header{background:#23364d;color:#fff;padding:.8em 1.5em}\n"
    "header a{color:#fff;text-decoration:none;font-weight:600}\n"
    "main{max-width:72em;margin:0 auto;padding:1em 1.5em 3em}\n"
    "h1{font-size:1.6em;margin:.6em 0 .2em}h2{font-size:1.2em;"
    "margin-top:1.8em;border-bottom:1px solid #ccd;padding-bottom:.2em}\n"
    "table{border-collapse:collapse;width:100%;background:#fff;"
    "margin:.5em 0}\n"
    "th,td{border:1px solid #d5d9e0;padding:.3em .6em;text-align:left;"
    "vertical-align:top}\n"
    "th{background:#eef1f5}td.num{text-align:right;"
    "font-variant-numeric:tabular-nums}\n"
    "form.search{display:flex;flex-wrap:wrap;gap:.6em 1em;background:#fff;"
    "padding:.8em;border:1px solid #d5d9e0}\n"
    "form.search label{display:flex;flex-direction:column;font-size:.85em}"
    "\nform.search input,form.search select{font-size:1em;padding:.2em}\n"
    "form.search button{align-self:flex-end;font-size:1em;padding:.3em 1em}"
    "\n.verdict{font-weight:600;padding:0 .4em;border-radius:.3em}\n"
    ".v-pass{background:#d8f0dc;color:#145a22}.v-warn{background:#fdf0c8;"
    "color:#6b4b00}.v-fail{background:#f8d7d7;color:#8a1515}"
    ".v-not-applicable,.v-none{background:#e6e8ec;color:#444}\n"
    ".status{font-weight:600;padding:.05em .45em;border-radius:.3em;"
    "white-space:nowrap;background:#e6e8ec;color:#333}\n"
    ".st-published{background:#d8f0dc;color:#145a22}"
    ".st-withdrawn,.st-retracted{background:#f8d7d7;color:#8a1515}"
    ".st-submitted{background:#fdf0c8;color:#6b4b00}"
    ".st-rejected{background:#e6e8ec;color:#555}\n"
    ".time{white-space:nowrap;font-variant-numeric:tabular-nums}\n"
    "td.review p{margin:0 0 .3em}ul.events{margin:0;padding-left:1.1em}"
    "ul.events li{margin:.1em 0}\n"
    ".override{color:#8a1515}p.override,p.withdrawn{background:#fff4e0;"
    "border-left:3px solid #e0a030;padding:.2em .5em}\n"
    ".notice{background:#fff4e0;border-left:4px solid #e0a030;"
    "padding:.5em 1em;margin:1em 0}\n"
    ".plots{display:flex;flex-wrap:wrap;gap:1em}.plots figure{margin:0;"
    "background:#fff;border:1px solid #d5d9e0;padding:.5em}\n"
    ".plots img{max-width:100%;height:auto}\n"
    ".plots figure.btdf{width:600px}.btdf img{display:block}"
    ".btdf img.polar{width:600px;margin-bottom:.3em}"
    ".btdf .mapbar{display:flex;gap:1em;align-items:flex-start}\n"
    "figcaption{font-size:.85em;color:#555}\n"
    ".pages{margin:1em 0}.pages a{margin-right:1em}\n"
    "dl.meta{display:grid;grid-template-columns:max-content auto;"
    "gap:.2em 1em}dl.meta dt{font-weight:600}dl.meta dd{margin:0}\n";

/* ---- page frame --------------------------------------------------- */

static void
page_start(struct tr_xmlw *w, const char *title)
{
	tr_xmlw_printf(w, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n"
	    "<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\""
	    "width=device-width, initial-scale=1\">\n<title>");
	tr_xmlw_text(w, title, 0);
	tr_xmlw_printf(w, " - transreg</title>\n<link rel=\"stylesheet\" "
	    "href=\"/static/style.css\">\n</head>\n<body>\n<header><a href="
	    "\"/\">transreg</a> &middot; registry of translucent building "
	    "materials</header>\n<main>\n");
}

static void
page_end(struct tr_resp *resp, struct tr_xmlw *w, unsigned status)
{
	tr_xmlw_printf(w, "</main>\n</body>\n</html>\n");
	if (w->rc < 0) {
		tr_html_error(resp, 500, "Internal error", "The page could not "
		    "be built.");
		tr_xmlw_release(w);
		return;
	}
	tr_srv__take(resp, status, "text/html; charset=utf-8", &w->buf);
	tr_xmlw_release(w);
}

void
tr_html_error(struct tr_resp *resp, unsigned status, const char *title,
    const char *msg)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_xmlw w;

	tr_xmlw_init(&w, &err);
	page_start(&w, title);
	tr_xmlw_printf(&w, "<h1>");
	tr_xmlw_text(&w, title, 0);
	tr_xmlw_printf(&w, "</h1>\n<p>");
	tr_xmlw_text(&w, msg, 0);
	tr_xmlw_printf(&w, "</p>\n<p><a href=\"/\">Back to the catalog</a>"
	    "</p>\n");
	tr_xmlw_printf(&w, "</main>\n</body>\n</html>\n");
	if (w.rc < 0)
		tr_srv__copy(resp, status, "text/plain; charset=utf-8", msg,
		    strlen(msg));
	else
		tr_srv__take(resp, status, "text/html; charset=utf-8", &w.buf);
	tr_xmlw_release(&w);
}

/* An API-style error answer (JSON) turned into a page. */
static void
json_error_to_html(struct tr_resp *resp)
{
	json_t *j = json_loadb((const char *)resp->data, resp->len, 0, NULL);
	const char *msg = json_string_value(json_object_get(json_object_get(j,
	    "error"), "message"));
	unsigned st = resp->status;
	char buf[600];

	snprintf(buf, sizeof(buf), "%s", msg ? msg : "error");
	json_decref(j);
	tr_html_error(resp, st, st == 404 ? "Not found" : st == 401 ?
	    "Unauthorized" : st == 400 ? "Bad request" : "Error", buf);
}

void
tr_html_css(struct tr_req *r, struct tr_resp *resp)
{
	(void)r;
	tr_srv__copy(resp, 200, "text/css; charset=utf-8", css,
	    sizeof(css) - 1);
	resp->cache = "max-age=3600";
}

/* ---- small pieces ------------------------------------------------- */

static void
fixed_or_dash(struct tr_xmlw *w, double v, int prec)
{
	char num[TR_XMLW_NUM_MAX];

	if (isnan(v)) {
		tr_xmlw_printf(w, "&ndash;");
		return;
	}
	tr_xmlw_fixed(num, v, prec);
	tr_xmlw_printf(w, "%s", num);
}

static void
verdict_badge(struct tr_xmlw *w, const char *v)
{
	static const char *const known[] = { "pass", "warn", "fail",
	    "not-applicable", NULL };
	const char *cls = "none";
	int i;

	for (i = 0; v != NULL && known[i] != NULL; i++)
		if (strcmp(v, known[i]) == 0)
			cls = known[i];
	tr_xmlw_printf(w, "<span class=\"verdict v-%s\">", cls);
	tr_xmlw_text(w, v ? v : "not checked", 0);
	tr_xmlw_printf(w, "</span>");
}

static void
status_span(struct tr_xmlw *w, const char *st)
{
	static const char *const known[] = { "submitted", "published",
	    "rejected", "withdrawn", "retracted", NULL };
	const char *cls = "other";
	int i;

	for (i = 0; known[i] != NULL; i++)
		if (strcmp(st, known[i]) == 0)
			cls = known[i];
	tr_xmlw_printf(w, "<span class=\"status st-%s\">", cls);
	tr_xmlw_text(w, st, 0);
	tr_xmlw_printf(w, "</span>");
}

/* Append s percent-encoded for a query string value. */
static void
url_encode(struct tr_buf *b, const char *s)
{
	static const char hexd[] = "0123456789ABCDEF";
	struct tr_err err = TR_ERR_INIT;
	char e[3];

	for (; *s != '\0'; s++) {
		unsigned char c = (unsigned char)*s;

		if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
		    (c >= '0' && c <= '9') || c == '-' || c == '.' ||
		    c == '_' || c == '~')
			tr_buf_add(b, s, 1, &err);
		else {
			e[0] = '%';
			e[1] = hexd[c >> 4];
			e[2] = hexd[c & 15];
			tr_buf_add(b, e, 3, &err);
		}
	}
}

/* ---- the catalog -------------------------------------------------- */

static const char *const form_fields[] = { "q", "manufacturer", "type",
    "t0_min", "t0_max", "tdd_min", "tdd_max", "qa", NULL };

/* The query string of the current search with offset off. */
static void
page_link(struct tr_req *r, struct tr_xmlw *w, long off, const char *label)
{
	struct tr_buf q = TR_BUF_INIT;
	struct tr_err err = TR_ERR_INIT;
	char num[32];
	int i;

	tr_buf_init(&q, 8192);
	for (i = 0; form_fields[i] != NULL; i++) {
		const char *v = tr_srv__arg(r, form_fields[i]);

		if (v == NULL || v[0] == '\0')
			continue;
		tr_buf_printf(&q, &err, "%s=", form_fields[i]);
		url_encode(&q, v);
		tr_buf_puts(&q, "&", &err);
	}
	snprintf(num, sizeof(num), "offset=%ld", off);
	tr_buf_puts(&q, num, &err);
	if (tr_srv__arg(r, "limit") != NULL) {
		tr_buf_puts(&q, "&limit=", &err);
		url_encode(&q, tr_srv__arg(r, "limit"));
	}
	tr_xmlw_printf(w, "<a href=\"/?");
	tr_xmlw_text(w, q.data ? (const char *)q.data : "", 0);
	tr_xmlw_printf(w, "\">%s</a>", label);
	tr_buf_release(&q);
}

static void
text_input(struct tr_req *r, struct tr_xmlw *w, const char *name,
    const char *label, const char *extra)
{
	const char *v = tr_srv__arg(r, name);

	tr_xmlw_printf(w, "<label>%s<input name=\"%s\" %s value=\"", label,
	    name, extra);
	tr_xmlw_text(w, v ? v : "", 0);
	tr_xmlw_printf(w, "\"></label>\n");
}

static void
search_form(struct tr_req *r, struct tr_xmlw *w)
{
	static const char *const qa[] = { "", "pass", "warn", "fail",
	    "not-applicable", "none", NULL };
	const char *cur = tr_srv__arg(r, "qa");
	int i;

	tr_xmlw_printf(w, "<form class=\"search\" method=\"get\" action=\"/\">"
	    "\n");
	text_input(r, w, "q", "Search", "type=\"search\" size=\"24\" "
	    "maxlength=\"200\"");
	text_input(r, w, "manufacturer", "Manufacturer (slug)", "size=\"14\"");
	text_input(r, w, "type", "Type", "size=\"14\"");
	text_input(r, w, "t0_min", "T(0) from", "size=\"5\" inputmode="
	    "\"decimal\"");
	text_input(r, w, "t0_max", "T(0) to", "size=\"5\" inputmode="
	    "\"decimal\"");
	text_input(r, w, "tdd_min", "T_dd from", "size=\"5\" inputmode="
	    "\"decimal\"");
	text_input(r, w, "tdd_max", "T_dd to", "size=\"5\" inputmode="
	    "\"decimal\"");
	tr_xmlw_printf(w, "<label>QA<select name=\"qa\">\n");
	for (i = 0; qa[i] != NULL; i++) {
		tr_xmlw_printf(w, "<option value=\"%s\"%s>%s</option>\n", qa[i],
		    cur != NULL && strcmp(cur, qa[i]) == 0 ? " selected" : "",
		    qa[i][0] ? qa[i] : "any");
	}
	tr_xmlw_printf(w, "</select></label>\n<button type=\"submit\">Search"
	    "</button>\n</form>\n");
}

void
tr_html_catalog(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_search_result res;
	struct tr_search q;
	struct tr_xmlw w;
	long limit, shown;
	size_t i;

	memset(&res, 0, sizeof(res));
	if (tr_api_search_args(r, &q, resp) < 0) {
		json_error_to_html(resp);
		return;
	}
	if (tr_db_search_products(r->db, &q, &r->who, &res, &err) < 0) {
		tr_search_result_release(&res);
		tr_srv__from_err(resp, &err);
		json_error_to_html(resp);
		return;
	}
	limit = q.limit ? q.limit : TR_SEARCH_LIMIT_DEFAULT;
	tr_xmlw_init(&w, &err);
	page_start(&w, "Catalog");
	tr_xmlw_printf(&w, "<h1>Catalog</h1>\n<p>Measured optical data of "
	    "translucent building materials: goniophotometer BTDF, "
	    "integrating-sphere transmittance, QA verdicts and exports for "
	    "Radiance and WINDOW.</p>\n");
	search_form(r, &w);
	shown = (long)res.n;
	tr_xmlw_printf(&w, "<p>%d product%s", (int)res.total,
	    res.total == 1 ? "" : "s");
	if (res.total > shown)
		tr_xmlw_printf(&w, ", %d to %d shown", (int)q.offset + 1,
		    (int)(q.offset + shown));
	tr_xmlw_printf(&w, ".</p>\n");
	if (res.n > 0) {
		tr_xmlw_printf(&w, "<form method=\"get\" action=\"/compare\">"
		    "\n<table class=\"catalog\">\n<thead><tr><th>Compare</th><th>"
		    "Product</th><th>Manufacturer</th><th>Type</th><th>Version"
		    "</th><th>QA</th><th>T(0)</th><th>T<sub>dd</sub></th></tr>"
		    "</thead>\n<tbody>\n");
		for (i = 0; i < res.n; i++) {
			const struct tr_search_row *row = &res.rows[i];

			tr_xmlw_printf(&w, "<tr><td><input type=\"checkbox\" "
			    "name=\"p\" value=\"");
			tr_xmlw_text(&w, row->slug, 0);
			tr_xmlw_printf(&w, "@%d\" aria-label=\"compare ",
			    row->version);
			tr_xmlw_text(&w, row->slug, 0);
			tr_xmlw_printf(&w, "\"></td><td><a href=\"/products/");
			tr_xmlw_text(&w, row->slug, 0);
			tr_xmlw_printf(&w, "\">");
			tr_xmlw_text(&w, row->name, 0);
			tr_xmlw_printf(&w, "</a></td><td>");
			tr_xmlw_text(&w, row->manufacturer_name, 0);
			tr_xmlw_printf(&w, "</td><td>");
			tr_xmlw_text(&w, row->type, 0);
			tr_xmlw_printf(&w, "</td><td>%d ", row->version);
			status_span(&w, row->status);
			tr_xmlw_printf(&w, "</td><td>");
			verdict_badge(&w, row->qa_verdict);
			tr_xmlw_printf(&w, "</td><td class=\"num\">");
			fixed_or_dash(&w, row->t0, 3);
			tr_xmlw_printf(&w, "</td><td class=\"num\">");
			fixed_or_dash(&w, row->tdd, 3);
			tr_xmlw_printf(&w, "</td></tr>\n");
		}
		tr_xmlw_printf(&w, "</tbody>\n</table>\n<p><button type=\""
		    "submit\">Compare the products ticked</button> (up to %d: "
		    "T(&theta;) on one plot)</p>\n</form>\n",
		    TR_APP_COMPARE_MAX);
	} else
		tr_xmlw_printf(&w, "<p>No product matches.</p>\n");
	tr_xmlw_printf(&w, "<p class=\"pages\">");
	if (q.offset > 0)
		page_link(r, &w, q.offset > limit ? q.offset - limit : 0,
		    "&larr; previous");
	if (q.offset + shown < res.total)
		page_link(r, &w, q.offset + shown, "next &rarr;");
	tr_xmlw_printf(&w, "</p>\n<p>The same list as JSON: <a href=\""
	    "/api/v1/products\">/api/v1/products</a>.</p>\n");
	tr_search_result_release(&res);
	page_end(resp, &w, 200);
}

/* ---- several products side by side -------------------------------- */

/* "slug" or "slug@N" into slug and *version (0: the latest visible). */
static int
parse_ref(const char *ref, char *slug, size_t len, int *version)
{
	const char *at = strchr(ref, '@');
	size_t n = at ? (size_t)(at - ref) : strlen(ref);

	*version = 0;
	if (n == 0 || n >= len)
		return -1;
	memcpy(slug, ref, n);
	slug[n] = '\0';
	if (at != NULL && (*version = tr_srv__parse_version(at + 1)) <= 0)
		return -1;
	return 0;
}

static void
cmp_cell(struct tr_xmlw *w, double v)
{
	tr_xmlw_printf(w, "<td class=\"num\">");
	fixed_or_dash(w, v, 4);
	tr_xmlw_printf(w, "</td>");
}

void
tr_html_compare(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	const char *refs[TR_APP_COMPARE_MAX];
	struct tr_version *v[TR_APP_COMPARE_MAX];
	struct tr_app_cmp_item it[TR_APP_COMPARE_MAX];
	struct tr_svg_cseries ser[TR_APP_COMPARE_MAX];
	struct tr_svg_cplot cp;
	struct tr_xmlw w, svg;
	double *th = NULL;
	size_t i, k, n, n_th = 0;
	const char *p;

	memset(v, 0, sizeof(v));
	memset(it, 0, sizeof(it));
	n = tr_srv__args(r, "p", refs, TR_APP_COMPARE_MAX);
	if (n == 0 || n > TR_APP_COMPARE_MAX) {
		char msg[160];

		snprintf(msg, sizeof(msg), "Tick 1 to %d products in the "
		    "catalog to compare them (here: %zu).", TR_APP_COMPARE_MAX,
		    n);
		tr_html_error(resp, 400, "Nothing to compare", msg);
		return;
	}
	for (i = 0; i < n; i++) {
		char slug[128];
		int version;

		if (parse_ref(refs[i], slug, sizeof(slug), &version) < 0) {
			tr_html_error(resp, 400, "Bad request", "Each p is "
			    "PRODUCT or PRODUCT@VERSION.");
			goto done;
		}
		if (tr_srv__load_visible(r, resp, slug, version, 0, &v[i]) < 0) {
			json_error_to_html(resp);
			goto done;
		}
		if (tr_app_compare_item(v[i], slug, &it[i], &err) < 0) {
			tr_srv__from_err(resp, &err);
			json_error_to_html(resp);
			goto done;
		}
		ser[i].label = it[i].label;
		ser[i].note = it[i].source == NULL ? "no T(theta)" :
		    strcmp(it[i].source, "sphere") == 0 ?
		    "integrating sphere" : "goniophotometer";
		ser[i].n = it[i].n;
		ser[i].theta_deg = it[i].theta_deg;
		ser[i].value = it[i].value;
	}
	if (tr_app_compare_angles(it, n, &th, &n_th, &err) < 0) {
		tr_srv__from_err(resp, &err);
		json_error_to_html(resp);
		goto done;
	}
	cp.title = "Directional-hemispherical transmittance";
	cp.subtitle = "T_dh(\xce\xb8_in) of each product: its sphere curve, else "
	    "its goniophotometer's";
	cp.n = n;
	cp.series = ser;
	tr_xmlw_init(&svg, &err);
	tr_svg_compare(&svg, &cp);
	tr_xmlw_init(&w, &err);
	page_start(&w, "Compare");
	tr_xmlw_printf(&w, "<h1>Compare %zu products</h1>\n<figure "
	    "class=\"compare\" id=\"compare-plot\">\n", n);
	/* Inline, without the XML declaration, so that its text is part
	 * of the page (and searchable). */
	p = svg.rc == 0 && svg.buf.data ? (const char *)svg.buf.data : "";
	if (strncmp(p, "<?xml", 5) == 0 && strchr(p, '\n') != NULL)
		p = strchr(p, '\n') + 1;
	tr_xmlw_printf(&w, "%s", p);
	tr_xmlw_printf(&w, "<figcaption>T<sub>dh</sub>(&theta;<sub>in"
	    "</sub>): measured values only, none interpolated.</figcaption>"
	    "\n</figure>\n<table class=\"compare\">\n<thead><tr><th>"
	    "</th>");
	for (i = 0; i < n; i++) {
		tr_xmlw_printf(&w, "<th><a href=\"/products/");
		tr_xmlw_text(&w, v[i]->sub.product_slug, 0);
		tr_xmlw_printf(&w, "/versions/%d\">", v[i]->version);
		tr_xmlw_text(&w, it[i].label, 0);
		tr_xmlw_printf(&w, "</a><br>");
		tr_xmlw_text(&w, it[i].name, 0);
		tr_xmlw_printf(&w, "</th>");
	}
	tr_xmlw_printf(&w, "</tr></thead>\n<tbody>\n");
	for (k = 0; k < n_th; k++) {
		char a[TR_XMLW_NUM_MAX];

		tr_xmlw_fixed_trim(a, th[k], 2);
		tr_xmlw_printf(&w, "<tr><th>T(%s&deg;)</th>", a);
		for (i = 0; i < n; i++)
			cmp_cell(&w, tr_app_compare_at(&it[i], th[k]));
		tr_xmlw_printf(&w, "</tr>\n");
	}
	tr_xmlw_printf(&w, "<tr class=\"summary\"><th>T(0)</th>");
	for (i = 0; i < n; i++)
		cmp_cell(&w, it[i].t0);
	tr_xmlw_printf(&w, "</tr>\n<tr><th>T<sub>dd</sub></th>");
	for (i = 0; i < n; i++)
		cmp_cell(&w, it[i].tdd);
	tr_xmlw_printf(&w, "</tr>\n<tr><th>R<sub>dh</sub></th>");
	for (i = 0; i < n; i++)
		cmp_cell(&w, it[i].rdh);
	tr_xmlw_printf(&w, "</tr>\n<tr><th>QA</th>");
	for (i = 0; i < n; i++) {
		tr_xmlw_printf(&w, "<td>");
		verdict_badge(&w, it[i].verdict);
		tr_xmlw_printf(&w, "</td>");
	}
	tr_xmlw_printf(&w, "</tr>\n<tr><th>Status</th>");
	for (i = 0; i < n; i++) {
		tr_xmlw_printf(&w, "<td>");
		status_span(&w, it[i].status);
		tr_xmlw_printf(&w, "</td>");
	}
	tr_xmlw_printf(&w, "</tr>\n</tbody>\n</table>\n<p>The same values: "
	    "<code>transreg compare</code>.</p>\n");
	if (svg.rc < 0 && w.rc == 0)
		w.rc = svg.rc;
	tr_xmlw_release(&svg);
	page_end(resp, &w, 200);
done:
	free(th);
	for (i = 0; i < TR_APP_COMPARE_MAX; i++) {
		tr_app_compare_item_release(&it[i]);
		tr_version_free(v[i]);
	}
}

/* ---- a product version -------------------------------------------- */

static void
meta_row(struct tr_xmlw *w, const char *k, const char *v)
{
	if (v == NULL || v[0] == '\0')
		return;
	tr_xmlw_printf(w, "<dt>%s</dt><dd>", k);
	tr_xmlw_text(w, v, 0);
	tr_xmlw_printf(w, "</dd>\n");
}

/* The summary's table (qa/summary.h): each value, with where it comes
 * from when sources; then what cannot be derived, and why. */
static void
summary_table(struct tr_xmlw *w, const struct tr_summary *sm, int sources)
{
	char num[TR_XMLW_NUM_MAX];
	int c, n = 0;

	tr_xmlw_printf(w, "<table class=\"summary\"><tr><th>figure</th>"
	    "<th>value</th>%s</tr>\n", sources ? "<th>from</th>" : "");
	for (c = 0; c < TR_SUM_N; c++) {
		if (isnan(sm->v[c]))
			continue;
		tr_xmlw_fixed(num, sm->v[c], 4);
		tr_xmlw_printf(w, "<tr><td>%s</td><td>%s</td>",
		    tr_summary_label(c), num);
		if (sources) {
			tr_xmlw_printf(w, "<td>");
			tr_xmlw_text(w, sm->from[c] ? sm->from[c] : "", 0);
			tr_xmlw_printf(w, "</td>");
		}
		tr_xmlw_printf(w, "</tr>\n");
	}
	tr_xmlw_printf(w, "</table>\n");
	for (c = 0; c < TR_SUM_N; c++) {
		if (!isnan(sm->v[c]))
			continue;
		tr_xmlw_printf(w, "%s<li>%s: ", n++ ? "" : "<p>Not derived:"
		    "</p>\n<ul class=\"not-derived\">\n", tr_summary_label(c));
		tr_xmlw_text(w, sm->why[c] ? sm->why[c] : "not derived", 0);
		tr_xmlw_printf(w, "</li>\n");
	}
	if (n > 0)
		tr_xmlw_printf(w, "</ul>\n");
}

/* The summary practitioners compare (qa/summary.h): of the gonio and
 * sphere data, or of a BSDF XML file with the file's header (material,
 * thermal data) as it came in. */
static void
bsdf_section(struct tr_xmlw *w, const struct tr_submission *s)
{
	const struct tr_bsdf_doc *d;
	struct tr_err err = TR_ERR_INIT;
	struct tr_summary sm;
	size_t i;

	if (s->n_docs == 0) {
		/* Gonio sets and sphere curves: the columns they give. */
		if (tr_summary_of_data(s, &sm, &err) < 0)
			return;
		tr_xmlw_printf(w, "<h2>Summary</h2>\n");
		summary_table(w, &sm, 1);
		return;
	}
	d = &s->docs[0];
	tr_xmlw_printf(w, "<h2>BSDF XML</h2>\n<p>");
	tr_xmlw_text(w, d->source ? d->source : "", 0);
	tr_xmlw_printf(w, ": %zu direction blocks, ", d->n_blocks);
	tr_xmlw_text(w, d->structure ? d->structure : "", 0);
	tr_xmlw_printf(w, "; the bsdf-xml download holds every one as it "
	    "came in.</p>\n");
	if (tr_summary_of(d, &sm, &err) == 0)
		summary_table(w, &sm, 0);
	tr_xmlw_printf(w, "<dl class=\"meta\">\n");
	for (i = 0; i < d->n_fields; i++) {
		tr_xmlw_printf(w, "<dt>");
		tr_xmlw_text(w, d->fields[i].name, 0);
		tr_xmlw_printf(w, "</dt><dd>");
		tr_xmlw_text(w, d->fields[i].value, 0);
		if (d->fields[i].unit != NULL) {
			tr_xmlw_printf(w, " ");
			tr_xmlw_text(w, d->fields[i].unit, 0);
		}
		tr_xmlw_printf(w, "</dd>\n");
	}
	tr_xmlw_printf(w, "</dl>\n");
}

static void
prov_rows(struct tr_xmlw *w, const char *what,
    const struct tr_provenance *p)
{
	tr_xmlw_printf(w, "<tr><td>");
	tr_xmlw_text(w, what, 0);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->lab ? p->lab : "", 0);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->instrument ? p->instrument : "", 0);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->method ? p->method : "", 0);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->measured_on ? p->measured_on : "", 0);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->sample_id ? p->sample_id : "", 0);
	tr_xmlw_printf(w, "</td><td class=\"num\">");
	fixed_or_dash(w, p->relative_uncertainty >= 0 ?
	    100 * p->relative_uncertainty : NAN, 1);
	tr_xmlw_printf(w, "</td><td>");
	tr_xmlw_text(w, p->orientation ? p->orientation : "", 0);
	tr_xmlw_printf(w, "</td></tr>\n");
}

static void
provenance(struct tr_xmlw *w, const struct tr_submission *s)
{
	char what[200];
	size_t i;

	tr_xmlw_printf(w, "<h2 id=\"provenance\">Provenance</h2>\n<table>\n"
	    "<thead><tr><th>Measurement</th><th>Lab</th><th>Instrument</th>"
	    "<th>Method</th><th>Measured</th><th>Sample</th><th>Unc. %%</th>"
	    "<th>Orientation</th></tr></thead>\n<tbody>\n");
	for (i = 0; i < s->n_sets; i++) {
		const struct tr_gonio_set *g = &s->sets[i];

		snprintf(what, sizeof(what), "%s %s, %zu incidences (%s)",
		    tr_kind_name(g->kind), tr_side_name(g->side), g->n_inc,
		    g->format ? g->format : "");
		prov_rows(w, what, &g->prov);
	}
	for (i = 0; i < s->n_curves; i++) {
		const struct tr_sphere_curve *c = &s->curves[i];

		snprintf(what, sizeof(what), "sphere %s %s, %zu angles",
		    tr_quantity_name(c->quantity), tr_side_name(c->side), c->n);
		prov_rows(w, what, &c->prov);
	}
	tr_xmlw_printf(w, "</tbody>\n</table>\n");
}

/* The stored QA run (the latest): derived quantities and the checks. */
static void
qa_section(struct tr_xmlw *w, const char *qa_text)
{
	struct tr_qa_view qv;
	size_t i;
	int k;

	tr_xmlw_printf(w, "<h2 id=\"qa\">Quality checks</h2>\n");
	if (tr_qa_view_from_json(&qv, qa_text) < 0) {
		tr_xmlw_printf(w, "<p>This version has not been checked.</p>\n");
		return;
	}
	tr_xmlw_printf(w, "<p>Run ");
	tr_xmlw_text(w, qv.ruleset, 0);
	tr_xmlw_printf(w, ", profile ");
	tr_xmlw_text(w, qv.profile, 0);
	tr_xmlw_printf(w, ", ");
	tr_xmlw_text(w, qv.at, 0);
	tr_xmlw_printf(w, ": ");
	verdict_badge(w, qv.verdict);
	tr_xmlw_printf(w, "</p>\n<table class=\"derived\">\n<thead><tr><th>"
	    "Derived quantity</th><th>Value</th><th>Source</th></tr></thead>\n"
	    "<tbody>\n");
	for (k = 0; k < TR_QA_VIEW_NQ; k++) {
		if (tr_qa_view_label_html(k) == NULL)
			continue;
		tr_xmlw_printf(w, "<tr><td>%s</td><td class=\"num\">",
		    tr_qa_view_label_html(k));
		fixed_or_dash(w, qv.q[k].value, 3);
		tr_xmlw_printf(w, "</td><td>");
		tr_xmlw_text(w, qv.q[k].source, 0);
		tr_xmlw_printf(w, "</td></tr>\n");
	}
	tr_xmlw_printf(w, "</tbody>\n</table>\n<table class=\"qa\">\n<thead>"
	    "<tr><th>Check</th><th>Rule</th><th>Verdict</th><th>Reason</th>"
	    "</tr></thead>\n<tbody>\n");
	for (i = 0; i < qv.n_checks; i++) {
		const struct tr_qa_view_check *c = &qv.check[i];

		tr_xmlw_printf(w, "<tr><td>");
		tr_xmlw_text(w, c->name, 0);
		tr_xmlw_printf(w, "</td><td class=\"num\">%d</td><td>",
		    c->version);
		verdict_badge(w, c->verdict);
		tr_xmlw_printf(w, "</td><td>");
		tr_xmlw_text(w, c->reason, 0);
		tr_xmlw_printf(w, "</td></tr>\n");
	}
	tr_xmlw_printf(w, "</tbody>\n</table>\n");
	tr_qa_view_release(&qv);
}

/* One review event as an item of the Review cell. */
struct event_ctx {
	struct tr_xmlw	*w;
	const char	*slug;
};

static int
event_item(const struct tr_review_event *ev, void *arg)
{
	struct event_ctx *c = arg;
	struct tr_xmlw *w = c->w;

	tr_xmlw_printf(w, "<li>");
	status_span(w, ev->to);
	tr_xmlw_printf(w, " <span class=\"time\">");
	tr_xmlw_text(w, ev->at, 0);
	tr_xmlw_printf(w, "</span> by ");
	tr_xmlw_text(w, ev->actor, 0);
	if (ev->qa_verdict != NULL) {
		tr_xmlw_printf(w, " (QA ");
		verdict_badge(w, ev->qa_verdict);
		tr_xmlw_printf(w, ")");
	}
	if (ev->reason != NULL && ev->reason[0] != '\0') {
		tr_xmlw_printf(w, ": <span class=\"reason\">");
		tr_xmlw_text(w, ev->reason, 0);
		tr_xmlw_printf(w, "</span>");
	}
	if (ev->override_reason != NULL) {
		tr_xmlw_printf(w, "<br><strong class=\"override\">QA override: ");
		tr_xmlw_text(w, ev->override_reason, 0);
		tr_xmlw_printf(w, "</strong>");
	}
	if (ev->superseded_by > 0) {
		tr_xmlw_printf(w, "; superseded by <a href=\"/products/");
		tr_xmlw_text(w, c->slug, 0);
		tr_xmlw_printf(w, "/versions/%d\">version %d</a>",
		    ev->superseded_by, ev->superseded_by);
	}
	tr_xmlw_printf(w, "</li>");
	return 0;
}

/* The versions table: each version the reader may see, its state and
 * its review history (the same events as the API's review_events). */
static void
versions_table(struct tr_req *r, struct tr_xmlw *w,
    const struct tr_version *v, const char *slug)
{
	struct event_ctx ec;
	size_t i;

	ec.w = w;
	ec.slug = slug;
	tr_xmlw_printf(w, "<h2 id=\"versions\">Versions</h2>\n<table "
	    "class=\"versions\">\n<thead><tr><th>Version</th><th>Status</th>"
	    "<th>Submitted</th><th>Note</th><th>Review</th></tr></thead>\n"
	    "<tbody>\n");
	for (i = 0; i < v->n_versions; i++) {
		const struct tr_version_row *row = &v->versions[i];
		struct tr_err err = TR_ERR_INIT;
		struct tr_version_state st;

		if (!tr_access_may_see(&r->who, row->status,
		    v->sub.manufacturer_slug))
			continue;
		memset(&st, 0, sizeof(st));
		tr_db_version_state(r->db, slug, row->version, &st, &err);
		tr_xmlw_printf(w, "<tr%s><td><a href=\"/products/",
		    row->version == v->version ? " class=\"current\"" : "");
		tr_xmlw_text(w, slug, 0);
		tr_xmlw_printf(w, "/versions/%d\">%d</a></td><td>", row->version,
		    row->version);
		status_span(w, row->status);
		tr_xmlw_printf(w, "</td><td class=\"time\">");
		tr_xmlw_text(w, row->created_at, 0);
		tr_xmlw_printf(w, "</td><td>");
		tr_xmlw_text(w, row->note ? row->note : "", 0);
		tr_xmlw_printf(w, "</td><td class=\"review\">");
		if (st.withdrawn_reason != NULL) {
			tr_xmlw_printf(w, "<p class=\"withdrawn\"><strong>"
			    "Withdrawn:</strong> ");
			tr_xmlw_text(w, st.withdrawn_reason, 0);
			if (st.superseded_by > 0) {
				tr_xmlw_printf(w, "; superseded by <a href=\""
				    "/products/");
				tr_xmlw_text(w, slug, 0);
				tr_xmlw_printf(w, "/versions/%d\">version %d</a>",
				    st.superseded_by, st.superseded_by);
			}
			tr_xmlw_printf(w, "</p>");
		}
		if (st.override_reason != NULL) {
			tr_xmlw_printf(w, "<p class=\"override\"><strong>"
			    "Published past failing QA:</strong> ");
			tr_xmlw_text(w, st.override_reason, 0);
			tr_xmlw_printf(w, "</p>");
		}
		tr_xmlw_printf(w, "<ul class=\"events\">");
		err = (struct tr_err)TR_ERR_INIT;
		if (tr_db_review_each(r->db, slug, row->version, event_item,
		    &ec, &err) < 0) {
			tr_xmlw_printf(w, "<li>the review history could not be "
			    "read: ");
			tr_xmlw_text(w, err.msg, 0);
			tr_xmlw_printf(w, "</li>");
		}
		tr_xmlw_printf(w, "</ul></td></tr>\n");
		tr_version_state_release(&st);
	}
	tr_xmlw_printf(w, "</tbody>\n</table>\n");
}

/* Whether the request asks for each incidence on its own colour scale
 * (?scale=incidence) rather than the product's one: 1, 0, or -1 for a
 * scale that is neither. */
static int
per_incidence(struct tr_req *r)
{
	const char *s = tr_srv__arg(r, "scale");

	if (s == NULL || strcmp(s, "product") == 0)
		return 0;
	return strcmp(s, "incidence") == 0 ? 1 : -1;
}

/* The src of a report file of slug@version (of its per-incidence
 * report when per_inc). */
static void
report_src(struct tr_xmlw *w, const char *slug, int version,
    const char *name, int per_inc)
{
	tr_xmlw_printf(w, "/products/");
	tr_xmlw_text(w, slug, 0);
	tr_xmlw_printf(w, "/versions/%d/report/", version);
	tr_xmlw_text(w, name, 0);
	if (per_inc)
		tr_xmlw_printf(w, "?scale=incidence");
}

/* The plots of the report, from the report library: the transmittance
 * plot, then per BTDF incidence its polar plot beside its false-colour
 * map, with the map's scale and its float map (EXR) as the report's
 * index.html gives them. */
static void
plots(struct tr_xmlw *w, const struct tr_export_out *rep,
    const struct tr_report_map *maps, size_t n_maps, const char *slug,
    int version, int per_inc)
{
	size_t i;

	tr_xmlw_printf(w, "<h2 id=\"plots\">Plots</h2>\n<div class=\"plots\">"
	    "\n");
	for (i = 0; i < rep->n; i++) {
		/* A BSDF XML product: T and R per side and band, and the
		 * heat maps of its matrices (export/bsdfplot.c). */
		if (strcmp(rep->file[i].name, "bands.svg") == 0) {
			tr_xmlw_printf(w, "<figure><img src=\"");
			report_src(w, slug, version, rep->file[i].name, per_inc);
			tr_xmlw_printf(w, "\" alt=\"T and R against the angle of "
			    "incidence per side and band\"><figcaption>T(&theta;) "
			    "and R(&theta;) per side and band</figcaption>"
			    "</figure>\n");
			continue;
		}
		if (strncmp(rep->file[i].name, "matrix-", 7) == 0) {
			tr_xmlw_printf(w, "<figure class=\"btdf\"><img "
			    "class=\"polar\" src=\"");
			report_src(w, slug, version, rep->file[i].name, per_inc);
			tr_xmlw_printf(w, "\" alt=\"heat map ");
			tr_xmlw_text(w, rep->file[i].name, 0);
			tr_xmlw_printf(w, "\"><figcaption>");
			tr_xmlw_text(w, rep->file[i].name, 0);
			tr_xmlw_printf(w, "</figcaption></figure>\n");
			continue;
		}
		if (strcmp(rep->file[i].name, "transmittance.svg") != 0)
			continue;
		tr_xmlw_printf(w, "<figure><img src=\"");
		report_src(w, slug, version, rep->file[i].name, per_inc);
		tr_xmlw_printf(w, "\" alt=\"transmittance against the angle of "
		    "incidence\"><figcaption>T(&theta;): sphere curve and "
		    "goniophotometer</figcaption></figure>\n");
	}
	tr_xmlw_printf(w, "</div>\n");
	if (n_maps == 0)
		return;
	tr_xmlw_printf(w, "<h3 id=\"maps\">BTDF per incidence</h3>\n<p>Above: "
	    "polar plot; below: false-colour map (radius &theta;<sub>out"
	    "</sub>, &phi;<sub>out</sub> 0 to the right, counter-clockwise; "
	    "grey: not measured) with its colour bar, BTDF in sr<sup>&minus;1"
	    "</sup>. %s The float map (EXR) holds the BTDF in sr<sup>&minus;1"
	    "</sup> as 32-bit float, NaN where not measured.</p>\n"
	    "<div class=\"plots\">\n", per_inc ? "Each incidence is drawn on "
	    "its own colour scale here (<a href=\"?scale=product#maps\">one "
	    "scale for the product</a>)." : "Every incidence of the product "
	    "is drawn on the same colour scale, so that the maps show how the "
	    "transmission falls off with the angle of incidence (<a href=\""
	    "?scale=incidence#maps\">each on its own scale</a>; <code>"
	    "transreg report --scale incidence</code>).");
	for (i = 0; i < n_maps; i++) {
		const struct tr_report_map *m = &maps[i];

		tr_xmlw_printf(w, "<figure class=\"btdf\"><img class=\"polar\" "
		    "src=\"");
		report_src(w, slug, version, m->svg, per_inc);
		tr_xmlw_printf(w, "\" alt=\"");
		tr_xmlw_text(w, "polar BTDF plot, ", 0);
		tr_xmlw_text(w, m->caption, 0);
		tr_xmlw_printf(w, "\">");
		if (m->png[0] != '\0') {
			tr_xmlw_printf(w, "<div class=\"mapbar\"><img "
			    "class=\"map\" width=\"%d\" height=\"%d\" src=\"",
			    TR_BTDFMAP_PNG_WIDTH, TR_BTDFMAP_SIDE);
			report_src(w, slug, version, m->png, per_inc);
			tr_xmlw_printf(w, "\" alt=\"");
			tr_xmlw_text(w, "BTDF map, ", 0);
			tr_xmlw_text(w, m->caption, 0);
			tr_xmlw_printf(w, "\"><img class=\"bar\" width=\"190\" "
			    "height=\"300\" src=\"");
			report_src(w, slug, version, m->bar, per_inc);
			tr_xmlw_printf(w, "\" alt=\"colour bar of the map, BTDF "
			    "in sr&#8315;&#185;\"></div>");
		}
		tr_xmlw_printf(w, "<figcaption>set %zu, ", m->set);
		tr_xmlw_text(w, m->caption, 0);
		if (m->png[0] != '\0') {
			tr_xmlw_printf(w, "<br><span class=\"scale\">scale: ");
			tr_xmlw_text(w, m->scale, 0);
			tr_xmlw_printf(w, "</span><br><a href=\"");
			report_src(w, slug, version, m->exr, per_inc);
			tr_xmlw_printf(w, "\">float map (EXR)</a>");
		} else
			tr_xmlw_printf(w, "<br>no map: this server has no image "
			    "support");
		tr_xmlw_printf(w, "</figcaption></figure>\n");
	}
	tr_xmlw_printf(w, "</div>\n");
}

/* A size as people read it: bytes below 1 KiB, else KiB or MiB with one
 * decimal (1 KiB = 1024 bytes). */
static void
human_size(char *buf, size_t len, size_t n)
{
	if (n < 1024)
		snprintf(buf, len, "%zu bytes", n);
	else if (n < 1024 * 1024)
		snprintf(buf, len, "%.1f KiB", (double)n / 1024);
	else
		snprintf(buf, len, "%.1f MiB", (double)n / (1024.0 * 1024));
}

/* A link per export format with the download's size, and to its -1/+1
 * sigma variants (FORMAT-low, FORMAT-high: the files named
 * SLUG-vN-low-..., SLUG-vN-high-...) for the formats that have them;
 * with a signing key, one per signature. */
static void
downloads(struct tr_req *r, struct tr_xmlw *w, const char *slug,
    int version, const char *status, int sig)
{
	const struct tr_export_format *f;

	tr_xmlw_printf(w, "<h2 id=\"downloads\">Downloads</h2>\n<table "
	    "class=\"downloads\">\n<thead><tr><th>Format</th><th>What</th>"
	    "<th>Use it for</th><th>Size</th><th>&#177;1 &#963; variants</th>"
	    "%s</tr></thead>\n<tbody>\n", sig ? "<th>Signature</th>" : "");
	for (f = tr_export_formats; f->name != NULL; f++) {
		tr_xmlw_printf(w, "<tr><td><a href=\"/api/v1/products/");
		tr_xmlw_text(w, slug, 0);
		tr_xmlw_printf(w, "/versions/%d/exports/", version);
		tr_xmlw_text(w, f->name, 0);
		tr_xmlw_printf(w, "\">");
		tr_xmlw_text(w, f->name, 0);
		tr_xmlw_printf(w, "</a></td><td>");
		tr_xmlw_text(w, f->summary, 0);
		tr_xmlw_printf(w, "</td><td>");
		tr_xmlw_text(w, f->use, 0);
		{
			char hs[40];
			size_t n;

			if (tr_srv__export_size(r, slug, version, status, f,
			    &n) == 0) {
				human_size(hs, sizeof(hs), n);
				tr_xmlw_printf(w, "</td><td class=\"num\" "
				    "data-bytes=\"%zu\" title=\"%zu bytes\">%s",
				    n, n, hs);
			} else
				tr_xmlw_printf(w, "</td><td class=\"num\">"
				    "unknown");
		}
		tr_xmlw_printf(w, "</td><td>");
		if (tr_export_format_has_variants(f)) {
			static const char *const vn[2] = { "low", "high" };
			int k;

			for (k = 0; k < 2; k++) {
				tr_xmlw_printf(w, "%s<a href=\"/api/v1/"
				    "products/", k ? " " : "");
				tr_xmlw_text(w, slug, 0);
				tr_xmlw_printf(w, "/versions/%d/exports/",
				    version);
				tr_xmlw_text(w, f->name, 0);
				tr_xmlw_printf(w, "-%s\" title=\"the %s1 sigma "
				    "materials\">%s</a>", vn[k], k ? "+" : "-",
				    vn[k]);
			}
		} else
			tr_xmlw_printf(w, "-");
		if (sig) {
			tr_xmlw_printf(w, "</td><td><a href=\"/api/v1/products/");
			tr_xmlw_text(w, slug, 0);
			tr_xmlw_printf(w, "/versions/%d/exports/", version);
			tr_xmlw_text(w, f->name, 0);
			tr_xmlw_printf(w, ".minisig\">minisig</a>");
		}
		tr_xmlw_printf(w, "</td></tr>\n");
	}
	tr_xmlw_printf(w, "</tbody>\n</table>\n");
	if (sig)
		tr_xmlw_printf(w, "<p>Check a download with <code>minisign -Vm "
		    "FILE -P KEY</code> and the registry's public key "
		    "(<a href=\"/api/v1/keys\">/api/v1/keys</a>).</p>\n");
}

/* The report of v in memory (the default profile's run, not stored),
 * borrowed from this thread's slot, which keeps the last one built.
 * With full, it holds the PNG and EXR maps; without, only what the page
 * shows and the SVG plots it links (the maps named, not encoded: most
 * of a report's time), the same bytes as a full one's.  A full report
 * kept serves both. */
static const struct tr_export_out *
report_of(struct tr_req *r, const struct tr_version *v, const char *slug,
    int per_inc, int full, struct tr_err *err)
{
	struct tr_slot *s = r->slot;
	char key[sizeof(s->rep_key)];
	int rc;

	snprintf(key, sizeof(key), "%s@%d%s", slug, v->version, per_inc ?
	    "#incidence" : "");
	if (s->rep != NULL && strcmp(s->rep_key, key) == 0 &&
	    (s->rep_full || !full))
		return s->rep;
	if (s->rep == NULL && (s->rep = calloc(1, sizeof(*s->rep))) == NULL) {
		tr_err_set(err, TR_ENOMEM, "out of memory");
		return NULL;
	}
	tr_export_out_release(s->rep);
	s->rep->n = 0;
	s->rep_key[0] = '\0';
	free(s->rep_maps);
	s->rep_maps = NULL;
	s->rep_n_maps = 0;
	rc = tr_app_report_build(s->rep, &s->rep_maps, &s->rep_n_maps, v, slug,
	    NULL, "default", per_inc, !full, err);
	if (rc < 0) {
		tr_export_out_release(s->rep);
		s->rep->n = 0;
		free(s->rep_maps);
		s->rep_maps = NULL;
		s->rep_n_maps = 0;
		return NULL;
	}
	snprintf(s->rep_key, sizeof(s->rep_key), "%s", key);
	s->rep_full = full;
	return s->rep;
}

/* The cached report of slug@version, if it is the one in the slot (and
 * holds the maps, when full). */
static const struct tr_export_out *
cached_report(struct tr_req *r, const char *slug, int version, int per_inc,
    int full)
{
	char key[sizeof(r->slot->rep_key)];

	snprintf(key, sizeof(key), "%s@%d%s", slug, version, per_inc ?
	    "#incidence" : "");
	return r->slot->rep != NULL && strcmp(r->slot->rep_key, key) == 0 &&
	    (r->slot->rep_full || !full) ? r->slot->rep : NULL;
}

/* The product page's numbers of v (loaded as its head only): from this
 * worker's slot, else from the version's stored QA run when it is this
 * build's and gives the same digits (tr_app_page_numbers_stored), else
 * from a QA run under the default profile over the version loaded in
 * full (tr_app_compare_item); then kept.  Returns 0; -1 with resp
 * filled in. */
static int
overview_numbers(struct tr_req *r, struct tr_resp *resp,
    const struct tr_version *v, const char *slug, struct tr_app_cmp_item *it)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_slot *s = r->slot;
	struct tr_version *full = NULL;
	char key[sizeof(s->ovw[0].key)];
	size_t i;
	int rc;

	memset(it, 0, sizeof(*it));
	snprintf(key, sizeof(key), "%s@%d", slug, v->version);
	for (i = 0; i < TR_SRV_OVW_ENTRIES; i++)
		if (strcmp(s->ovw[i].key, key) == 0) {
			it->t0 = s->ovw[i].t0;
			it->tdd = s->ovw[i].tdd;
			it->rdh = s->ovw[i].rdh;
			it->verdict = s->ovw[i].verdict;
			return 0;
		}
	/* The stored run's numbers when they are the ones a run now gives
	 * (TRANSREG_PAGE_STORED_QA=off: always a run). */
	if (!r->srv->o.no_stored_qa && tr_app_page_numbers_stored(r->db,
	    slug, v->version, 4, it))
		goto keep;
	if (tr_srv__load_visible(r, resp, slug, v->version, 0, &full) < 0)
		return -1;
	rc = tr_app_compare_item(full, slug, it, &err);
	tr_version_free(full);
	/* Only the numbers and the (static) verdict are read: nothing
	 * borrowed from the version freed above. */
	it->name = it->type = it->status = it->source = NULL;
	if (rc < 0) {
		tr_srv__from_err(resp, &err);
		return -1;
	}
keep:
	i = s->ovw_next++ % TR_SRV_OVW_ENTRIES;
	snprintf(s->ovw[i].key, sizeof(s->ovw[i].key), "%s", key);
	s->ovw[i].t0 = it->t0;
	s->ovw[i].tdd = it->tdd;
	s->ovw[i].rdh = it->rdh;
	s->ovw[i].verdict = it->verdict;
	return 0;
}

/* GET /products/SLUG: the product as a whole, distinct from any one
 * version's page: the latest visible version's summary (the numbers of
 * 'transreg show', from a QA run under the default profile) with a link
 * to its full page, and every version the reader may see. */
static void
product_overview(struct tr_req *r, struct tr_resp *resp, const char *slug)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_app_cmp_item it;
	struct tr_version *v = NULL;
	const struct tr_submission *s;
	struct tr_xmlw w;
	char num[TR_XMLW_NUM_MAX], title[300];
	size_t i, shown = 0;

	memset(&it, 0, sizeof(it));
	/* The head only: the numbers are kept per version (above). */
	if (tr_srv__load_visible(r, resp, slug, 0, TR_DB_LOAD_HEAD, &v) < 0) {
		json_error_to_html(resp);
		return;
	}
	s = &v->sub;
	if (overview_numbers(r, resp, v, slug, &it) < 0) {
		json_error_to_html(resp);
		goto done;
	}
	for (i = 0; i < v->n_versions; i++)
		shown += tr_access_may_see(&r->who, v->versions[i].status,
		    s->manufacturer_slug) != 0;
	snprintf(title, sizeof(title), "%s", s->product_name);
	tr_xmlw_init(&w, &err);
	page_start(&w, title);
	tr_xmlw_printf(&w, "<h1>");
	tr_xmlw_text(&w, s->product_name, 0);
	tr_xmlw_printf(&w, "</h1>\n<p class=\"product-summary\">Product "
	    "<code>");
	tr_xmlw_text(&w, slug, 0);
	tr_xmlw_printf(&w, "</code> by ");
	tr_xmlw_text(&w, v->manufacturer_name ? v->manufacturer_name :
	    s->manufacturer_name, 0);
	tr_xmlw_printf(&w, ": %zu version%s shown, the latest is version %d "
	    "(", shown, shown == 1 ? "" : "s", v->version);
	status_span(&w, v->status);
	tr_xmlw_printf(&w, ").</p>\n<h2 id=\"latest\">Latest version: "
	    "summary</h2>\n<dl class=\"meta\">\n");
	meta_row(&w, "Type", s->product_type);
	if (s->thickness_mm >= 0) {
		tr_xmlw_fixed_trim(num, s->thickness_mm, 3);
		tr_xmlw_printf(&w, "<dt>Thickness</dt><dd>%s mm</dd>\n", num);
	}
	tr_xmlw_printf(&w, "<dt>T(0)</dt><dd>");
	fixed_or_dash(&w, it.t0, 4);
	tr_xmlw_printf(&w, "</dd>\n<dt>T<sub>dd</sub></dt><dd>");
	fixed_or_dash(&w, it.tdd, 4);
	tr_xmlw_printf(&w, "</dd>\n<dt>R<sub>dh</sub></dt><dd>");
	fixed_or_dash(&w, it.rdh, 4);
	tr_xmlw_printf(&w, "</dd>\n<dt>QA</dt><dd>");
	verdict_badge(&w, it.verdict);
	tr_xmlw_printf(&w, " (default profile)</dd>\n");
	meta_row(&w, "Description", s->description);
	tr_xmlw_printf(&w, "</dl>\n<p><a class=\"latest\" href=\"/products/");
	tr_xmlw_text(&w, slug, 0);
	tr_xmlw_printf(&w, "/versions/%d\">Version %d in full: provenance, QA "
	    "table, plots and downloads</a> &middot; <a href=\"/api/v1/"
	    "products/", v->version, v->version);
	tr_xmlw_text(&w, slug, 0);
	tr_xmlw_printf(&w, "\">this product as JSON</a></p>\n");
	versions_table(r, &w, v, slug);
	page_end(resp, &w, 200);
done:
	tr_app_compare_item_release(&it);
	tr_version_free(v);
}

void
tr_html_product(struct tr_req *r, struct tr_resp *resp, const char *slug,
    int version)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_version_state st;
	const struct tr_export_out *rep = NULL;
	struct tr_version *v = NULL;
	const struct tr_submission *s;
	struct tr_xmlw w;
	char *qa_text = NULL, title[300], num[TR_XMLW_NUM_MAX];
	int per_inc = per_incidence(r);

	if (version == 0) {
		product_overview(r, resp, slug);
		return;
	}
	if (per_inc < 0) {
		tr_html_error(resp, 400, "Bad request", "The colour scale is "
		    "'product' (one for every incidence) or 'incidence' (each "
		    "its own).");
		return;
	}
	memset(&st, 0, sizeof(st));
	if (tr_srv__load_visible(r, resp, slug, version, 0, &v) < 0) {
		json_error_to_html(resp);
		return;
	}
	s = &v->sub;
	if (tr_db_qa_latest_verdicts_json(r->db, slug, v->version,
	    &qa_text, &err) < 0 ||
	    tr_db_version_state(r->db, slug, v->version, &st, &err) < 0 ||
	    (rep = report_of(r, v, slug, per_inc, 0, &err)) == NULL) {
		if (err.code == 0)
			tr_err_set(&err, TR_ENOMEM, "out of memory");
		tr_srv__from_err(resp, &err);
		json_error_to_html(resp);
		goto done;
	}
	snprintf(title, sizeof(title), "%s, version %d", s->product_name,
	    v->version);
	tr_xmlw_init(&w, &err);
	page_start(&w, title);
	tr_xmlw_printf(&w, "<h1>");
	tr_xmlw_text(&w, s->product_name, 0);
	tr_xmlw_printf(&w, "</h1>\n<p>Version %d, ", v->version);
	status_span(&w, v->status);
	tr_xmlw_printf(&w, "</p>\n");
	if (st.withdrawn_reason != NULL) {
		tr_xmlw_printf(&w, "<p class=\"notice\">This version was "
		    "withdrawn: ");
		tr_xmlw_text(&w, st.withdrawn_reason, 0);
		if (st.superseded_by > 0) {
			tr_xmlw_printf(&w, ". Use <a href=\"/products/");
			tr_xmlw_text(&w, slug, 0);
			tr_xmlw_printf(&w, "/versions/%d\">version %d</a> instead",
			    st.superseded_by, st.superseded_by);
		}
		tr_xmlw_printf(&w, ".</p>\n");
	}
	if (st.override_reason != NULL) {
		tr_xmlw_printf(&w, "<p class=\"notice\">Published although its "
		    "QA did not pass: ");
		tr_xmlw_text(&w, st.override_reason, 0);
		tr_xmlw_printf(&w, "</p>\n");
	}
	tr_xmlw_printf(&w, "<dl class=\"meta\">\n");
	meta_row(&w, "Product", s->product_slug);
	meta_row(&w, "Manufacturer", s->manufacturer_name);
	meta_row(&w, "Type", s->product_type);
	if (s->thickness_mm >= 0) {
		tr_xmlw_fixed_trim(num, s->thickness_mm, 3);
		tr_xmlw_printf(&w, "<dt>Thickness</dt><dd>%s mm</dd>\n", num);
	}
	meta_row(&w, "Description", s->description);
	meta_row(&w, "Submitted", v->created_at);
	meta_row(&w, "Submitter", s->submitter);
	meta_row(&w, "Note", s->note);
	meta_row(&w, "Content SHA-256", s->content_sha256);
	tr_xmlw_printf(&w, "</dl>\n<p><a href=\"/api/v1/products/");
	tr_xmlw_text(&w, slug, 0);
	tr_xmlw_printf(&w, "/versions/%d\">This version as JSON</a></p>\n",
	    v->version);
	versions_table(r, &w, v, slug);
	bsdf_section(&w, s);
	provenance(&w, s);
	qa_section(&w, qa_text);
	plots(&w, rep, r->slot->rep_maps, r->slot->rep_n_maps, slug,
	    v->version, per_inc);
	downloads(r, &w, slug, v->version, v->status, r->srv->o.key != NULL);
	page_end(resp, &w, 200);
done:
	free(qa_text);
	tr_version_state_release(&st);
	tr_version_free(v);
}

/* The report files the catalog serves, by the end of their names;
 * anything else of the report (qa.md, index.html) is not served. */
static const struct {
	const char	*suffix;
	const char	*ctype;
} report_types[] = {
	{ ".svg",	"image/svg+xml" },
	{ ".png",	"image/png" },
	{ ".exr",	"image/x-exr" },
};

static const char *
report_type(const char *name)
{
	size_t i, n = strlen(name), k;

	for (i = 0; i < sizeof(report_types) / sizeof(report_types[0]); i++) {
		k = strlen(report_types[i].suffix);
		if (n > k && strcmp(name + n - k, report_types[i].suffix) == 0)
			return report_types[i].ctype;
	}
	return NULL;
}

void
tr_html_report_file(struct tr_req *r, struct tr_resp *resp,
    const char *slug, int version, const char *name)
{
	struct tr_err err = TR_ERR_INIT;
	const struct tr_export_out *rep;
	const struct tr_export_file *f;
	struct tr_version *v = NULL;
	const char *ctype = report_type(name);
	char hex[TR_SHA256_HEX];
	size_t i;
	int yes = 0, per_inc = per_incidence(r), full;

	if (ctype == NULL || per_inc < 0) {
		tr_html_error(resp, 404, "Not found", "The report serves its "
		    "plots and maps only.");
		return;
	}
	/* A PNG or EXR map needs the full report; an SVG plot is in the
	 * page's too. */
	full = strcmp(ctype, "image/svg+xml") != 0;
	/* Who may see it is asked every time; only the plots are kept. */
	if ((rep = cached_report(r, slug, version, per_inc, full)) != NULL) {
		if (tr_db_may_see_version(r->db, &r->who, slug, version, &yes,
		    &err) < 0 && err.code != TR_ENOTFOUND) {
			tr_srv__from_err(resp, &err);
			return;
		}
		if (!yes) {
			/* As for a version that does not exist, byte for
			 * byte: the cache must not tell. */
			tr_srv__not_found(resp, slug, version);
			json_error_to_html(resp);
			return;
		}
	} else {
		if (tr_srv__load_visible(r, resp, slug, version, 0, &v) < 0) {
			json_error_to_html(resp);
			return;
		}
		if ((rep = report_of(r, v, slug, per_inc, full, &err)) ==
		    NULL) {
			tr_srv__from_err(resp, &err);
			tr_version_free(v);
			return;
		}
	}
	for (i = 0; i < rep->n; i++)
		if (strcmp(rep->file[i].name, name) == 0)
			break;
	if (i == rep->n) {
		tr_html_error(resp, 404, "Not found", "No such plot.");
		tr_version_free(v);
		return;
	}
	/* The bytes never change for a version; hashing a map of some
	 * ten kilobytes costs less than sending it. */
	f = &rep->file[i];
	tr_sha256_hex(f->data.data ? (const void *)f->data.data : "",
	    f->data.len, hex);
	snprintf(resp->etag, sizeof(resp->etag), "\"%s\"", hex);
	resp->cache = "max-age=300";
	if (tr_srv__etag_matches(tr_srv__header(r, "If-None-Match"),
	    resp->etag))
		resp->status = 304;
	else
		tr_srv__copy(resp, 200, ctype, f->data.data ?
		    (const void *)f->data.data : "", f->data.len);
	tr_version_free(v);
}
