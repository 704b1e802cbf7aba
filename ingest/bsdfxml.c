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

#include "common/buf.h"
#include "common/num.h"
#include "num/bsdftree.h"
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
#define MAX_LAYERS	16		/* Layer elements of one file */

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
	size_t		 doc_ix;		/* its block in doc */
	char		 wavelength[TEXT_MAX];	/* as the file spells it */
};

struct bx {
	const char	*name;
	const char	*wavelength;	/* the band of the sets; NULL: chosen */
	const char	*band;		/* the band chosen */
	int		 fallback;	/* no Visible: band chosen instead */
	int		 layer;		/* the Layer being read, 0-based */
	struct tr_err	*err;
	xmlDocPtr	 doc_x;
	struct tr_bsdf_doc doc;		/* the file as it came in */
	long		 blk_line[TR_MAX_BSDF_BLOCKS];
	struct pending {
		xmlNodePtr	 sd, blk;
		const struct tr_klems_basis *col, *row;
		int		 absorbed;
	}		 pend[TR_MAX_BSDF_BLOCKS];	/* values to read */
	int		 tree;			/* 0 matrix, 3, 4 tensor tree */
	int		 rows;			/* IncidentDataStructure Rows */
	int		 geometry;		/* has a Geometry element */
	char		 geometry_format[32];
	struct tr_buf	 comments;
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
	b->doc_x = ctxt->myDoc;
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
	if (!wf || b->doc_x == NULL)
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
 * buf, control characters but tab and newline shown as '?'.  Longer
 * than the buffer is an error unless truncate (then cut at a UTF-8
 * character boundary); so is an element inside. */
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
	/* Tabs and newlines are the text's own (a Comments element of
	 * several lines): kept, as every writer of a line-oriented format
	 * passes the text through common/textw.h; other controls, which XML
	 * 1.0 cannot hold but as references, are shown as '?'. */
	for (i = 0; buf[i] != '\0'; i++)
		if (((unsigned char)buf[i] < 0x20 && buf[i] != '\t' &&
		    buf[i] != '\n') || buf[i] == 0x7f)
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

static int	keep(struct bx *b, char **dst, const char *text);
static int	read_values(struct bx *b, xmlNodePtr sd,
		    const struct tr_klems_basis *col,
		    const struct tr_klems_basis *row, int absorbed,
		    struct tr_bsdf_block *db);
static int	read_tree(struct bx *b, xmlNodePtr sd,
		    struct tr_bsdf_block *db);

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
	if (k != 0 && k != kb->nbands)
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
	int rc, rows = 0, tree = 0;

	if ((rc = only_child(b, layer, "DataDefinition", 1, &dd)) < 0 ||
	    (rc = child_text(b, dd, "IncidentDataStructure", 1, t, sizeof(t),
	    &ids)) < 0)
		return rc;
	if (strcasecmp(t, "Rows") == 0)
		rows = 1;
	else if (strcasecmp(t, "TensorTree3") == 0)
		tree = 3;
	else if (strcasecmp(t, "TensorTree4") == 0)
		tree = 4;
	else if (strcasecmp(t, "Columns") != 0)
		return fail(b, ids, TR_EPARSE, "IncidentDataStructure '%.64s' "
		    "is not supported (Columns, Rows, TensorTree3, "
		    "TensorTree4)", t);
	if (b->layer > 0 && (rows != b->rows || tree != b->tree))
		return fail(b, ids, TR_EPARSE, "Layer %d's "
		    "IncidentDataStructure '%.64s' differs from the first "
		    "Layer's '%s' (transreg keeps one per file)", b->layer + 1,
		    t, b->doc.structure);
	b->rows = rows;
	b->tree = tree;
	if (b->layer == 0 && (rc = keep(b, &b->doc.structure, b->rows ?
	    "Rows" : b->tree == 3 ? "TensorTree3" : b->tree == 4 ?
	    "TensorTree4" : "Columns")) < 0)
		return rc;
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

/* A copy of text for the document, or an out-of-memory error. */
static int
keep(struct bx *b, char **dst, const char *text)
{
	if (text == NULL || text[0] == '\0') {
		*dst = NULL;
		return 0;
	}
	if ((*dst = tr_strdup(text)) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	return 0;
}

/* Read one WavelengthDataBlock of band wl (WavelengthData wd, of the
 * Layer b->layer) into the document, with its band's unit and type and
 * its LayerNumber (NULL: none); choose_band later picks the blocks of the
 * sets. */
static int
read_block(struct bx *b, xmlNodePtr wd, xmlNodePtr blk, const char *wl,
    const char *wl_unit, const char *wl_type, const char *layer_no,
    const char *comments)
{
	const struct tr_klems_basis *col = NULL, *row = NULL;
	char t[TEXT_MAX], cn[TEXT_MAX], rn[TEXT_MAX], ss[TEXT_MAX],
	    ds[TEXT_MAX];
	struct tr_bsdf_block *db;
	xmlNodePtr dn, cb, rb = NULL, sd, st;
	size_t k;
	int d, rc, absorbed;

	if ((rc = child_text(b, blk, "WavelengthDataDirection", 1, t,
	    sizeof(t), &dn)) < 0)
		return rc;
	absorbed = strcasecmp(t, "Absorbed Front") == 0 ? 1 :
	    strcasecmp(t, "Absorbed Back") == 0 ? 2 : 0;
	for (d = 0; d < N_DIR; d++)
		if (strcasecmp(t, dirs[d].name) == 0)
			break;
	if (d == N_DIR && !absorbed)
		return fail(b, dn, TR_EPARSE, "unknown WavelengthDataDirection "
		    "'%.64s' (Transmission Front, Transmission Back, "
		    "Reflection Front, Reflection Back, Absorbed Front, "
		    "Absorbed Back)", t);
	for (k = 0; k < b->doc.n_blocks; k++) {
		const struct tr_bsdf_block *o = &b->doc.blocks[k];

		/* No LayerNumber is the system's, as the export writes it. */
		if (o->layer == b->layer &&
		    strcasecmp(o->layer_number ? o->layer_number : "System",
		    layer_no ? layer_no : "System") == 0 &&
		    strcasecmp(o->wavelength, wl) == 0 &&
		    strcasecmp(o->direction, t) == 0)
			return fail(b, dn, TR_EPARSE, "second '%s' matrix for "
			    "'%s'%s%s%s (the first is on line %ld)",
			    d < N_DIR ? dirs[d].name : t, wl, d == N_DIR &&
			    layer_no ? ", LayerNumber '" : "", d == N_DIR &&
			    layer_no ? layer_no : "", d == N_DIR && layer_no ?
			    "'" : "", b->blk_line[k]);
	}
	if (b->doc.n_blocks == TR_MAX_BSDF_BLOCKS)
		return fail(b, blk, TR_ETOOBIG, "more than %d "
		    "'WavelengthDataBlock's", TR_MAX_BSDF_BLOCKS);
	if (b->tree == 0) {
		if ((rc = child_text(b, blk, "ColumnAngleBasis", 1, cn,
		    sizeof(cn), &cb)) < 0 ||
		    (rc = find_basis(b, cb, cn, &col)) < 0 ||
		    (rc = child_text(b, blk, "RowAngleBasis", !absorbed, rn,
		    sizeof(rn), &rb)) < 0 ||
		    (rb != NULL && (rc = find_basis(b, rb, rn, &row)) < 0))
			return rc;
		/* An absorptance (one value per incidence) may name only
		 * its incident basis: the schema does not ask for both. */
		if (rb == NULL)
			row = col;
		if (col != row && !absorbed)
			return fail(b, rb, TR_EPARSE, "RowAngleBasis '%s' "
			    "differs from ColumnAngleBasis '%s' (transreg reads "
			    "square matrices)", row->name, col->name);
	} else {
		if ((rc = child_text(b, blk, "AngleBasis", 1, cn, sizeof(cn),
		    &cb)) < 0)
			return rc;
		if (strcasecmp(cn, "LBNL/Shirley-Chiu") != 0)
			return fail(b, cb, TR_EPARSE, "a tensor tree's "
			    "AngleBasis is '%.64s', expected "
			    "'LBNL/Shirley-Chiu'", cn);
	}
	if ((rc = child_text(b, blk, "ScatteringDataType", 0, t, sizeof(t),
	    &st)) < 0)
		return rc;
	if (st != NULL && strcasecmp(t, "BTDF") != 0 && !absorbed)
		return fail(b, st, TR_EPARSE, "ScatteringDataType '%.64s' is not "
		    "supported (only 'BTDF': BSDF values in sr^-1)", t);
	if ((rc = only_child(b, blk, "ScatteringData", 1, &sd)) < 0 ||
	    (rc = child_text(b, wd, "SourceSpectrum", 0, ss, sizeof(ss),
	    NULL)) < 0 ||
	    (rc = child_text(b, wd, "DetectorSpectrum", 0, ds, sizeof(ds),
	    NULL)) < 0)
		return rc;
	db = &b->doc.blocks[b->doc.n_blocks];
	b->blk_line[b->doc.n_blocks] = line_of(blk);
	b->doc.n_blocks++;
	db->tree = b->tree;
	db->layer = b->layer;
	if ((rc = keep(b, &db->wavelength, wl)) < 0 ||
	    (rc = keep(b, &db->wavelength_unit, wl_unit)) < 0 ||
	    (rc = keep(b, &db->wavelength_type, wl_type)) < 0 ||
	    (rc = keep(b, &db->layer_number, layer_no)) < 0 ||
	    (rc = keep(b, &db->comments, comments)) < 0 ||
	    (rc = keep(b, &db->source_spectrum, ss)) < 0 ||
	    (rc = keep(b, &db->detector_spectrum, ds)) < 0 ||
	    (rc = keep(b, &db->direction, d < N_DIR ? dirs[d].name :
	    absorbed == 1 ? "Absorbed Front" : "Absorbed Back")) < 0 ||
	    (rc = keep(b, &db->column_basis, col ? col->name : NULL)) < 0 ||
	    (rc = keep(b, &db->row_basis, rb != NULL && row ? row->name :
	    NULL)) < 0 ||
	    (rc = keep(b, &db->data_type, st ? t : NULL)) < 0)
		return rc;
	if (db->wavelength == NULL &&
	    (db->wavelength = tr_strdup("")) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	/* The values are read once the structure of every block is known
	 * to be right (read_all_values). */
	b->pend[b->doc.n_blocks - 1].sd = sd;
	b->pend[b->doc.n_blocks - 1].col = col;
	b->pend[b->doc.n_blocks - 1].row = row;
	b->pend[b->doc.n_blocks - 1].absorbed = absorbed;
	b->pend[b->doc.n_blocks - 1].blk = blk;
	return 0;
}

/* The direction index of a block's direction, or N_DIR (absorbed). */
static int
dir_of(const struct tr_bsdf_block *k)
{
	int d;

	for (d = 0; d < N_DIR; d++)
		if (strcasecmp(k->direction, dirs[d].name) == 0)
			return d;
	return N_DIR;
}

/* Does the first Layer have a transmission or reflection matrix of band
 * wl? */
static int
has_band(const struct bx *b, const char *wl)
{
	size_t k;

	for (k = 0; k < b->doc.n_blocks; k++)
		if (b->doc.blocks[k].layer == 0 &&
		    dir_of(&b->doc.blocks[k]) < N_DIR &&
		    strcasecmp(b->doc.blocks[k].wavelength, wl) == 0)
			return 1;
	return 0;
}

/* The band of the sets: the one asked for; else Visible, else Solar,
 * else the first band of the first Layer with a matrix.  Then its
 * blocks into found[]. */
static int
choose_band(struct bx *b)
{
	size_t k;
	int d, n = 0;

	if (b->wavelength != NULL)
		b->band = b->wavelength;
	else if (has_band(b, "Visible"))
		b->band = "Visible";
	else {
		b->fallback = 1;
		b->band = has_band(b, "Solar") ? "Solar" : NULL;
		for (k = 0; b->band == NULL && k < b->doc.n_blocks; k++)
			if (b->doc.blocks[k].layer == 0 &&
			    dir_of(&b->doc.blocks[k]) < N_DIR)
				b->band = b->doc.blocks[k].wavelength;
	}
	for (k = 0; b->band != NULL && k < b->doc.n_blocks; k++) {
		const struct tr_bsdf_block *db = &b->doc.blocks[k];

		if (db->layer != 0 || (d = dir_of(db)) == N_DIR ||
		    strcasecmp(db->wavelength, b->band) != 0 ||
		    b->found[d].block != NULL)
			continue;
		b->found[d].block = b->pend[k].blk;
		b->found[d].data = b->pend[k].sd;
		b->found[d].basis = b->pend[k].col;
		b->found[d].doc_ix = k;
		snprintf(b->found[d].wavelength,
		    sizeof(b->found[d].wavelength), "%s", db->wavelength);
		n++;
	}
	if (n > 0)
		return 0;
	return tr_err_at(b->err, TR_EPARSE, b->name, 0, 0, "no '%s' "
	    "transmission or reflection matrix in the file (%s%s)",
	    b->wavelength ? b->wavelength : "Visible", b->seen[0] ?
	    "it has: " : "it has no WavelengthData", b->seen);
}

/* The values of every block, in file order. */
static int
read_all_values(struct bx *b)
{
	size_t k;
	int rc;

	for (k = 0; k < b->doc.n_blocks; k++) {
		const struct pending *p = &b->pend[k];

		if (b->tree != 0)
			rc = read_tree(b, p->sd, &b->doc.blocks[k]);
		else
			rc = read_values(b, p->sd, p->col, p->row, p->absorbed,
			    &b->doc.blocks[k]);
		if (rc < 0)
			return rc;
	}
	return 0;
}

/* Every WavelengthData: its blocks into the document, those of the
 * wanted band also into found[]. */
static int
read_wavelengths(struct bx *b, xmlNodePtr layer)
{
	char wl[TEXT_MAX], ln[TEXT_MAX], cm[TR_MAX_TEXT];
	xmlChar *unit, *type;
	xmlNodePtr c, k, w, lnp, cmp;
	int rc, n_blk;

	for (c = layer->children; c != NULL; c = c->next) {
		if (!is_el(c, "WavelengthData"))
			continue;
		if ((rc = child_text(b, c, "Wavelength", 1, wl, sizeof(wl),
		    &w)) < 0 ||
		    (rc = child_text(b, c, "LayerNumber", 0, ln, sizeof(ln),
		    &lnp)) < 0 ||
		    (rc = only_child(b, c, "Comments", 0, &cmp)) < 0 ||
		    (cmp != NULL && (rc = text_of(b, cmp, cm, sizeof(cm),
		    1)) < 0))
			return rc;
		if (b->layer == 0)
			saw(b, wl);
		unit = xmlGetProp(w, (const xmlChar *)"unit");
		type = xmlGetProp(w, (const xmlChar *)"type");
		rc = 0;
		if ((unit != NULL && strlen((const char *)unit) >= TEXT_MAX) ||
		    (type != NULL && strlen((const char *)type) >= TEXT_MAX))
			rc = fail(b, w, TR_ETOOBIG, "an attribute of "
			    "'Wavelength' is longer than %d bytes",
			    TEXT_MAX - 1);
		for (k = c->children, n_blk = 0; k != NULL && rc == 0;
		    k = k->next)
			if (is_el(k, "WavelengthDataBlock")) {
				n_blk++;
				rc = read_block(b, c, k, wl,
				    (const char *)unit, (const char *)type,
				    lnp ? ln : NULL, cmp ? cm : NULL);
			}
		xmlFree(unit);
		xmlFree(type);
		if (rc < 0)
			return rc;
		if (n_blk == 0)
			return fail(b, c, TR_EPARSE, "'WavelengthData' has no "
			    "'WavelengthDataBlock'");
	}
	return 0;
}

/* Keep a header element: its path, unit and text. */
static int
keep_field(struct bx *b, xmlNodePtr e, const char *path)
{
	struct tr_bsdf_field *f;
	char t[TR_MAX_TEXT];
	xmlChar *unit;
	int rc;

	if (b->doc.n_fields == TR_MAX_BSDF_FIELDS)
		return fail(b, e, TR_ETOOBIG, "more than %d header elements",
		    TR_MAX_BSDF_FIELDS);
	if ((rc = text_of(b, e, t, sizeof(t), 1)) < 0)
		return rc;
	f = &b->doc.fields[b->doc.n_fields++];
	unit = xmlGetProp(e, (const xmlChar *)"unit");
	rc = keep(b, &f->name, path);
	if (rc == 0)
		rc = keep(b, &f->unit, (const char *)unit);
	xmlFree(unit);
	if (rc == 0 && (f->value = tr_strdup(t)) == NULL)
		rc = tr_err_set(b->err, TR_ENOMEM, "out of memory");
	return rc;
}

/* An attribute of element e kept as field "path/name". */
static int
keep_attr(struct bx *b, xmlNodePtr e, const char *path, const char *name,
    const char *value)
{
	struct tr_bsdf_field *f;
	char full[96], v[TEXT_MAX];
	int rc;

	if (b->doc.n_fields == TR_MAX_BSDF_FIELDS)
		return fail(b, e, TR_ETOOBIG, "more than %d header elements",
		    TR_MAX_BSDF_FIELDS);
	snprintf(full, sizeof(full), "%s/%s", path, name);
	printable(v, sizeof(v), value, strlen(value));
	f = &b->doc.fields[b->doc.n_fields++];
	if ((rc = keep(b, &f->name, full)) == 0 &&
	    (f->value = tr_strdup(v)) == NULL)
		rc = tr_err_set(b->err, TR_ENOMEM, "out of memory");
	return rc;
}

/* Material's elements (and those of elements inside it, such as
 * OpticalProperties), as "Material/Name", "Material/OpticalProperties/
 * Transmittance". */
static int
keep_fields(struct bx *b, xmlNodePtr e, const char *path, int depth)
{
	char sub[256];
	xmlNodePtr c;
	int rc, leaf;

	for (c = e->children; c != NULL; c = c->next) {
		xmlNodePtr k;

		if (c->type != XML_ELEMENT_NODE)
			continue;
		snprintf(sub, sizeof(sub), "%s/%s", path, ename(c));
		for (k = c->children, leaf = 1; k != NULL; k = k->next)
			if (k->type == XML_ELEMENT_NODE)
				leaf = 0;
		if (leaf)
			rc = keep_field(b, c, sub);
		else if (depth < 2)
			rc = keep_fields(b, c, sub, depth + 1);
		else
			rc = 0;
		if (rc < 0)
			return rc;
	}
	return 0;
}

/* The root-level Thermal element (WINDOW's TARCOG block, which Radiance
 * ignores), kept element by element as fields in document order so that
 * the export gives it back as it came in: a leaf element as field
 * "Thermal/A/B" with its text and unit attribute, the k-th (k > 1) of
 * siblings of one name as "A#k" (so that IGULayers#2's elements are
 * told from the first's); an element with elements inside is a path
 * segment (its own text, and attributes but unit, are not kept: the
 * schema's Thermal has none).  Nesting is capped at THERMAL_MAX_DEPTH. */
#define THERMAL_MAX_DEPTH	8

static int
keep_thermal(struct bx *b, xmlNodePtr e, const char *path, int depth)
{
	char sub[256];
	xmlNodePtr c, p;
	int rc, leaf, k;
	size_t n;

	if (depth >= THERMAL_MAX_DEPTH)
		return fail(b, e, TR_ETOOBIG, "'%s' is nested more than %d "
		    "elements deep in 'Thermal'", ename(e), THERMAL_MAX_DEPTH);
	for (c = e->children; c != NULL; c = c->next) {
		xmlNodePtr q;

		if (c->type != XML_ELEMENT_NODE)
			continue;
		for (k = 1, p = e->children; p != c; p = p->next)
			if (is_el(p, ename(c)))
				k++;
		n = (size_t)(k > 1 ? snprintf(sub, sizeof(sub), "%s/%s#%d",
		    path, ename(c), k) : snprintf(sub, sizeof(sub), "%s/%s",
		    path, ename(c)));
		if (n >= sizeof(sub))
			return fail(b, c, TR_ETOOBIG, "'Thermal' element path "
			    "'%.60s...' is longer than %zu bytes", sub,
			    sizeof(sub) - 1);
		for (q = c->children, leaf = 1; q != NULL; q = q->next)
			if (q->type == XML_ELEMENT_NODE)
				leaf = 0;
		rc = leaf ? keep_field(b, c, sub) : keep_thermal(b, c, sub,
		    depth + 1);
		if (rc < 0)
			return rc;
	}
	return 0;
}

/* The document's comments (outside ScatteringData), joined by lines. */
static int
keep_comments(struct bx *b, xmlNodePtr first, int depth)
{
	struct tr_buf *cb = &b->comments;
	xmlNodePtr c;
	int rc;

	for (c = first; c != NULL; c = c->next) {
		if (c->type == XML_COMMENT_NODE && c->content != NULL) {
			const char *t = (const char *)c->content;
			size_t i;

			if (cb->len > 0 && (rc = tr_buf_puts(cb, "\n",
			    b->err)) < 0)
				return rc;
			for (i = 0; t[i] != '\0' && cb->len < TR_MAX_TEXT;
			    i++) {
				char ch = (unsigned char)t[i] < 0x20 ? ' ' :
				    t[i];

				if ((rc = tr_buf_add(cb, &ch, 1, b->err)) < 0)
					return rc;
			}
		} else if (c->type == XML_ELEMENT_NODE && depth < 4 &&
		    !is_el(c, "ScatteringData") &&
		    (rc = keep_comments(b, c->children, depth + 1)) < 0) {
			return rc;
		}
	}
	return 0;
}

/* One Layer: its Material (the first Layer's as "Material/...", the
 * k-th's as "Layerk/Material/..."), Geometry, DataDefinition and
 * WavelengthData. */
static int
read_layer(struct bx *b, xmlNodePtr layer)
{
	char path[32];
	xmlNodePtr c, mat;
	int rc = 0, k = 0;

	/* A system's Layer may hold a Material per layer of the system
	 * (BSDF-v1.7.7.xsd: Material maxOccurs unbounded, with a
	 * LayerNumber attribute): the first is "Material/...", the k-th
	 * "Materialk/...", its LayerNumber "Materialk/@LayerNumber". */
	for (mat = layer->children; mat != NULL && rc == 0; mat = mat->next) {
		xmlChar *ln;

		if (!is_el(mat, "Material"))
			continue;
		if (k == MAX_LAYERS)
			return fail(b, mat, TR_ETOOBIG, "more than %d "
			    "'Material's in a 'Layer'", MAX_LAYERS);
		if (b->layer == 0 && k == 0 &&
		    (rc = only_child(b, mat, "Name", 0, &c)) == 0 && c != NULL)
			rc = text_of(b, c, b->material, sizeof(b->material), 1);
		tr_bsdf_material_path(path, sizeof(path), b->layer, k);
		if (rc == 0 && (ln = xmlGetProp(mat,
		    (const xmlChar *)"LayerNumber")) != NULL) {
			rc = keep_attr(b, mat, path, "@LayerNumber",
			    (const char *)ln);
			xmlFree(ln);
		}
		if (rc == 0)
			rc = keep_fields(b, mat, path, 0);
		k++;
	}
	if (rc == 0 && (rc = only_child(b, layer, "Geometry", 0, &c)) == 0 &&
	    c != NULL) {
		xmlChar *fm = xmlGetProp(c, (const xmlChar *)"format");

		b->geometry = 1;
		if (fm != NULL)
			snprintf(b->geometry_format,
			    sizeof(b->geometry_format), "%.30s",
			    (const char *)fm);
		xmlFree(fm);
	}
	if (rc < 0 || (rc = check_definition(b, layer)) < 0)
		return rc;
	return read_wavelengths(b, layer);
}

static int
walk(struct bx *b)
{
	xmlNodePtr root = xmlDocGetRootElement(b->doc_x), opt, layer, c;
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
	if ((b->doc.fields = calloc(TR_MAX_BSDF_FIELDS,
	    sizeof(*b->doc.fields))) == NULL ||
	    (b->doc.blocks = calloc(TR_MAX_BSDF_BLOCKS,
	    sizeof(*b->doc.blocks))) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	for (c = root->children; c != NULL; c = c->next)
		if ((is_el(c, "WindowElementType") || is_el(c, "FileType") ||
		    is_el(c, "Checksum")) &&
		    (rc = keep_field(b, c, ename(c))) < 0)
			return rc;
	if ((rc = only_child(b, root, "Optical", 1, &opt)) < 0)
		return rc;
	for (layer = opt->children; layer != NULL; layer = layer->next) {
		if (!is_el(layer, "Layer"))
			continue;
		if (b->layer == MAX_LAYERS)
			return fail(b, layer, TR_ETOOBIG, "more than %d 'Layer's "
			    "in 'Optical'", MAX_LAYERS);
		if ((rc = read_layer(b, layer)) < 0)
			return rc;
		b->layer++;
	}
	if (b->layer == 0)
		return fail(b, opt, TR_EPARSE, "'Optical' has no 'Layer'");
	if ((rc = only_child(b, root, "Thermal", 0, &c)) < 0 ||
	    (c != NULL && (rc = keep_thermal(b, c, "Thermal", 0)) < 0))
		return rc;
	if ((rc = keep_comments(b, b->doc_x->children, 0)) < 0 ||
	    (rc = choose_band(b)) < 0)
		return rc;
	return read_all_values(b);
}

/* --- ScatteringData ----------------------------------------------------- */

#define TREE_MAX_VALUES	(1UL << 22)	/* leaves of one tensor tree */
#define TREE_MAX_DEPTH	TR_TREE_MAX_DEPTH

struct scan {
	long	line, col;		/* of the next byte; col 0: unknown */
	size_t	k;			/* values read */
	size_t	max;			/* values allowed */
	size_t	cap;			/* of *m */
	double	**m;
	int	comma_ok;		/* a value came since the last comma */
	int	tree;			/* braces are tokens */
	int	depth;
	struct tr_buf *shape;		/* tree: '{', '}', '#' */
	char	what[96];		/* "145 x 145 for LBNL/Klems Full" */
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

static int
put_value(struct bx *b, struct scan *s, double v)
{
	if (s->k == s->cap) {
		size_t nc = s->cap ? s->cap * 2 : 1024;
		double *nm;

		if (nc > s->max)
			nc = s->max;
		if ((nm = realloc(*s->m, nc * sizeof(*nm))) == NULL)
			return tr_err_set(b->err, TR_ENOMEM, "out of memory");
		*s->m = nm;
		s->cap = nc;
	}
	(*s->m)[s->k++] = v;
	return 0;
}

/* The numbers of one text node: separated by white space, each perhaps
 * followed by one comma; in a tensor tree also braces. */
static int
scan_text(struct bx *b, struct scan *s, const char *p)
{
	const char *why;
	size_t n;
	double v;
	int rc;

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
		if (s->tree && (*p == '{' || *p == '}')) {
			if (*p == '{' && ++s->depth > TREE_MAX_DEPTH)
				return tr_err_at(b->err, TR_ETOOBIG, b->name,
				    s->line, s->col, "tensor tree nested "
				    "deeper than %d", TREE_MAX_DEPTH);
			if (*p == '}' && --s->depth < 0)
				return tr_err_at(b->err, TR_EPARSE, b->name,
				    s->line, s->col, "'}' without its '{' in "
				    "the tensor tree");
			if ((rc = tr_buf_add(s->shape, p, 1, b->err)) < 0)
				return rc;
			s->comma_ok = *p == '}';	/* "}," is allowed */
			advance(s, p++, 1);
			continue;
		}
		n = strcspn(p, s->tree ? " \t\r\n,{}" : " \t\r\n,");
		if (s->k == s->max)
			return tr_err_at(b->err, TR_EPARSE, b->name, s->line,
			    s->col, "'ScatteringData' has more than %zu values "
			    "(%s)", s->max, s->what);
		if (s->tree && s->depth == 0)
			return tr_err_at(b->err, TR_EPARSE, b->name, s->line,
			    s->col, "a tensor tree's value outside its braces");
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
		if ((rc = put_value(b, s, v)) < 0 || (s->tree &&
		    (rc = tr_buf_add(s->shape, "#", 1, b->err)) < 0))
			return rc;
		s->comma_ok = 1;
		advance(s, p, n);
		p += n;
	}
	return 0;
}

/* Scan the text of sd into *m (s set up by the caller). */
static int
scan_data(struct bx *b, xmlNodePtr sd, struct scan *s)
{
	const struct pos *ps = sd->_private;
	xmlNodePtr c;
	int rc;

	s->line = ps != NULL ? ps->line : line_of(sd);
	s->col = ps != NULL ? ps->col : 0;
	for (c = sd->children; c != NULL; c = c->next) {
		const char *t = (const char *)c->content;

		if (c->type == XML_TEXT_NODE) {
			if (t != NULL && (rc = scan_text(b, s, t)) < 0)
				return rc;
		} else if (c->type == XML_COMMENT_NODE) {
			if (s->col > 0)
				s->col += 4;		/* <!-- */
			advance(s, t ? t : "", t ? strlen(t) : 0);
			if (s->col > 0)
				s->col += 3;		/* --> */
		} else {
			return fail(b, c, TR_EPARSE, "'ScatteringData' may hold "
			    "only numbers, not %s%s%s", c->type ==
			    XML_ELEMENT_NODE ? "an element '" : "markup",
			    c->type == XML_ELEMENT_NODE ? ename(c) : "",
			    c->type == XML_ELEMENT_NODE ? "'" : "");
		}
	}
	return 0;
}

/* A Klems block: n_rows x n_cols values, kept as value[o * n_cols + i]
 * (a Rows file is transposed).  An absorptance block (absorbed) may hold
 * one row or a full matrix. */
static int
read_values(struct bx *b, xmlNodePtr sd, const struct tr_klems_basis *col,
    const struct tr_klems_basis *row, int absorbed, struct tr_bsdf_block *db)
{
	size_t nc = (size_t)col->npatches, nr = (size_t)row->npatches, nn,
	    i, o;
	struct scan s;
	double *t;
	int rc;

	memset(&s, 0, sizeof(s));
	nn = nr * nc;
	s.max = nn;
	s.m = &db->value;
	snprintf(s.what, sizeof(s.what), "%zu x %zu for %s", nr, nc,
	    col->name);
	if ((rc = scan_data(b, sd, &s)) < 0)
		return rc;
	if (absorbed && s.k > 0 && s.k < nn) {
		/* An absorptance: one value per incidence, or as the file
		 * had it. */
		nr = s.k % nc == 0 ? s.k / nc : 1;
		nc = s.k % nc == 0 ? nc : s.k;
	} else if (s.k < nn)
		return tr_err_at(b->err, TR_EPARSE, b->name, s.line, s.col,
		    "'ScatteringData' ends after %zu values, expected %zu "
		    "(%d x %d for %s)", s.k, nn, row->npatches, col->npatches,
		    col->name);
	db->n = s.k;
	db->n_rows = nr;
	db->n_cols = nc;
	if (b->rows && nr > 1) {
		/* Rows: the file's row k is incident patch k. */
		if ((t = malloc(nn * sizeof(*t))) == NULL)
			return tr_err_set(b->err, TR_ENOMEM, "out of memory");
		for (i = 0; i < nc; i++)
			for (o = 0; o < nr; o++)
				t[o * nc + i] = db->value[i * nr + o];
		free(db->value);
		db->value = t;
	}
	return 0;
}

/* A tensor tree: its leaves in file order and its shape (docs/formats.md;
 * bsdf-xml.md section 7).  Each node is '{' followed either by a leaf
 * grid of (2^L)^D values (D = 3 or 4) or by 2^D nodes, then '}'. */
static int
check_node(const char *shape, size_t *at, size_t len, int nk, int depth)
{
	size_t nv = 0, nn = 0;

	if (*at >= len || shape[*at] != '{')
		return -1;
	(*at)++;
	while (*at < len && shape[*at] != '}') {
		if (shape[*at] == '#') {
			nv++;
			(*at)++;
		} else if (depth < TREE_MAX_DEPTH &&
		    check_node(shape, at, len, nk, depth + 1) == 0) {
			nn++;
		} else {
			return -1;
		}
		if (nv > 0 && nn > 0)
			return -1;
	}
	if (*at >= len)
		return -1;
	(*at)++;
	if (nn > 0)
		return nn == (size_t)nk ? 0 : -1;
	if (nv == 0)
		return -1;	/* "{}": no values, no children (and 0 % nk
				 * is 0: the loop below would not end) */
	while (nv % (size_t)nk == 0)
		nv /= (size_t)nk;
	return nv == 1 ? 0 : -1;
}

static int
read_tree(struct bx *b, xmlNodePtr sd, struct tr_bsdf_block *db)
{
	struct tr_buf shape;
	struct scan s;
	size_t at = 0;
	int nk = b->tree == 3 ? 8 : 16, rc;

	memset(&s, 0, sizeof(s));
	tr_buf_init(&shape, 3 * TREE_MAX_VALUES);
	s.max = TREE_MAX_VALUES;
	s.m = &db->value;
	s.tree = 1;
	s.shape = &shape;
	snprintf(s.what, sizeof(s.what), "the cap for one tensor tree");
	if ((rc = scan_data(b, sd, &s)) < 0)
		goto done;
	if (s.depth != 0 || shape.len == 0 ||
	    check_node((const char *)shape.data, &at, shape.len, nk, 0) < 0 ||
	    at != shape.len) {
		rc = fail(b, sd, TR_EPARSE, "'ScatteringData' is not a "
		    "TensorTree%d: each node is '{' with 1, %d, %d ... values, "
		    "or %d nodes, then '}'", b->tree, nk, nk * nk, nk);
		goto done;
	}
	db->n = s.k;
	if ((db->tree_shape = malloc(shape.len + 1)) == NULL) {
		rc = tr_err_set(b->err, TR_ENOMEM, "out of memory");
		goto done;
	}
	memcpy(db->tree_shape, shape.data, shape.len);
	db->tree_shape[shape.len] = '\0';
	rc = 0;
done:
	tr_buf_release(&shape);
	return rc;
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
	    "front = exterior = registry front)%s%s%s%s%s", dirs[d].name,
	    f->wavelength, kb->name, b->material[0] ? ", material '" : "",
	    b->material, b->material[0] ? "'" : "", b->fallback ? ", the "
	    "file has no Visible matrix" : "", b->layer > 1 ? ", the first "
	    "of its Layers" : "");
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
	size_t n = 0, i;
	int d, rc = 0;

	if ((out = calloc(N_DIR, sizeof(*out))) == NULL)
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	for (d = 0; d < N_DIR && rc == 0; d++) {
		const struct tr_bsdf_block *db;

		if (b->found[d].block == NULL)
			continue;
		db = &b->doc.blocks[b->found[d].doc_ix];
		rc = build_set(b, d, db->value, &out[n++]);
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

/* Tensor trees: the gonio sets of the wanted band, each tree's means
 * over the patches of Klems Full (num/bsdftree.c); the tree itself
 * stays in the document. */
static int
build_tree_sets(struct bx *b, struct tr_gonio_set **sets, size_t *n_sets)
{
	const struct tr_klems_basis *kb = tr_klems_full();
	size_t np = (size_t)kb->npatches;
	struct tr_gonio_set *out;
	size_t n = 0, i;
	double *m;
	int d, rc = 0;

	if ((out = calloc(N_DIR, sizeof(*out))) == NULL ||
	    (m = malloc(np * np * sizeof(*m))) == NULL) {
		free(out);
		return tr_err_set(b->err, TR_ENOMEM, "out of memory");
	}
	for (d = 0; d < N_DIR && rc == 0; d++) {
		const struct tr_bsdf_block *db;

		if (b->found[d].block == NULL)
			continue;
		db = &b->doc.blocks[b->found[d].doc_ix];
		b->found[d].basis = kb;
		if ((rc = tr_tree_klems(db, kb, m, b->err)) == 0)
			rc = build_set(b, d, m, &out[n++]);
	}
	free(m);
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

/* What the document keeps beside its blocks: the comments and a note of
 * a Geometry element. */
static int
finish_doc(struct bx *b)
{
	int rc;

	if (b->geometry && b->geometry_format[0] != '\0' &&
	    (rc = tr_buf_printf(&b->comments, b->err, "%sthe file has a "
	    "'Geometry' element (format %s), kept in the raw file only",
	    b->comments.len ? "\n" : "", b->geometry_format)) < 0)
		return rc;
	if (b->comments.len > 0) {
		if ((b->doc.comments = malloc(b->comments.len + 1)) == NULL)
			return tr_err_set(b->err, TR_ENOMEM, "out of memory");
		memcpy(b->doc.comments, b->comments.data, b->comments.len);
		b->doc.comments[b->comments.len] = '\0';
	}
	return 0;
}

int
tr_ingest_bsdf_xml_doc(const char *name, const unsigned char *data,
    size_t len, const char *wavelength, struct tr_gonio_set **sets,
    size_t *n_sets, struct tr_bsdf_doc *doc, struct tr_err *err)
{
	struct bx *b;
	int rc;

	*sets = NULL;
	*n_sets = 0;
	if (doc != NULL)
		memset(doc, 0, sizeof(*doc));
	if ((b = calloc(1, sizeof(*b))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	b->name = name != NULL ? name : "";
	b->wavelength = wavelength;
	b->err = err;
	tr_buf_init(&b->comments, 2 * TR_MAX_TEXT);
	/* The size cap, empty input and NUL bytes, as for every reader;
	 * except that a file with a UTF-16 byte order mark (which XML
	 * allows, and Windows programs write) is all NULs and letters: it
	 * gets the cap, and libxml2 decodes it (a U+0000 in it is an XML
	 * error, with its line). */
	if (len >= 2 && ((data[0] == 0xff && data[1] == 0xfe) ||
	    (data[0] == 0xfe && data[1] == 0xff)))
		rc = len > TR_MAX_FILE_BYTES ? tr_err_at(err, TR_ETOOBIG,
		    b->name, 0, 0, "file is %zu bytes, above the cap of %lu "
		    "bytes", len, TR_MAX_FILE_BYTES) : 0;
	else
		rc = tr_ingest__lex_init(&b->lx, b->name, data, len, err);
	if (rc == 0 &&
	    (rc = parse_xml(b, data, len)) == 0 &&
	    (rc = walk(b)) == 0 && (rc = finish_doc(b)) == 0)
		rc = b->tree != 0 ? build_tree_sets(b, sets, n_sets) :
		    build_sets(b, sets, n_sets);
	xmlFreeDoc(b->doc_x);
	tr_buf_release(&b->comments);
	if (rc == 0 && doc != NULL) {
		*doc = b->doc;
		memset(&b->doc, 0, sizeof(b->doc));
	}
	tr_bsdf_doc_release(&b->doc);
	free(b);
	return rc;
}

int
tr_ingest_bsdf_xml(const char *name, const unsigned char *data, size_t len,
    const char *wavelength, struct tr_gonio_set **sets, size_t *n_sets,
    struct tr_err *err)
{
	return tr_ingest_bsdf_xml_doc(name, data, len, wavelength, sets,
	    n_sets, NULL, err);
}
