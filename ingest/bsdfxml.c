/* bsdfxml.c - LBNL/WINDOW BSDF XML files (docs/formats.md, "BSDF XML";
 * shared/formats/bsdf-xml.md): the Klems matrices of one wavelength band,
 * read with libxml2 from memory, each turned into one sector-grid
 * measurement set in the registry convention.
 *
 * libxml2 runs without network access, without loading a DTD and without
 * substituting entities; a DOCTYPE stops the parser at once (a BSDF XML
 * file has none, and it is where external entities would be declared).
 * The tree is then walked by element name; the numbers of ScatteringData
 * are tokenised here, so that errors name their line and column.
 *
 * Frames.  Radiance's reading of a WINDOW file (bsdf-xml.md section 2):
 * +Z toward the interior (WINDOW's back), X right as seen from the
 * interior, Y up; a column patch (theta, phi) is light propagating along
 * azimuth phi (the vector toward the source is -(s cos phi, s sin phi, .)),
 * a row patch the outgoing azimuth phi, both in that one X-Y frame.  The
 * registry (docs/conventions.md): WINDOW's front is the exterior, the
 * registry's front; +Z is the front's outward normal (toward the
 * exterior), X right as seen from the front, Y up.  So a vector
 * (x, y, z) of Radiance's frame is (-x, y, -z) in the registry's, a half
 * turn about Y (both frames right-handed), and an azimuth a becomes
 * 180 - a.  With s = sin theta, c = cos theta:
 *
 *   direction            toward source (Rad.)  registry         outgoing
 *   Transmission Front   (-s cp, -s sp, -c)    (s cp, -s sp, +c) +Z: front
 *   Transmission Back    (-s cp, -s sp, +c)    (s cp, -s sp, -c) -Z: back
 *   Reflection Front     (-s cp, -s sp, -c)    (s cp, -s sp, +c) +Z: front
 *   Reflection Back      (-s cp, -s sp, +c)    (s cp, -s sp, -c) -Z: back
 *
 * hence Transmission Front = btdf front, Transmission Back = btdf back,
 * Reflection Front = brdf front, Reflection Back = brdf back, and for
 * every block alike
 *
 *   incident (column) patch (theta, phi):  theta_in  = theta,
 *                                          phi_in    = 360 - phi
 *   outgoing (row) patch (theta, phi):     theta_out = theta,
 *                                          phi_out   = 180 - phi
 *
 * (the outgoing vector (s cp, s sp, .) becomes (-s cp, s sp, .)).  Check:
 * element [p][p] is WINDOW's undeviated (through or mirror) direction, and
 * phi_out - phi_in = (180 - phi) - (360 - phi) = 180 (mod 360) is exactly
 * the registry's through/mirror direction (theta, phi_in + 180).  A sector
 * keeps its width: the row patch [phi - h, phi + h) becomes
 * (180 - phi - h, 180 - phi + h]; the one centred on registry azimuth 0
 * (WINDOW phi = 180) is written [360 - h, 360 + h), the polar cap
 * [0, 360). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <libxml/parser.h>
#include <libxml/parserInternals.h>
#include <libxml/SAX2.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include "common/num.h"
#include "ingest/ingest.h"
#include "ingest/lex_int.h"
#include "num/angle.h"
#include "num/klems.h"

#define VALUE_MAX	1e7		/* sr^-1; messages say 1e7 */
#define ANGLE_EPS	1e-6		/* degrees: basis blocks */
#define N_DIR		4
#define MAX_POS		256		/* ScatteringData places kept */
#define TEXT_MAX	256		/* a name-like element's text */
#define SEEN_MAX	128		/* wavelengths listed in a message */

/* libxml2 2.12 made the structured error handler take a const error. */
#if LIBXML_VERSION >= 21200
#define XERR_CONST const
#else
#define XERR_CONST
#endif

static const struct dir {
	const char	*name;		/* WavelengthDataDirection */
	enum tr_kind	 kind;
	enum tr_side	 side;
} dirs[N_DIR] = {
	{ "Transmission Front",	TR_KIND_BTDF,	TR_SIDE_FRONT },
	{ "Transmission Back",	TR_KIND_BTDF,	TR_SIDE_BACK },
	{ "Reflection Front",	TR_KIND_BRDF,	TR_SIDE_FRONT },
	{ "Reflection Back",	TR_KIND_BRDF,	TR_SIDE_BACK },
};

/* Where the text of a ScatteringData element starts. */
struct pos {
	long	line, col;		/* col 0: unknown */
};

/* A matrix block of the wanted wavelength. */
struct found {
	xmlNodePtr	 block, data;
	const struct tr_klems_basis *basis;
	char		 wavelength[TEXT_MAX];	/* as the file spells it */
};

struct bx {
	const char	*name;
	const char	*wavelength;
	struct tr_err	*err;
	xmlDocPtr	 doc;
	long		 doctype_line;	/* > 0: the file has a DOCTYPE */
	int		 xerr_rank;	/* 0: no error kept */
	long		 xerr_line, xerr_col;
	char		 xerr_msg[256];
	struct pos	 pos[MAX_POS];
	size_t		 n_pos;
	struct found	 found[N_DIR];
	char		 seen[SEEN_MAX];	/* wavelengths in the file */
	char		 material[128];
	struct tr_ingest__lex lx;	/* only for its input checks */
};

/* --- libxml2 ------------------------------------------------------------ */

/* Keep where each ScatteringData's content starts: the parser stands on
 * the '>' of the start tag when the element is reported. */
static void
on_start(void *ctx, const xmlChar *localname, const xmlChar *prefix,
    const xmlChar *uri, int nb_namespaces, const xmlChar **namespaces,
    int nb_attributes, int nb_defaulted, const xmlChar **attributes)
{
	xmlParserCtxtPtr ctxt = ctx;
	struct bx *b = ctxt->_private;
	struct pos *p;

	xmlSAX2StartElementNs(ctx, localname, prefix, uri, nb_namespaces,
	    namespaces, nb_attributes, nb_defaulted, attributes);
	if (strcmp((const char *)localname, "ScatteringData") != 0 ||
	    ctxt->node == NULL || ctxt->input == NULL || b->n_pos == MAX_POS)
		return;
	p = &b->pos[b->n_pos++];
	p->line = ctxt->input->line;
	p->col = ctxt->input->col > 0 ? ctxt->input->col + 1 : 0;
	ctxt->node->_private = p;
}

/* A DOCTYPE: stop before its internal subset is even read. */
static void
on_doctype(void *ctx, const xmlChar *name, const xmlChar *external_id,
    const xmlChar *system_id)
{
	xmlParserCtxtPtr ctxt = ctx;
	struct bx *b = ctxt->_private;

	(void)name;
	(void)external_id;
	(void)system_id;
	b->doctype_line = ctxt->input != NULL && ctxt->input->line > 0 ?
	    ctxt->input->line : 1;
	xmlStopParser(ctxt);
}

/* How telling an error is: fatal before not, with a line before
 * without; 0 for warnings. */
static int
rank(XERR_CONST xmlError *e)
{
	if (e->level < XML_ERR_ERROR)
		return 0;
	return (e->level == XML_ERR_FATAL ? 1 : 0) + (e->line > 0 ? 2 : 1);
}

/* Keep the first of the most telling errors, on one line; print
 * nothing.  ctx is the parser context. */
static void
on_error(void *ctx, XERR_CONST xmlError *e)
{
	xmlParserCtxtPtr ctxt = ctx;
	struct bx *b;
	size_t n, i;
	int r;

	if (ctxt == NULL || (b = ctxt->_private) == NULL || e == NULL ||
	    (r = rank(e)) <= b->xerr_rank)
		return;
	b->xerr_rank = r;
	b->xerr_line = e->line;
	b->xerr_col = e->int2;
	snprintf(b->xerr_msg, sizeof(b->xerr_msg), "%s",
	    e->message ? e->message : "unknown error");
	for (i = 0; b->xerr_msg[i] != '\0'; i++)
		if ((unsigned char)b->xerr_msg[i] < 0x20)
			b->xerr_msg[i] = ' ';
	n = strlen(b->xerr_msg);
	while (n > 0 && b->xerr_msg[n - 1] == ' ')
		b->xerr_msg[--n] = '\0';
}

#if LIBXML_VERSION < 21300
/* Errors libxml2 raises without the parser context (encoding, I/O) go to
 * its global handlers: silence those while we parse. */
static void
quiet(void *ctx, const char *fmt, ...)
{
	(void)ctx;
	(void)fmt;
}
#endif

static int
parse_xml(struct bx *b, const unsigned char *data, size_t len)
{
	xmlParserCtxtPtr ctxt;
	int wf;

	xmlInitParser();
	if ((ctxt = xmlCreateMemoryParserCtxt((const char *)data,
	    (int)len)) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	/* No XML_PARSE_NOENT, XML_PARSE_DTDLOAD or XML_PARSE_HUGE. */
	xmlCtxtUseOptions(ctxt, XML_PARSE_NONET | XML_PARSE_NOERROR |
	    XML_PARSE_NOWARNING | XML_PARSE_NOCDATA | XML_PARSE_BIG_LINES);
	ctxt->_private = b;
	ctxt->sax->startElementNs = on_start;
	ctxt->sax->internalSubset = on_doctype;
	ctxt->sax->externalSubset = NULL;
	ctxt->sax->serror = on_error;
#if LIBXML_VERSION >= 21300
	xmlCtxtSetErrorHandler(ctxt, on_error, ctxt);
	xmlParseDocument(ctxt);
#else
	{
		xmlGenericErrorFunc gfn = xmlGenericError;
		xmlStructuredErrorFunc sfn = xmlStructuredError;
		void *gctx = xmlGenericErrorContext;
		void *sctx = xmlStructuredErrorContext;

		xmlSetGenericErrorFunc(NULL, quiet);
		xmlSetStructuredErrorFunc(ctxt, on_error);
		xmlParseDocument(ctxt);
		xmlSetStructuredErrorFunc(sctx, sfn);
		xmlSetGenericErrorFunc(gctx, gfn);
	}
#endif
	wf = ctxt->wellFormed;
	b->doc = ctxt->myDoc;
	ctxt->myDoc = NULL;
	if (b->xerr_rank == 0 && !wf) {
		XERR_CONST xmlError *e = xmlCtxtGetLastError(ctxt);

		if (e != NULL)
			on_error(ctxt, e);
	}
	xmlFreeParserCtxt(ctxt);
	if (b->doctype_line > 0)
		return tr_err_at(b->err, TR_EPARSE, b->name, b->doctype_line, 0,
		    "DOCTYPE declarations are not accepted (a BSDF XML file "
		    "has none; entities are never expanded)");
	if (!wf || b->doc == NULL)
		return tr_err_at(b->err, TR_EPARSE, b->name,
		    b->xerr_rank ? b->xerr_line : 0,
		    b->xerr_rank ? b->xerr_col : 0, "invalid XML: %s",
		    b->xerr_rank ? b->xerr_msg : "not well-formed");
	return 0;
}

/* --- the tree ----------------------------------------------------------- */

static long
line_of(xmlNodePtr n)
{
	long l = n != NULL ? xmlGetLineNo(n) : 0;

	return l > 0 ? l : 0;
}

static int
fail(struct bx *b, xmlNodePtr n, int code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int
fail(struct bx *b, xmlNodePtr n, int code, const char *fmt, ...)
{
	char msg[sizeof(b->err->msg)];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return tr_err_at(b->err, code, b->name, line_of(n), 0, "%s", msg);
}

static const char *
ename(xmlNodePtr n)
{
	return (const char *)n->name;
}

static int
is_el(xmlNodePtr n, const char *name)
{
	return n->type == XML_ELEMENT_NODE && strcmp(ename(n), name) == 0;
}

/* The child element of p called name, if any; a second one is an error,
 * and so is none when required. */
static int
only_child(struct bx *b, xmlNodePtr p, const char *name, int required,
    xmlNodePtr *out)
{
	xmlNodePtr c;

	*out = NULL;
	for (c = p->children; c != NULL; c = c->next) {
		if (!is_el(c, name))
			continue;
		if (*out != NULL)
			return fail(b, c, TR_EPARSE, "second '%s' in '%s' (the "
			    "first is on line %ld)", name, ename(p),
			    line_of(*out));
		*out = c;
	}
	if (*out == NULL && required)
		return fail(b, p, TR_EPARSE, "'%s' has no '%s'", ename(p), name);
	return 0;
}

/* Copy s into buf for a message: control and non-ASCII bytes become '?'. */
static void
printable(char *buf, size_t len, const char *s, size_t n)
{
	size_t i;

	if (len == 0)
		return;
	for (i = 0; i < n && i + 1 < len; i++)
		buf[i] = (unsigned char)s[i] < 0x20 ||
		    (unsigned char)s[i] >= 0x7f ? '?' : s[i];
	buf[i] = '\0';
}

/* The text of element e (its text children, trimmed of white space) into
 * buf, control characters shown as '?'.  Longer than the buffer is an
 * error unless truncate (then cut at a UTF-8 character boundary); so is
 * an element inside. */
static int
text_of(struct bx *b, xmlNodePtr e, char *buf, size_t len, int truncate)
{
	xmlNodePtr c;
	size_t n = 0, k, i, start;

	buf[0] = '\0';
	for (c = e->children; c != NULL; c = c->next) {
		const char *s = (const char *)c->content;

		if (c->type == XML_ELEMENT_NODE)
			return fail(b, c, TR_EPARSE, "'%s' holds an element "
			    "'%s', expected text", ename(e), ename(c));
		if (c->type != XML_TEXT_NODE || s == NULL)
			continue;
		k = strlen(s);
		if (n + k + 1 > len) {
			if (!truncate)
				return fail(b, e, TR_ETOOBIG, "'%s' is longer "
				    "than %zu bytes", ename(e), len - 1);
			k = len - 1 - n;
			while (k > 0 && ((unsigned char)s[k] & 0xc0) == 0x80)
				k--;
		}
		memcpy(buf + n, s, k);
		n += k;
		buf[n] = '\0';
	}
	while (n > 0 && strchr(" \t\r\n", buf[n - 1]) != NULL)
		buf[--n] = '\0';
	for (start = 0; start < n && strchr(" \t\r\n", buf[start]) != NULL;)
		start++;
	memmove(buf, buf + start, n - start + 1);
	for (i = 0; buf[i] != '\0'; i++)
		if ((unsigned char)buf[i] < 0x20 || buf[i] == 0x7f)
			buf[i] = '?';
	return 0;
}

/* The text of the child called name of p (required or not; "" when
 * absent). */
static int
child_text(struct bx *b, xmlNodePtr p, const char *name, int required,
    char *buf, size_t len, xmlNodePtr *out)
{
	xmlNodePtr c;
	int rc;

	buf[0] = '\0';
	if ((rc = only_child(b, p, name, required, &c)) < 0)
		return rc;
	if (out != NULL)
		*out = c;
	return c != NULL ? text_of(b, c, buf, len, 0) : 0;
}

/* A number element of an AngleBasisBlock. */
static int
child_number(struct bx *b, xmlNodePtr p, const char *name, int required,
    double *v, xmlNodePtr *c)
{
	char t[TEXT_MAX];
	const char *why;
	int rc;

	if ((rc = child_text(b, p, name, required, t, sizeof(t), c)) < 0 ||
	    *c == NULL)
		return rc;
	if (tr_parse_double(t, -1e6, 1e6, v, &why) < 0)
		return fail(b, *c, TR_EPARSE, "'%s' '%.32s' is %s", name, t,
		    strcmp(why, "empty") == 0 ? "empty" : "not a number");
	return 0;
}

/* The basis called name, or an error at n. */
static int
find_basis(struct bx *b, xmlNodePtr n, const char *name,
    const struct tr_klems_basis **out)
{
	if ((*out = tr_klems_find(name)) != NULL)
		return 0;
	return fail(b, n, TR_EPARSE, "unknown angle basis '%.64s' (transreg "
	    "reads LBNL/Klems Full, LBNL/Klems Half, LBNL/Klems Quarter)",
	    name);
}

static int
block_value(struct bx *b, xmlNodePtr blk, const struct tr_klems_basis *kb,
    int band, const char *name, double want, int required)
{
	xmlNodePtr c;
	double v;
	int rc;

	if ((rc = child_number(b, blk, name, required, &v, &c)) < 0 ||
	    c == NULL)
		return rc;
	if (fabs(v - want) <= ANGLE_EPS)
		return 0;
	return fail(b, c, TR_EPARSE, "angle basis '%s', band %d: '%s' is "
	    "%g, the standard basis has %g", kb->name, band, name, v, want);
}

/* An AngleBasis definition must name a standard basis and agree with it
 * block by block (bsdf-xml.md section 3.2). */
static int
check_basis(struct bx *b, xmlNodePtr ab)
{
	const struct tr_klems_basis *kb;
	char name[TEXT_MAX];
	xmlNodePtr c, nm, tb, np;
	double v;
	int k = 0, rc;

	if ((rc = child_text(b, ab, "AngleBasisName", 1, name, sizeof(name),
	    &nm)) < 0 || (rc = find_basis(b, nm, name, &kb)) < 0)
		return rc;
	for (c = ab->children; c != NULL; c = c->next) {
		const struct tr_klems_band *bd;

		if (!is_el(c, "AngleBasisBlock"))
			continue;
		if (k == kb->nbands)
			return fail(b, c, TR_EPARSE, "angle basis '%s' has more "
			    "than %d 'AngleBasisBlock's", kb->name, kb->nbands);
		bd = &kb->band[k];
		if ((rc = block_value(b, c, kb, k, "Theta", bd->theta_deg,
		    0)) < 0 ||
		    (rc = child_number(b, c, "nPhis", 1, &v, &np)) < 0)
			return rc;
		if (v != bd->nphi)
			return fail(b, np, TR_EPARSE, "angle basis '%s', band "
			    "%d: 'nPhis' is %g, the standard basis has %d",
			    kb->name, k, v, bd->nphi);
		if ((rc = only_child(b, c, "ThetaBounds", 1, &tb)) < 0 ||
		    (rc = block_value(b, tb, kb, k, "LowerTheta", bd->lo_deg,
		    1)) < 0 ||
		    (rc = block_value(b, tb, kb, k, "UpperTheta", bd->hi_deg,
		    1)) < 0)
			return rc;
		k++;
	}
	if (k != kb->nbands)
		return fail(b, ab, TR_EPARSE, "angle basis '%s' has %d "
		    "'AngleBasisBlock's, expected %d", kb->name, k,
		    kb->nbands);
	return 0;
}

static int
check_definition(struct bx *b, xmlNodePtr layer)
{
	char t[TEXT_MAX];
	xmlNodePtr dd, c, ids;
	int rc;

	if ((rc = only_child(b, layer, "DataDefinition", 1, &dd)) < 0 ||
	    (rc = child_text(b, dd, "IncidentDataStructure", 1, t, sizeof(t),
	    &ids)) < 0)
		return rc;
	if (strcasecmp(t, "Columns") != 0)
		return fail(b, ids, TR_EPARSE, "IncidentDataStructure '%.64s' "
		    "is not supported (only 'Columns')", t);
	for (c = dd->children; c != NULL; c = c->next)
		if (is_el(c, "AngleBasis") && (rc = check_basis(b, c)) < 0)
			return rc;
	return 0;
}

/* Note a wavelength of the file for the "none found" message. */
static void
saw(struct bx *b, const char *wl)
{
	size_t n = strlen(b->seen), k = strlen(wl);
	const char *p;

	for (p = b->seen; (p = strstr(p, wl)) != NULL; p += k)
		if ((p == b->seen || p[-1] == ' ') && (p[k] == ',' ||
		    p[k] == '\0'))
			return;
	if (n + k + 3 > sizeof(b->seen))
		return;				/* the list is long enough */
	if (n > 0) {
		memcpy(b->seen + n, ", ", 2);
		n += 2;
	}
	memcpy(b->seen + n, wl, k + 1);
}

static int
read_block(struct bx *b, xmlNodePtr blk, const char *wl)
{
	const struct tr_klems_basis *col, *row;
	char t[TEXT_MAX], cn[TEXT_MAX], rn[TEXT_MAX];
	xmlNodePtr dn, cb, rb, sd, st;
	int d, rc;

	if ((rc = child_text(b, blk, "WavelengthDataDirection", 1, t,
	    sizeof(t), &dn)) < 0)
		return rc;
	if (strcasecmp(t, "Absorbed Front") == 0 ||
	    strcasecmp(t, "Absorbed Back") == 0)
		return 0;			/* layer absorptances */
	for (d = 0; d < N_DIR; d++)
		if (strcasecmp(t, dirs[d].name) == 0)
			break;
	if (d == N_DIR)
		return fail(b, dn, TR_EPARSE, "unknown WavelengthDataDirection "
		    "'%.64s' (Transmission Front, Transmission Back, "
		    "Reflection Front, Reflection Back)", t);
	if (b->found[d].block != NULL)
		return fail(b, dn, TR_EPARSE, "second '%s' matrix for '%s' "
		    "(the first is on line %ld)", dirs[d].name, wl,
		    line_of(b->found[d].block));
	if ((rc = child_text(b, blk, "ColumnAngleBasis", 1, cn, sizeof(cn),
	    &cb)) < 0 || (rc = find_basis(b, cb, cn, &col)) < 0 ||
	    (rc = child_text(b, blk, "RowAngleBasis", 1, rn, sizeof(rn),
	    &rb)) < 0 || (rc = find_basis(b, rb, rn, &row)) < 0)
		return rc;
	if (col != row)
		return fail(b, rb, TR_EPARSE, "RowAngleBasis '%s' differs from "
		    "ColumnAngleBasis '%s' (transreg reads square matrices)",
		    row->name, col->name);
	if ((rc = child_text(b, blk, "ScatteringDataType", 0, t, sizeof(t),
	    &st)) < 0)
		return rc;
	if (st != NULL && strcasecmp(t, "BTDF") != 0)
		return fail(b, st, TR_EPARSE, "ScatteringDataType '%.64s' is not "
		    "supported (only 'BTDF': BSDF values in sr^-1)", t);
	if ((rc = only_child(b, blk, "ScatteringData", 1, &sd)) < 0)
		return rc;
	b->found[d].block = blk;
	b->found[d].data = sd;
	b->found[d].basis = col;
	snprintf(b->found[d].wavelength, sizeof(b->found[d].wavelength), "%s",
	    wl);
	return 0;
}

/* Every WavelengthData of the wanted band: its blocks. */
static int
read_wavelengths(struct bx *b, xmlNodePtr layer)
{
	char wl[TEXT_MAX];
	xmlNodePtr c, k;
	int rc, n_blk, d;

	for (c = layer->children; c != NULL; c = c->next) {
		if (!is_el(c, "WavelengthData"))
			continue;
		if ((rc = child_text(b, c, "Wavelength", 1, wl, sizeof(wl),
		    NULL)) < 0)
			return rc;
		saw(b, wl);
		if (strcasecmp(wl, b->wavelength) != 0)
			continue;
		for (k = c->children, n_blk = 0; k != NULL; k = k->next)
			if (is_el(k, "WavelengthDataBlock")) {
				n_blk++;
				if ((rc = read_block(b, k, wl)) < 0)
					return rc;
			}
		if (n_blk == 0)
			return fail(b, c, TR_EPARSE, "'WavelengthData' has no "
			    "'WavelengthDataBlock'");
	}
	for (d = 0; d < N_DIR; d++)
		if (b->found[d].block != NULL)
			return 0;
	return tr_err_at(b->err, TR_EPARSE, b->name, 0, 0, "no '%s' "
	    "transmission or reflection matrix in the file (%s%s)",
	    b->wavelength, b->seen[0] ? "it has: " : "it has no "
	    "WavelengthData", b->seen);
}

static int
walk(struct bx *b)
{
	xmlNodePtr root = xmlDocGetRootElement(b->doc), opt, layer, c, mat;
	char t[TEXT_MAX];
	int rc;

	if (root == NULL || !is_el(root, "WindowElement"))
		return fail(b, root, TR_EPARSE, "root element is '%.64s', "
		    "expected 'WindowElement'", root ? ename(root) : "");
	if ((rc = child_text(b, root, "FileType", 0, t, sizeof(t), &c)) < 0)
		return rc;
	if (c != NULL && strcmp(t, "BSDF") != 0)
		return fail(b, c, TR_EPARSE, "FileType is '%.64s', expected "
		    "'BSDF'", t);
	if ((rc = only_child(b, root, "Optical", 1, &opt)) < 0 ||
	    (rc = only_child(b, opt, "Layer", 1, &layer)) < 0)
		return rc;
	if ((rc = only_child(b, layer, "Material", 0, &mat)) < 0)
		return rc;
	if (mat != NULL && (rc = only_child(b, mat, "Name", 0, &c)) == 0 &&
	    c != NULL)
		rc = text_of(b, c, b->material, sizeof(b->material), 1);
	if (rc < 0 || (rc = check_definition(b, layer)) < 0)
		return rc;
	return read_wavelengths(b, layer);
}

/* --- ScatteringData ----------------------------------------------------- */

struct scan {
	long	line, col;		/* of the next byte; col 0: unknown */
	size_t	k;			/* values read */
	int	comma_ok;		/* a value came since the last comma */
};

static void
advance(struct scan *s, const char *p, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++) {
		if (p[i] == '\n') {
			s->line++;
			s->col = 1;
		} else if (s->col > 0) {
			s->col++;
		}
	}
}

static int
bad_value(struct bx *b, const struct scan *s, const char *tok, size_t n,
    int code, const char *what)
{
	char shown[40];

	printable(shown, sizeof(shown), tok, n);
	return tr_err_at(b->err, code, b->name, s->line, s->col,
	    "value '%s'%s %s", shown, n >= sizeof(shown) ? "..." : "", what);
}

/* The numbers of one text node: separated by white space, each perhaps
 * followed by one comma. */
static int
scan_text(struct bx *b, struct scan *s, const char *p, double *m,
    size_t nn, const struct tr_klems_basis *kb)
{
	const char *why;
	size_t n;
	double v;

	while (*p != '\0') {
		if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
			advance(s, p++, 1);
			continue;
		}
		if (*p == ',') {
			if (!s->comma_ok)
				return tr_err_at(b->err, TR_EPARSE, b->name,
				    s->line, s->col, "comma without a value "
				    "before it in 'ScatteringData'");
			s->comma_ok = 0;
			advance(s, p++, 1);
			continue;
		}
		n = strcspn(p, " \t\r\n,");
		if (s->k == nn)
			return tr_err_at(b->err, TR_EPARSE, b->name, s->line,
			    s->col, "'ScatteringData' has more than %zu values "
			    "(%d x %d for %s)", nn, kb->npatches, kb->npatches,
			    kb->name);
		if (tr_parse_double_n(p, n, -HUGE_VAL, HUGE_VAL, &v,
		    &why) < 0) {
			if (strcmp(why, "not finite") == 0)
				return bad_value(b, s, p, n, TR_ERANGE,
				    "is not finite");
			return bad_value(b, s, p, n, TR_EPARSE,
			    strcmp(why, "too long") == 0 ? "is too long" :
			    "is not a number");
		}
		if (v < 0)
			return bad_value(b, s, p, n, TR_ERANGE, "is negative");
		if (v > VALUE_MAX)
			return bad_value(b, s, p, n, TR_ERANGE, "is above 1e7");
		m[s->k++] = v;
		s->comma_ok = 1;
		advance(s, p, n);
		p += n;
	}
	return 0;
}

/* Read the nn = N x N values of sd into m, row-major: m[o * N + i] is
 * outgoing patch o, incident patch i (bsdf-xml.md section 4). */
static int
read_matrix(struct bx *b, xmlNodePtr sd, const struct tr_klems_basis *kb,
    double *m)
{
	size_t nn = (size_t)kb->npatches * (size_t)kb->npatches;
	const struct pos *ps = sd->_private;
	struct scan s;
	xmlNodePtr c;
	int rc;

	s.line = ps != NULL ? ps->line : line_of(sd);
	s.col = ps != NULL ? ps->col : 0;
	s.k = 0;
	s.comma_ok = 0;
	for (c = sd->children; c != NULL; c = c->next) {
		const char *t = (const char *)c->content;

		if (c->type == XML_TEXT_NODE) {
			if (t != NULL && (rc = scan_text(b, &s, t, m, nn,
			    kb)) < 0)
				return rc;
		} else if (c->type == XML_COMMENT_NODE) {
			if (s.col > 0)
				s.col += 4;		/* <!-- */
			advance(&s, t ? t : "", t ? strlen(t) : 0);
			if (s.col > 0)
				s.col += 3;		/* --> */
		} else {
			return fail(b, c, TR_EPARSE, "'ScatteringData' may hold "
			    "only numbers, not %s%s%s", c->type ==
			    XML_ELEMENT_NODE ? "an element '" : "markup",
			    c->type == XML_ELEMENT_NODE ? ename(c) : "",
			    c->type == XML_ELEMENT_NODE ? "'" : "");
		}
	}
	if (s.k < nn)
		return tr_err_at(b->err, TR_EPARSE, b->name, s.line, s.col,
		    "'ScatteringData' ends after %zu values, expected %zu "
		    "(%d x %d for %s)", s.k, nn, kb->npatches, kb->npatches,
		    kb->name);
	return 0;
}

/* --- sets --------------------------------------------------------------- */

/* The registry azimuths of a patch (see the head of the file). */
static double
incident_phi(const struct tr_klems_patch *p)
{
	return p->band == 0 ? 0 : tr_num_wrap360(360.0 - p->phi_deg);
}

static void
outgoing_sector(const struct tr_klems_patch *p, double *c, double *lo,
    double *hi)
{
	double h = (p->phi_hi_deg - p->phi_lo_deg) / 2;

	*c = tr_num_wrap360(180.0 - p->phi_deg);
	if (p->band == 0) {
		*lo = 0;
		*hi = 360;
		return;
	}
	*lo = *c - h;
	*hi = *c + h;
	if (*lo < 0) {
		*lo += 360;
		*hi += 360;
	}
}

static int
build_set(struct bx *b, int d, const double *m, struct tr_gonio_set *set)
{
	const struct found *f = &b->found[d];
	const struct tr_klems_basis *kb = f->basis;
	struct tr_klems_patch pi, po;
	size_t n = (size_t)kb->npatches, i, o;
	char note[512];
	int rc;

	memset(set, 0, sizeof(*set));
	tr_provenance_init(&set->prov);
	set->kind = dirs[d].kind;
	set->side = dirs[d].side;
	set->layout = TR_LAYOUT_SECTORS;
	snprintf(note, sizeof(note), "bsdf-xml: '%s' %s matrix, %s (WINDOW "
	    "front = exterior = registry front)%s%s%s", dirs[d].name,
	    f->wavelength, kb->name, b->material[0] ? ", material '" : "",
	    b->material, b->material[0] ? "'" : "");
	if ((set->format = tr_strdup("bsdf-xml")) == NULL ||
	    (set->prov.orientation = tr_strdup(note)) == NULL ||
	    (set->inc = calloc(n, sizeof(*set->inc))) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	for (i = 0; i < n; i++) {
		struct tr_incidence *inc = &set->inc[i];

		if ((rc = tr_incidence_alloc(inc, n, 1, b->err)) < 0)
			return rc;
		set->n_inc = i + 1;
		tr_klems_patch(kb, (int)i, &pi);
		inc->theta_in_deg = pi.theta_deg;
		inc->phi_in_deg = incident_phi(&pi);
		for (o = 0; o < n; o++) {
			tr_klems_patch(kb, (int)o, &po);
			inc->theta_deg[o] = po.theta_deg;
			inc->theta_lo_deg[o] = po.theta_lo_deg;
			inc->theta_hi_deg[o] = po.theta_hi_deg;
			outgoing_sector(&po, &inc->phi_deg[o],
			    &inc->phi_lo_deg[o], &inc->phi_hi_deg[o]);
			inc->value[o] = m[o * n + i];
		}
	}
	return 0;
}

static int
build_sets(struct bx *b, struct tr_gonio_set **sets, size_t *n_sets)
{
	struct tr_gonio_set *out;
	size_t n = 0, i, np;
	double *m;
	int d, rc = 0;

	if ((out = calloc(N_DIR, sizeof(*out))) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	for (d = 0; d < N_DIR && rc == 0; d++) {
		if (b->found[d].block == NULL)
			continue;
		np = (size_t)b->found[d].basis->npatches;
		if ((m = malloc(np * np * sizeof(*m))) == NULL) {
			rc = tr_err_set(b->err, TR_ENOMEM, "out of memory");
			break;
		}
		if ((rc = read_matrix(b, b->found[d].data, b->found[d].basis,
		    m)) == 0)
			rc = build_set(b, d, m, &out[n++]);
		free(m);
	}
	if (rc < 0) {
		for (i = 0; i < n; i++)
			tr_gonio_set_release(&out[i]);
		free(out);
		return rc;
	}
	*sets = out;
	*n_sets = n;
	return 0;
}

int
tr_ingest_bsdf_xml(const char *name, const unsigned char *data, size_t len,
    const char *wavelength, struct tr_gonio_set **sets, size_t *n_sets,
    struct tr_err *err)
{
	struct bx *b;
	int rc;

	*sets = NULL;
	*n_sets = 0;
	if ((b = calloc(1, sizeof(*b))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	b->name = name != NULL ? name : "";
	b->wavelength = wavelength != NULL ? wavelength : "Visible";
	b->err = err;
	/* The size cap, empty input and NUL bytes, as for every reader. */
	if ((rc = tr_ingest__lex_init(&b->lx, b->name, data, len, err)) == 0 &&
	    (rc = parse_xml(b, data, len)) == 0 &&
	    (rc = walk(b)) == 0)
		rc = build_sets(b, sets, n_sets);
	xmlFreeDoc(b->doc);
	free(b);
	return rc;
}
