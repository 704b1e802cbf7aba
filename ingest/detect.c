/* detect.c - what kind of data file this is, for a manifest to be written
 * (transreg manifest init) or for a data file given where a manifest was
 * expected.  Each guess comes from the file's own content, checked by the
 * real reader where one can decide it (PAB-Opto: transmission or
 * reflection); nothing here is stored. */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "ingest/ingest.h"

/* The first line of data (not blank, not a '#' comment) of a text file,
 * trimmed, into buf; 0 when there is none. */
static int
first_line(const unsigned char *data, size_t len, char *buf, size_t n)
{
	size_t i = 0, s, e;

	while (i < len) {
		for (s = i; s < len && (data[s] == ' ' || data[s] == '\t'); s++)
			;
		for (e = s; e < len && data[e] != '\n'; e++)
			;
		i = e + 1;
		if (s == e || data[s] == '#' || data[s] == '\r')
			continue;
		while (e > s && (data[e - 1] == '\r' || data[e - 1] == ' ' ||
		    data[e - 1] == '\t'))
			e--;
		if (e - s >= n)
			e = s + n - 1;
		memcpy(buf, data + s, e - s);
		buf[e - s] = '\0';
		return 1;
	}
	return 0;
}

/* Whether the comma-separated line holds exactly the given names, in any
 * case, with spaces around them. */
static int
is_header(const char *line, const char *const *names, size_t n)
{
	const char *p = line;
	size_t i, k;

	for (i = 0; i < n; i++) {
		while (*p == ' ' || *p == '\t')
			p++;
		k = strlen(names[i]);
		if (strncasecmp(p, names[i], k) != 0)
			return 0;
		p += k;
		while (*p == ' ' || *p == '\t')
			p++;
		if (i + 1 < n && *p++ != ',')
			return 0;
	}
	return *p == '\0';
}

static int
contains(const unsigned char *data, size_t len, const char *s)
{
	size_t i, n = strlen(s);

	for (i = 0; i + n <= len; i++)
		if (memcmp(data + i, s, n) == 0)
			return 1;
	return 0;
}

static int
is_pab(const unsigned char *data, size_t len)
{
	static const char *const keys[] = { "#intheta", "#incident_angle",
	    "#format:" };
	size_t i = 0, k;

	while (i < len && data[i] == '#') {
		for (k = 0; k < sizeof(keys) / sizeof(keys[0]); k++)
			if (len - i > strlen(keys[k]) && memcmp(data + i,
			    keys[k], strlen(keys[k])) == 0)
				return 1;
		while (i < len && data[i] != '\n')
			i++;
		i++;
	}
	return 0;
}

static int
guess(struct tr_ingest_guess *g, const char *kind, const char *format,
    const char *what, int ambiguous)
{
	g->kind = kind;
	g->format = format;
	g->what = what;
	g->ambiguous = ambiguous;
	return 0;
}

int
tr_ingest_detect(const char *name, const unsigned char *data, size_t len,
    struct tr_ingest_guess *g)
{
	static const char *const sphere3[] = { "theta_deg", "value",
	    "uncertainty" };
	static const char *const grid[] = { "theta_in_deg", "phi_in_deg",
	    "theta_lo_deg", "theta_hi_deg", "phi_lo_deg", "phi_hi_deg", "bsdf" };
	size_t head = len < 4096 ? len : 4096;
	char line[512];

	memset(g, 0, sizeof(*g));
	g->format = NULL;
	if (contains(data, head, "<WindowElement"))
		return guess(g, "bsdf", "bsdf-xml", "an LBNL/WINDOW BSDF XML "
		    "file", 0);
	if (is_pab(data, len)) {
		struct tr_incidence inc;
		struct tr_pab_info info;
		struct tr_err err = TR_ERR_INIT;
		int rc;

		memset(&inc, 0, sizeof(inc));
		rc = tr_ingest_pabopto(name, data, len, TR_KIND_BTDF,
		    TR_SIDE_FRONT, &inc, &info, &err);
		tr_incidence_release(&inc);
		if (rc == 0)
			return guess(g, "btdf", "pab-opto", "a PAB-Opto "
			    "goniophotometer file (transmission)", 0);
		memset(&inc, 0, sizeof(inc));
		rc = tr_ingest_pabopto(name, data, len, TR_KIND_BRDF,
		    TR_SIDE_FRONT, &inc, &info, &err);
		tr_incidence_release(&inc);
		if (rc == 0)
			return guess(g, "brdf", "pab-opto", "a PAB-Opto "
			    "goniophotometer file (reflection)", 0);
	}
	if (first_line(data, len, line, sizeof(line))) {
		if (is_header(line, sphere3, 3) || is_header(line, sphere3, 2))
			return guess(g, "sphere-transmittance", "csv", "a "
			    "sphere-curve CSV file (transmittance or reflectance: "
			    "the file does not say)", 1);
		if (is_header(line, grid, 7))
			return guess(g, "btdf", "sector-grid", "a sector-grid CSV "
			    "file (BTDF or BRDF: the file does not say)", 1);
	}
	return -1;
}
