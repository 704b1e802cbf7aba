/* hid.c - USB HID report descriptors and input reports of illuminance
 * sensors (HID Sensor Usage Tables, usage page 0x20), the arithmetic of a
 * sphere capture, and replay files.  Item encoding per the Device Class
 * Definition for HID 1.11, section 6.2.2; see hid.h for the contracts. */
#include <assert.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "common/num.h"
#include "common/textw.h"
#include "ingest/hid.h"
#include "ingest/lex_int.h"

/* Item types and tags (HID 1.11, 6.2.2.2 and 6.2.2.4 to 6.2.2.8). */
enum { T_MAIN = 0, T_GLOBAL = 1, T_LOCAL = 2, T_RESERVED = 3 };
enum {
	M_INPUT = 0x8, M_OUTPUT = 0x9, M_COLLECTION = 0xA, M_FEATURE = 0xB,
	M_END_COLLECTION = 0xC
};
enum {
	G_USAGE_PAGE = 0x0, G_LOGICAL_MIN = 0x1, G_LOGICAL_MAX = 0x2,
	G_PHYSICAL_MIN = 0x3, G_PHYSICAL_MAX = 0x4, G_UNIT_EXPONENT = 0x5,
	G_UNIT = 0x6, G_REPORT_SIZE = 0x7, G_REPORT_ID = 0x8,
	G_REPORT_COUNT = 0x9, G_PUSH = 0xA, G_POP = 0xB
};
enum {
	L_USAGE = 0x0, L_USAGE_MIN = 0x1, L_USAGE_MAX = 0x2,
	L_DESIGNATOR_INDEX = 0x3, L_DESIGNATOR_MIN = 0x4,
	L_DESIGNATOR_MAX = 0x5, L_STRING_INDEX = 0x7, L_STRING_MIN = 0x8,
	L_STRING_MAX = 0x9, L_DELIMITER = 0xA
};
#define LONG_ITEM	0xFE

static const char *const kind_names[] = { "input", "output", "feature" };

/* The global item state, saved by Push and restored by Pop.  The maxima
 * keep their raw bytes: HID item data are signed, but a device whose
 * minimum is not negative writes e.g. 0xFFFF (2 bytes) for 65535. */
struct globals {
	uint32_t	 usage_page;
	int64_t		 lmin, lmax, pmin, pmax;
	uint32_t	 lmax_raw, pmax_raw;
	int		 unit_exp;
	uint32_t	 unit;
	unsigned	 report_size, report_id, report_count;
};

struct urange {
	uint32_t	 lo, hi;
};

struct parser {
	const char		*name;
	const unsigned char	*d;
	size_t			 len;
	struct tr_hid_layout	*l;
	size_t			 fields_cap, colls_cap;
	struct globals		 g;
	struct globals		 stack[TR_HID_MAX_PUSH];
	size_t			 sp;
	int			 open[TR_HID_MAX_DEPTH];	/* colls index */
	size_t			 depth;
	struct urange		 usages[TR_HID_MAX_USAGES];
	size_t			 n_usages;
	int			 have_min;	/* Usage Minimum pending */
	uint32_t		 umin;
	size_t			 umin_off;
	int			 saw_id;	/* a Report ID item so far */
	int			 saw_plain;	/* a data item before any */
	struct tr_err		*err;
};


/* Report an error at byte off of the descriptor: "name: byte N: msg". */
static int
fail(struct parser *p, int code, size_t off, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int
fail(struct parser *p, int code, size_t off, const char *fmt, ...)
{
	char field[32], msg[sizeof(p->err->msg)];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	snprintf(field, sizeof(field), "byte %zu", off);
	return tr_err_field(p->err, code, p->name, field, "%s", msg);
}

static void
clear_locals(struct parser *p)
{
	p->n_usages = 0;
	p->have_min = 0;
}

/* A usage of 1 or 2 bytes is on the current usage page; one of 4 bytes
 * carries its own page (HID 1.11, 6.2.2.8). */
static uint32_t
full_usage(const struct parser *p, uint32_t u, unsigned bytes)
{
	return bytes == 4 ? u : (p->g.usage_page << 16) | (u & 0xFFFF);
}

static int
add_usage(struct parser *p, size_t off, uint32_t lo, uint32_t hi)
{
	if (p->n_usages == TR_HID_MAX_USAGES)
		return fail(p, TR_ETOOBIG, off, "more than %d usages before "
		    "one main item", TR_HID_MAX_USAGES);
	p->usages[p->n_usages].lo = lo;
	p->usages[p->n_usages].hi = hi;
	p->n_usages++;
	return 0;
}

static int
add_field(struct parser *p, size_t off, const struct tr_hid_field *f)
{
	struct tr_hid_layout *l = p->l;
	void *np;

	if (l->n_fields == TR_HID_MAX_FIELDS)
		return fail(p, TR_ETOOBIG, off, "more than %d fields",
		    TR_HID_MAX_FIELDS);
	if ((np = tr_ingest__grow(l->fields, &p->fields_cap, l->n_fields + 1,
	    sizeof(*l->fields), TR_HID_MAX_FIELDS)) == NULL)
		return tr_err_set(p->err, TR_ENOMEM, "out of memory");
	l->fields = np;
	l->fields[l->n_fields++] = *f;
	return 0;
}

/* The maximum as the device meant it: unsigned when the minimum is not
 * negative and the signed reading would put it below the minimum. */
static int64_t
resolve_max(int64_t min, int64_t max, uint32_t raw)
{
	return min >= 0 && max < min ? (int64_t)raw : max;
}

/* Input, Output or Feature: lay out report_count fields of report_size
 * bits after the fields already in this report, and give each its usage
 * (the last usage repeats for the fields past the list). */
static int
data_item(struct parser *p, size_t off, enum tr_hid_kind kind, uint32_t data)
{
	const struct globals *g = &p->g;
	struct tr_hid_field f;
	unsigned *bits = &p->l->bits[kind][g->report_id];
	unsigned long end;
	size_t r = 0, i;
	uint32_t k = 0, u;
	int rc;

	if (p->have_min)
		return fail(p, TR_EPARSE, p->umin_off, "usage minimum without "
		    "a usage maximum");
	if (g->report_size == 0)
		return fail(p, TR_EPARSE, off, "%s item with report size 0",
		    kind_names[kind]);
	if (!p->saw_id)
		p->saw_plain = 1;
	else if (g->report_id == 0)
		return fail(p, TR_EPARSE, off, "%s item without a report id "
		    "(a pop undid it) in a descriptor with report ids",
		    kind_names[kind]);
	end = (unsigned long)*bits +
	    (unsigned long)g->report_size * g->report_count;
	if (end > 8UL * TR_HID_MAX_REPORT)
		return fail(p, TR_ETOOBIG, off, "%s report %u is longer than "
		    "%d bytes", kind_names[kind], g->report_id,
		    TR_HID_MAX_REPORT);
	memset(&f, 0, sizeof(f));
	f.kind = kind;
	f.flags = data;
	f.report_id = g->report_id;
	f.bit_offset = *bits;
	f.bit_size = g->report_size;
	f.logical_min = g->lmin;
	f.logical_max = resolve_max(g->lmin, g->lmax, g->lmax_raw);
	f.physical_min = g->pmin;
	f.physical_max = resolve_max(g->pmin, g->pmax, g->pmax_raw);
	f.is_signed = f.logical_min < 0;
	f.unit = g->unit;
	f.unit_exponent = g->unit_exp;
	f.collection = p->depth > 0 ? p->open[p->depth - 1] : -1;
	f.offset = off;
	if (p->n_usages > 0 && f.logical_min > f.logical_max)
		return fail(p, TR_EPARSE, off, "logical minimum %" PRId64
		    " above logical maximum %" PRId64, f.logical_min,
		    f.logical_max);
	*bits = (unsigned)end;
	if (g->report_count == 0)
		goto done;
	if (p->n_usages == 0 || !(data & TR_HID_F_VARIABLE)) {
		f.usage = p->n_usages > 0 ? p->usages[0].lo : 0;
		f.count = g->report_count;
		if ((rc = add_field(p, off, &f)) < 0)
			return rc;
		goto done;
	}
	f.count = 0;
	for (i = 0; i < g->report_count; i++) {
		u = p->usages[r].lo + k;
		if (u < p->usages[r].hi)
			k++;
		else if (r + 1 < p->n_usages) {
			r++;
			k = 0;
		}
		if (f.count > 0 && u == f.usage) {
			f.count++;
			continue;
		}
		if (f.count > 0 && (rc = add_field(p, off, &f)) < 0)
			return rc;
		f.usage = u;
		f.bit_offset = *bits - (unsigned)(g->report_count - i) *
		    g->report_size;
		f.count = 1;
	}
	if ((rc = add_field(p, off, &f)) < 0)
		return rc;
done:
	clear_locals(p);
	return 0;
}

static int
main_item(struct parser *p, size_t off, unsigned tag, uint32_t u)
{
	struct tr_hid_layout *l = p->l;
	struct tr_hid_collection *c;
	void *np;

	switch (tag) {
	case M_INPUT:
		return data_item(p, off, TR_HID_INPUT, u);
	case M_OUTPUT:
		return data_item(p, off, TR_HID_OUTPUT, u);
	case M_FEATURE:
		return data_item(p, off, TR_HID_FEATURE, u);
	case M_COLLECTION:
		if (p->depth == TR_HID_MAX_DEPTH)
			return fail(p, TR_ETOOBIG, off, "collections nested "
			    "deeper than %d", TR_HID_MAX_DEPTH);
		if (l->n_colls == TR_HID_MAX_COLLECTIONS)
			return fail(p, TR_ETOOBIG, off, "more than %d "
			    "collections", TR_HID_MAX_COLLECTIONS);
		if ((np = tr_ingest__grow(l->colls, &p->colls_cap,
		    l->n_colls + 1, sizeof(*l->colls),
		    TR_HID_MAX_COLLECTIONS)) == NULL)
			return tr_err_set(p->err, TR_ENOMEM, "out of memory");
		l->colls = np;
		c = &l->colls[l->n_colls];
		c->type = u;
		c->usage = p->n_usages > 0 ? p->usages[0].lo : 0;
		c->parent = p->depth > 0 ? p->open[p->depth - 1] : -1;
		c->offset = off;
		p->open[p->depth++] = (int)l->n_colls++;
		clear_locals(p);
		return 0;
	case M_END_COLLECTION:
		if (p->depth == 0)
			return fail(p, TR_EPARSE, off, "end collection without "
			    "an open collection");
		p->depth--;
		clear_locals(p);
		return 0;
	default:
		return fail(p, TR_EPARSE, off, "reserved main item tag 0x%x",
		    tag);
	}
}

/* Unit Exponent: the HID tables give a 4-bit two's complement nibble
 * (0x0F is -1, 0x0E is -2); some devices write a whole signed byte
 * (0xFE for -2), which is the same number. */
static int
unit_exponent(struct parser *p, size_t off, uint32_t u, int64_t s, int *out)
{
	if (u <= 0xF)
		*out = (u & 0x8) ? (int)u - 16 : (int)u;
	else if (s >= -8 && s <= 7)
		*out = (int)s;
	else
		return fail(p, TR_EPARSE, off, "unit exponent 0x%" PRIx32
		    " is not within -8..7", u);
	return 0;
}

static int
global_item(struct parser *p, size_t off, unsigned tag, uint32_t u, int64_t s)
{
	struct globals *g = &p->g;

	switch (tag) {
	case G_USAGE_PAGE:
		if (u > 0xFFFF)
			return fail(p, TR_EPARSE, off, "usage page 0x%" PRIx32
			    " above 0xffff", u);
		g->usage_page = u;
		return 0;
	case G_LOGICAL_MIN:
		g->lmin = s;
		return 0;
	case G_LOGICAL_MAX:
		g->lmax = s;
		g->lmax_raw = u;
		return 0;
	case G_PHYSICAL_MIN:
		g->pmin = s;
		return 0;
	case G_PHYSICAL_MAX:
		g->pmax = s;
		g->pmax_raw = u;
		return 0;
	case G_UNIT_EXPONENT:
		return unit_exponent(p, off, u, s, &g->unit_exp);
	case G_UNIT:
		g->unit = u;
		return 0;
	case G_REPORT_SIZE:
		if (u > TR_HID_MAX_REPORT_SIZE)
			return fail(p, TR_ETOOBIG, off, "report size %" PRIu32
			    " above the cap of %d bits", u,
			    TR_HID_MAX_REPORT_SIZE);
		g->report_size = u;
		return 0;
	case G_REPORT_ID:
		if (u == 0 || u > 255)
			return fail(p, TR_EPARSE, off, "report id %" PRIu32
			    " is not within 1..255", u);
		if (p->saw_plain)
			return fail(p, TR_EPARSE, off, "report id after data "
			    "items without one");
		p->saw_id = 1;
		p->l->numbered = 1;
		g->report_id = u;
		return 0;
	case G_REPORT_COUNT:
		if (u > TR_HID_MAX_REPORT_COUNT)
			return fail(p, TR_ETOOBIG, off, "report count %" PRIu32
			    " above the cap of %d", u, TR_HID_MAX_REPORT_COUNT);
		g->report_count = u;
		return 0;
	case G_PUSH:
		if (p->sp == TR_HID_MAX_PUSH)
			return fail(p, TR_ETOOBIG, off, "more than %d pushes "
			    "without a pop", TR_HID_MAX_PUSH);
		p->stack[p->sp++] = *g;
		return 0;
	case G_POP:
		if (p->sp == 0)
			return fail(p, TR_EPARSE, off, "pop without push");
		*g = p->stack[--p->sp];
		return 0;
	default:
		return fail(p, TR_EPARSE, off, "reserved global item tag 0x%x",
		    tag);
	}
}

static int
local_item(struct parser *p, size_t off, unsigned tag, uint32_t u,
    unsigned bytes)
{
	uint32_t v = full_usage(p, u, bytes);

	switch (tag) {
	case L_USAGE:
		return add_usage(p, off, v, v);
	case L_USAGE_MIN:
		if (p->have_min)
			return fail(p, TR_EPARSE, off, "usage minimum after a "
			    "usage minimum");
		p->have_min = 1;
		p->umin = v;
		p->umin_off = off;
		return 0;
	case L_USAGE_MAX:
		if (!p->have_min)
			return fail(p, TR_EPARSE, off, "usage maximum without "
			    "a usage minimum");
		if ((v >> 16) != (p->umin >> 16) || v < p->umin)
			return fail(p, TR_EPARSE, off, "usage maximum 0x%08"
			    PRIx32 " below or on another page than the usage "
			    "minimum 0x%08" PRIx32, v, p->umin);
		p->have_min = 0;
		return add_usage(p, off, p->umin, v);
	case L_DESIGNATOR_INDEX: case L_DESIGNATOR_MIN: case L_DESIGNATOR_MAX:
	case L_STRING_INDEX: case L_STRING_MIN: case L_STRING_MAX:
	case L_DELIMITER:
		return 0;			/* not needed here */
	default:
		return fail(p, TR_EPARSE, off, "reserved local item tag 0x%x",
		    tag);
	}
}

static int
parse(struct parser *p)
{
	static const unsigned sizes[4] = { 0, 1, 2, 4 };
	size_t off = 0, left;
	unsigned char b;
	unsigned n, type, tag, i;
	uint32_t u;
	int64_t s;
	int rc;

	while (off < p->len) {
		b = p->d[off];
		left = p->len - off - 1;
		if (b == LONG_ITEM) {
			if (left < 2 || left - 2 < p->d[off + 1])
				return fail(p, TR_EPARSE, off, "long item "
				    "runs past the end of the descriptor");
			off += 3 + (size_t)p->d[off + 1];
			continue;
		}
		n = sizes[b & 0x3];
		type = (b >> 2) & 0x3;
		tag = b >> 4;
		if (left < n)
			return fail(p, TR_EPARSE, off, "item 0x%02x needs %u "
			    "data byte%s, the descriptor ends after %zu", b,
			    n, n == 1 ? "" : "s", left);
		u = 0;
		for (i = 0; i < n; i++)
			u |= (uint32_t)p->d[off + 1 + i] << (8 * i);
		if (n == 0)
			s = 0;
		else if (n == 4)
			s = (int32_t)u;
		else
			s = (u & (1UL << (8 * n - 1))) ?
			    (int64_t)u - ((int64_t)1 << (8 * n)) : (int64_t)u;
		switch (type) {
		case T_MAIN:
			rc = main_item(p, off, tag, u);
			break;
		case T_GLOBAL:
			rc = global_item(p, off, tag, u, s);
			break;
		case T_LOCAL:
			rc = local_item(p, off, tag, u, n);
			break;
		default:
			rc = fail(p, TR_EPARSE, off, "item 0x%02x has the "
			    "reserved type 3", b);
			break;
		}
		if (rc < 0)
			return rc;
		off += 1 + n;
	}
	if (p->depth > 0)
		return fail(p, TR_EPARSE,
		    p->l->colls[p->open[p->depth - 1]].offset,
		    "collection is not closed");
	if (p->have_min)
		return fail(p, TR_EPARSE, p->umin_off, "usage minimum without "
		    "a usage maximum");
	return 0;
}

int
tr_hid_parse(const char *name, const unsigned char *desc, size_t len,
    struct tr_hid_layout *out, struct tr_err *err)
{
	struct parser *p;
	int rc;

	memset(out, 0, sizeof(*out));
	if (name == NULL)
		name = "descriptor";
	if (len == 0)
		return tr_err_field(err, TR_EPARSE, name, NULL,
		    "empty report descriptor");
	if (len > TR_HID_MAX_DESCRIPTOR)
		return tr_err_field(err, TR_ETOOBIG, name, NULL,
		    "report descriptor of %zu bytes, above the cap of %d", len,
		    TR_HID_MAX_DESCRIPTOR);
	if ((p = calloc(1, sizeof(*p))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	p->name = name;
	p->d = desc;
	p->len = len;
	p->l = out;
	p->err = err;
	if ((rc = parse(p)) < 0)
		tr_hid_layout_release(out);
	free(p);
	return rc;
}

void
tr_hid_layout_release(struct tr_hid_layout *l)
{
	if (l == NULL)
		return;
	free(l->fields);
	free(l->colls);
	memset(l, 0, sizeof(*l));
}

static int
in_collection(const struct tr_hid_layout *l, int c, uint32_t usage)
{
	size_t steps = 0;

	while (c >= 0 && (size_t)c < l->n_colls && steps++ <= l->n_colls) {
		if (l->colls[c].usage == usage)
			return 1;
		c = l->colls[c].parent;
	}
	return 0;
}

int
tr_hid_find_illuminance(const struct tr_hid_layout *l,
    struct tr_hid_field *out, struct tr_err *err)
{
	const struct tr_hid_field *f;
	size_t i;

	for (i = 0; i < l->n_fields; i++) {
		f = &l->fields[i];
		if (f->kind != TR_HID_INPUT || !(f->flags & TR_HID_F_VARIABLE) ||
		    f->usage != TR_HID_USAGE_ILLUMINANCE ||
		    !in_collection(l, f->collection, TR_HID_USAGE_ALS))
			continue;
		if (f->bit_size > 32)
			return tr_err_field(err, TR_EPARSE, "descriptor", NULL,
			    "illuminance field (item at byte %zu) is %u bits "
			    "wide, above 32", f->offset, f->bit_size);
		if (f->unit != 0 && f->unit != TR_HID_UNIT_LUX)
			return tr_err_field(err, TR_EPARSE, "descriptor", NULL,
			    "illuminance field (item at byte %zu) has unit "
			    "0x%08" PRIx32 ", not lux (0x%08lx)", f->offset,
			    f->unit, TR_HID_UNIT_LUX);
		*out = *f;
		out->count = 1;
		return 0;
	}
	for (i = 0; i < l->n_colls; i++)
		if (l->colls[i].usage == TR_HID_USAGE_ALS)
			return tr_err_field(err, TR_ENOTFOUND, "descriptor",
			    NULL, "ambient light sensor (collection at byte "
			    "%zu) has no illuminance input field (usage "
			    "0x%04lx)", l->colls[i].offset,
			    TR_HID_USAGE_ILLUMINANCE & 0xFFFF);
	return tr_err_field(err, TR_ENOTFOUND, "descriptor", NULL,
	    "no ambient light sensor (usage page 0x%02x, usage 0x%02lx)",
	    TR_HID_PAGE_SENSOR, TR_HID_USAGE_ALS & 0xFFFF);
}

int
tr_hid_extract(const struct tr_hid_field *f, const unsigned char *report,
    size_t len, int64_t *raw, struct tr_err *err)
{
	const unsigned char *d = report;
	size_t n = len, need;
	uint64_t v = 0;
	unsigned i, bit;

	assert(f->bit_size >= 1 && f->bit_size <= 32);
	if (f->report_id != 0) {
		if (len == 0)
			return tr_err_set(err, TR_EPARSE, "empty report");
		if (report[0] != f->report_id)
			return 1;
		d++;
		n--;
	}
	need = ((size_t)f->bit_offset + f->bit_size + 7) / 8;
	if (n < need)
		return tr_err_set(err, TR_EPARSE, "report of %zu data bytes "
		    "is too short for bits %u..%u", n, f->bit_offset,
		    f->bit_offset + f->bit_size - 1);
	for (i = 0; i < f->bit_size; i++) {
		bit = f->bit_offset + i;
		if (d[bit / 8] & (1u << (bit % 8)))
			v |= (uint64_t)1 << i;
	}
	if (f->is_signed && (v & ((uint64_t)1 << (f->bit_size - 1))))
		*raw = (int64_t)v - ((int64_t)1 << f->bit_size);
	else
		*raw = (int64_t)v;
	return 0;
}

int
tr_hid_decode(const struct tr_hid_field *f, const unsigned char *report,
    size_t len, double *value, struct tr_err *err)
{
	int64_t raw;
	double v;
	int rc, e;

	if ((rc = tr_hid_extract(f, report, len, &raw, err)) != 0)
		return rc;
	if (raw < f->logical_min || raw > f->logical_max)
		return tr_err_set(err, TR_ERANGE, "value %" PRId64 " outside "
		    "the logical range %" PRId64 "..%" PRId64, raw,
		    f->logical_min, f->logical_max);
	v = (double)raw;
	if ((f->physical_min != 0 || f->physical_max != 0) &&
	    f->logical_max > f->logical_min)
		v = (double)f->physical_min + (v - (double)f->logical_min) *
		    (double)(f->physical_max - f->physical_min) /
		    (double)(f->logical_max - f->logical_min);
	/* Divide for negative exponents: 123 / 100 is nearer 1.23 than
	 * 123 * 0.01. */
	for (e = f->unit_exponent; e < 0; e++)
		v /= 10;
	for (; e > 0; e--)
		v *= 10;
	*value = v;
	return 0;
}

int
tr_hid_reading_stats(const double *v, size_t n, struct tr_hid_reading *out,
    struct tr_err *err)
{
	double sum = 0, ss = 0, m;
	size_t i;

	if (n == 0)
		return tr_err_set(err, TR_EUSAGE, "no values");
	for (i = 0; i < n; i++) {
		if (!tr_isfinite(v[i]))
			return tr_err_set(err, TR_ERANGE, "value %zu is not "
			    "finite", i + 1);
		sum += v[i];
	}
	m = sum / (double)n;
	for (i = 0; i < n; i++)
		ss += (v[i] - m) * (v[i] - m);
	out->n = n;
	out->mean = m;
	out->sd = n > 1 ? sqrt(ss / (double)(n - 1)) : 0;
	return 0;
}

int
tr_hid_transmittance(const struct tr_hid_reading *r,
    const struct tr_hid_reading *s, double theta_deg, double *t, double *u,
    struct tr_err *err)
{
	double a, b;

	if (!(r->mean > 0))
		return tr_err_set(err, TR_ERANGE, "reference reading %.6g lx "
		    "is not above 0", r->mean);
	if (s->mean < 0)
		return tr_err_set(err, TR_ERANGE, "sample reading %.6g lx at "
		    "%g degrees is negative", s->mean, theta_deg);
	if (s->mean > r->mean)
		return tr_err_set(err, TR_ERANGE, "sample reading %.6g lx at "
		    "%g degrees is above the reference %.6g lx", s->mean,
		    theta_deg, r->mean);
	a = s->sd / r->mean;
	b = s->mean * r->sd / (r->mean * r->mean);
	*t = s->mean / r->mean;
	*u = sqrt(a * a + b * b);
	if (!(*u <= 1))
		return tr_err_set(err, TR_ERANGE, "uncertainty %.6g at %g "
		    "degrees is above 1", *u, theta_deg);
	return 0;
}

int
tr_hid_sphere_csv(struct tr_buf *out, const char *comment, size_t n,
    const double *theta_deg, const double *t, const double *u,
    struct tr_err *err)
{
	const char *p = comment, *nl;
	char line[TR_MAX_TEXT + 1];
	size_t i, len;
	int rc;

	/* Each line a comment; the device's own strings in it are foreign
	 * text, so every line passes the sanitizer. */
	while (p != NULL && *p != '\0') {
		nl = strchr(p, '\n');
		len = nl != NULL ? (size_t)(nl - p) : strlen(p);
		if (len >= sizeof(line))
			len = sizeof(line) - 1;
		memcpy(line, p, len);
		line[len] = '\0';
		if ((rc = tr_buf_puts(out, "# ", err)) < 0 ||
		    (rc = tr_text_line(out, line, err)) < 0 ||
		    (rc = tr_buf_puts(out, "\n", err)) < 0)
			return rc;
		p = nl != NULL ? nl + 1 : NULL;
	}
	if ((rc = tr_buf_puts(out, "theta_deg,value,uncertainty\n", err)) < 0)
		return rc;
	for (i = 0; i < n; i++)
		if ((rc = tr_buf_printf(out, err, "%.10g,%.6f,%.6f\n",
		    theta_deg[i], t[i], u[i])) < 0)
			return rc;
	return 0;
}

int
tr_hid_parse_id(const char *s, unsigned *vid, unsigned *pid)
{
	unsigned v[2] = { 0, 0 };
	int i, k, d;

	for (i = 0; i < 2; i++) {
		for (k = 0; k < 4 && s[k] != '\0' && s[k] != ':'; k++) {
			if (s[k] >= '0' && s[k] <= '9')
				d = s[k] - '0';
			else if (s[k] >= 'a' && s[k] <= 'f')
				d = s[k] - 'a' + 10;
			else if (s[k] >= 'A' && s[k] <= 'F')
				d = s[k] - 'A' + 10;
			else
				return -1;
			v[i] = v[i] << 4 | (unsigned)d;
		}
		if (k == 0 || (i == 0 && s[k] != ':') ||
		    (i == 1 && s[k] != '\0'))
			return -1;
		s += k + 1;
	}
	*vid = v[0];
	*pid = v[1];
	return 0;
}

/* Replay files ------------------------------------------------------- */

#define REPLAY_MAGIC	"transreg-hid-replay/1"

struct replay {
	struct tr_ingest__lex	 lx;
	struct tr_hid_replay	*r;
	size_t			 desc_cap, data_cap, off_cap, len_cap;
	size_t			 readings_cap;
	int			 magic, device;
	long			 text_line[3];
};

static int
hexval(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

/* Append the hex bytes of the rest of the line (words of hex digit
 * pairs) to *buf of *len bytes and *cap allocated.  The item being read
 * started at byte base of *buf and may hold at most limit bytes.
 * Returns 0 or an error naming what. */
static int
hex_bytes(struct replay *rp, size_t *pos, unsigned char **buf, size_t *len,
    size_t *cap, size_t base, size_t limit, const char *what,
    struct tr_err *err)
{
	struct tr_ingest__field f;
	size_t i, n, start = *len;
	void *np;
	int hi, lo;

	while (tr_ingest__lex_word(&rp->lx, pos, &f)) {
		n = strlen(f.s);
		for (i = 0; i < n; i += 2) {
			if (i + 1 >= n || (hi = hexval(f.s[i])) < 0 ||
			    (lo = hexval(f.s[i + 1])) < 0)
				return tr_err_at(err, TR_EPARSE, rp->lx.name,
				    rp->lx.line, f.col + (long)i, "%s: "
				    "expected pairs of hex digits, got "
				    "'%.20s'", what, f.s + i);
			if (*len - base == limit)
				return tr_err_at(err, TR_ETOOBIG, rp->lx.name,
				    rp->lx.line, f.col + (long)i, "%s "
				    "above the cap of %zu bytes", what, limit);
			if ((np = tr_ingest__grow(*buf, cap, *len + 1, 1,
			    TR_MAX_FILE_BYTES)) == NULL)
				return tr_err_set(err, TR_ENOMEM,
				    "out of memory");
			*buf = np;
			(*buf)[(*len)++] = (unsigned char)(hi << 4 | lo);
		}
	}
	if (*len == start)
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, 1,
		    "%s: no bytes", what);
	return 0;
}

/* The rest of the line after the keyword, trimmed, as a device string. */
static int
text(struct replay *rp, size_t pos, int which, char *dst, struct tr_err *err)
{
	static const char *const names[] = { "manufacturer", "product",
	    "serial" };
	const char *s = rp->lx.buf + pos;
	size_t n;

	if (rp->text_line[which])
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, 1,
		    "'%s' given twice (line %ld)", names[which],
		    rp->text_line[which]);
	while (*s == ' ' || *s == '\t')
		s++;
	n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
		n--;
	if (n == 0 || n >= TR_HID_REPLAY_TEXT)
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line,
		    (long)pos + 1, "'%s' needs 1 to %d bytes of text",
		    names[which], TR_HID_REPLAY_TEXT - 1);
	memcpy(dst, s, n);
	dst[n] = '\0';
	rp->text_line[which] = rp->lx.line;
	return 0;
}

static int
reading(struct replay *rp, size_t *pos, struct tr_err *err)
{
	struct tr_hid_replay *r = rp->r;
	struct tr_hid_replay_reading *rd, *prev;
	struct tr_ingest__field f, extra;
	void *np;
	int rc;

	if (r->descriptor_len == 0)
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, 1,
		    "'reading' before the 'descriptor'");
	if (!tr_ingest__lex_word(&rp->lx, pos, &f))
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, 1,
		    "'reading' needs 'reference' or an angle");
	if (tr_ingest__lex_word(&rp->lx, pos, &extra))
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line,
		    extra.col, "unexpected '%.20s' after the reading", extra.s);
	if (r->n_readings == TR_HID_REPLAY_MAX_READINGS)
		return tr_err_at(err, TR_ETOOBIG, rp->lx.name, rp->lx.line, 1,
		    "more than %d readings", TR_HID_REPLAY_MAX_READINGS);
	if ((np = tr_ingest__grow(r->readings, &rp->readings_cap,
	    r->n_readings + 1, sizeof(*r->readings),
	    TR_HID_REPLAY_MAX_READINGS)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	r->readings = np;
	rd = &r->readings[r->n_readings];
	prev = r->n_readings > 0 ? rd - 1 : NULL;
	memset(rd, 0, sizeof(*rd));
	rd->line = rp->lx.line;
	rd->first = r->n_reports;
	if (strcmp(f.s, "reference") == 0) {
		if (prev != NULL)
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, f.col, "the reference must be the "
			    "first reading (line %ld)", r->readings[0].line);
		rd->reference = 1;
	} else {
		if (prev == NULL)
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, f.col, "the first reading must be "
			    "'reading reference'");
		if ((rc = tr_ingest__lex_number(&rp->lx, &f, "angle", 0, 90,
		    &rd->theta_deg, err)) < 0)
			return rc;
		if (!prev->reference && rd->theta_deg <= prev->theta_deg)
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, f.col, "angle '%.20s' is not above "
			    "the previous one, %g (line %ld)", f.s,
			    prev->theta_deg, prev->line);
	}
	r->n_readings++;
	return 0;
}

static int
report(struct replay *rp, size_t *pos, struct tr_err *err)
{
	struct tr_hid_replay *r = rp->r;
	size_t start, len;
	void *np;
	int rc;

	if (r->n_readings == 0)
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, 1,
		    "'report' before the first 'reading'");
	if (r->n_reports == TR_HID_REPLAY_MAX_REPORTS)
		return tr_err_at(err, TR_ETOOBIG, rp->lx.name, rp->lx.line, 1,
		    "more than %d reports", TR_HID_REPLAY_MAX_REPORTS);
	if ((np = tr_ingest__grow(r->report_off, &rp->off_cap,
	    r->n_reports + 1, sizeof(*r->report_off),
	    TR_HID_REPLAY_MAX_REPORTS)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	r->report_off = np;
	if ((np = tr_ingest__grow(r->report_len, &rp->len_cap,
	    r->n_reports + 1, sizeof(*r->report_len),
	    TR_HID_REPLAY_MAX_REPORTS)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	r->report_len = np;
	start = r->n_reports == 0 ? 0 : r->report_off[r->n_reports - 1] +
	    r->report_len[r->n_reports - 1];
	len = start;
	/* A report is its id byte and at most TR_HID_MAX_REPORT bytes. */
	if ((rc = hex_bytes(rp, pos, &r->data, &len, &rp->data_cap, start,
	    1 + TR_HID_MAX_REPORT, "report", err)) < 0)
		return rc;
	r->report_off[r->n_reports] = start;
	r->report_len[r->n_reports] = len - start;
	r->readings[r->n_readings - 1].n++;
	r->n_reports++;
	return 0;
}

static int
replay_line(struct replay *rp, struct tr_err *err)
{
	struct tr_hid_replay *r = rp->r;
	struct tr_ingest__field kw, f, extra;
	size_t pos = 0;

	if (!tr_ingest__lex_word(&rp->lx, &pos, &kw))
		return 0;
	if (!rp->magic) {
		if (strcmp(kw.s, REPLAY_MAGIC) != 0 ||
		    tr_ingest__lex_word(&rp->lx, &pos, &extra))
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, 1, "expected the first line '"
			    REPLAY_MAGIC "'");
		rp->magic = 1;
		return 0;
	}
	if (strcmp(kw.s, "report") == 0)
		return report(rp, &pos, err);
	if (strcmp(kw.s, "reading") == 0)
		return reading(rp, &pos, err);
	if (r->n_readings > 0)
		return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line,
		    kw.col, "'%.20s' after the first reading", kw.s);
	if (strcmp(kw.s, "device") == 0) {
		if (rp->device)
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, kw.col, "'device' given twice");
		if (!tr_ingest__lex_word(&rp->lx, &pos, &f) ||
		    tr_hid_parse_id(f.s, &r->vid, &r->pid) < 0 ||
		    tr_ingest__lex_word(&rp->lx, &pos, &extra))
			return tr_err_at(err, TR_EPARSE, rp->lx.name,
			    rp->lx.line, kw.col, "expected 'device VID:PID' "
			    "(hex)");
		rp->device = 1;
		return 0;
	}
	if (strcmp(kw.s, "manufacturer") == 0)
		return text(rp, pos, 0, r->manufacturer, err);
	if (strcmp(kw.s, "product") == 0)
		return text(rp, pos, 1, r->product, err);
	if (strcmp(kw.s, "serial") == 0)
		return text(rp, pos, 2, r->serial, err);
	if (strcmp(kw.s, "descriptor") == 0) {
		return hex_bytes(rp, &pos, &r->descriptor, &r->descriptor_len,
		    &rp->desc_cap, 0, TR_HID_MAX_DESCRIPTOR, "descriptor", err);
	}
	return tr_err_at(err, TR_EPARSE, rp->lx.name, rp->lx.line, kw.col,
	    "unknown keyword '%.20s'", kw.s);
}

int
tr_hid_replay_parse(const char *name, const unsigned char *data, size_t len,
    struct tr_hid_replay *out, struct tr_err *err)
{
	struct replay *rp;
	int rc;

	memset(out, 0, sizeof(*out));
	if ((rp = calloc(1, sizeof(*rp))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	rp->r = out;
	if ((rc = tr_ingest__lex_init(&rp->lx, name, data, len, err)) < 0)
		goto done;
	while ((rc = tr_ingest__lex_next(&rp->lx, err)) > 0) {
		if (tr_ingest__lex_blank(&rp->lx) ||
		    tr_ingest__lex_comment(&rp->lx))
			continue;
		if ((rc = replay_line(rp, err)) < 0)
			goto done;
	}
	if (rc < 0)
		goto done;
	if (!rp->magic)
		rc = tr_err_at(err, TR_EPARSE, rp->lx.name, 0, 0,
		    "no '" REPLAY_MAGIC "' line");
	else if (!rp->device)
		rc = tr_err_at(err, TR_EPARSE, rp->lx.name, 0, 0,
		    "no 'device' line");
	else if (out->descriptor_len == 0)
		rc = tr_err_at(err, TR_EPARSE, rp->lx.name, 0, 0,
		    "no 'descriptor' line");
	else if (out->n_readings == 0)
		rc = tr_err_at(err, TR_EPARSE, rp->lx.name, 0, 0,
		    "no 'reading' line");
done:
	if (rc < 0)
		tr_hid_replay_release(out);
	free(rp);
	return rc;
}

void
tr_hid_replay_release(struct tr_hid_replay *r)
{
	if (r == NULL)
		return;
	free(r->descriptor);
	free(r->data);
	free(r->report_off);
	free(r->report_len);
	free(r->readings);
	memset(r, 0, sizeof(*r));
}
