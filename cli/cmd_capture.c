/* cmd_capture.c - transreg capture sphere: record a directional-
 * hemispherical transmittance curve with an integrating sphere and a USB
 * HID ambient light sensor (HID Sensor Usage Tables), or from a replay of
 * one.  A reference reading with the sample port open, then a sample
 * reading at each angle as the operator confirms it on standard input;
 * T = E_sample / E_reference.  Writes the sphere-curve CSV and a
 * provenance stub for the manifest (docs/formats.md, "Capture from a HID
 * illuminance sensor"). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "cli/cli.h"
#include "cli/hidsrc.h"
#include "common/buf.h"
#include "common/model.h"
#include "common/num.h"
#include "common/textw.h"
#include "ingest/hid.h"

#define DEFAULT_REPORTS		20
#define MAX_REPORTS		10000
#define DEFAULT_TIMEOUT_S	10
#define READ_TIMEOUT_MS		500

struct capture {
	struct hidsrc		*src;
	const char		*replay;	/* or NULL for a device */
	struct tr_hid_field	 field;
	long			 n_reports;
	long			 timeout_s;
	double			*values;
	size_t			 n;		/* angles */
	double			 theta[TR_MAX_SPHERE_POINTS];
	double			 t[TR_MAX_SPHERE_POINTS];
	double			 u[TR_MAX_SPHERE_POINTS];
	struct tr_hid_reading	 ref;
	char			 when[32];	/* UTC, ISO 8601 */
	char			 day[16];	/* UTC, YYYY-MM-DD */
};

/* "A:B:S" (A, A+S, ... up to B) or "A[,B...]", each 0..90 and strictly
 * increasing.  Returns 0, or -1 with *why set. */
static int
parse_angles(const char *spec, double *out, size_t *n, const char **why)
{
	char tok[3][64];
	const char *p = spec, *q;
	double v[3];
	size_t k = 0, i, count;

	*n = 0;
	if (strchr(spec, ':') != NULL) {
		for (k = 0; k < 3; k++) {
			q = k < 2 ? strchr(p, ':') : p + strlen(p);
			if (q == NULL || (size_t)(q - p) >= sizeof(tok[k])) {
				*why = "expected START:STOP:STEP";
				return -1;
			}
			memcpy(tok[k], p, (size_t)(q - p));
			tok[k][q - p] = '\0';
			p = q + 1;
		}
		if (strchr(tok[2], ':') != NULL) {
			*why = "expected START:STOP:STEP";
			return -1;
		}
		if (tr_parse_double(tok[0], 0, 90, &v[0], why) < 0 ||
		    tr_parse_double(tok[1], v[0], 90, &v[1], why) < 0 ||
		    tr_parse_double(tok[2], 1e-6, 90, &v[2], why) < 0)
			return -1;
		count = (size_t)floor((v[1] - v[0]) / v[2] + 1e-9) + 1;
		if (count > TR_MAX_SPHERE_POINTS) {
			*why = "more than 1000 angles";
			return -1;
		}
		for (i = 0; i < count; i++)
			out[i] = round((v[0] + (double)i * v[2]) * 1e9) / 1e9;
		*n = count;
		return 0;
	}
	for (;;) {
		q = strchr(p, ',');
		if (q == NULL)
			q = p + strlen(p);
		if ((size_t)(q - p) >= sizeof(tok[0])) {
			*why = "angle too long";
			return -1;
		}
		if (*n == TR_MAX_SPHERE_POINTS) {
			*why = "more than 1000 angles";
			return -1;
		}
		memcpy(tok[0], p, (size_t)(q - p));
		tok[0][q - p] = '\0';
		if (tr_parse_double(tok[0], 0, 90, &out[*n], why) < 0)
			return -1;
		if (*n > 0 && out[*n] <= out[*n - 1]) {
			*why = "angles must increase";
			return -1;
		}
		(*n)++;
		if (*q == '\0')
			return 0;
		p = q + 1;
	}
}

/* Ask the operator (prompt) before the reading called what; 0 to go on,
 * 1 to stop, or a negative TR_E* code. */
static int
confirm(const char *prompt, const char *what, struct tr_err *err)
{
	char line[256];
	size_t n;
	int c;

	fprintf(stderr, "%s; press Enter when ready (q to stop): ", prompt);
	fflush(stderr);
	if (fgets(line, sizeof(line), stdin) == NULL) {
		if (!isatty(STDIN_FILENO))
			fputc('\n', stderr);
		if (ferror(stdin))
			return tr_err_sys(err, TR_EIO, "stdin", "cannot read "
			    "the confirmation");
		return tr_err_set(err, TR_EIO, "no confirmation for %s "
		    "(end of standard input); nothing written", what);
	}
	n = strlen(line);
	if (n > 0 && line[n - 1] != '\n')
		while ((c = getchar()) != EOF && c != '\n')
			;
	if (!isatty(STDIN_FILENO))
		fputc('\n', stderr);
	while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r' ||
	    line[n - 1] == ' ' || line[n - 1] == '\t'))
		line[--n] = '\0';
	return strcmp(line, "q") == 0 ? 1 : 0;
}

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

/* Append "; N of M usable reports ..." to err's message. */
static void
add_counts(struct tr_err *err, size_t got, long want, size_t bad,
    size_t other)
{
	size_t n = strlen(err->msg);

	snprintf(err->msg + n, sizeof(err->msg) - n, " (%zu of %ld usable "
	    "reports, %zu outside the logical range, %zu of other reports)",
	    got, want, bad, other);
}

/* One reading: the mean and standard deviation of n_reports decoded
 * reports.  Reports of other report ids are skipped, and so are values
 * outside the logical range (a HID device's "no reading"). */
static int
take_reading(struct capture *c, int reference, double theta_deg,
    const char *what, struct tr_hid_reading *out, struct tr_err *err)
{
	unsigned char buf[TR_HID_MAX_REPORT + 1];
	struct tr_err derr = TR_ERR_INIT;
	size_t got = 0, bad = 0, other = 0;
	double last, v;
	int rc;

	if ((rc = hidsrc_begin(c->src, reference, theta_deg, err)) < 0)
		return rc;
	last = now_s();
	while (got < (size_t)c->n_reports) {
		rc = hidsrc_read(c->src, c->field.report_id, buf, sizeof(buf),
		    READ_TIMEOUT_MS, err);
		if (rc < 0) {
			add_counts(err, got, c->n_reports, bad, other);
			return rc;
		}
		if (rc > 0) {
			rc = tr_hid_decode(&c->field, buf, (size_t)rc, &v,
			    &derr);
			if (rc == 0) {
				c->values[got++] = v;
				last = now_s();
				continue;
			}
			if (rc == 1)
				other++;
			else if (rc == TR_ERANGE)
				bad++;
			else
				return tr_err_set(err, rc, "%s: %s", what,
				    derr.msg);
		}
		if (now_s() - last > (double)c->timeout_s) {
			tr_err_set(err, TR_EIO, "%s: no usable report from the "
			    "sensor for %ld s", what, c->timeout_s);
			add_counts(err, got, c->n_reports, bad, other);
			return TR_EIO;
		}
	}
	if (bad > 0)
		fprintf(stderr, "transreg: %s: skipped %zu report%s outside "
		    "the logical range\n", what, bad, bad == 1 ? "" : "s");
	return tr_hid_reading_stats(c->values, got, out, err);
}

static void
device_name(const struct hidsrc_info *in, char *buf, size_t len)
{
	char raw[512];
	size_t n;

	/* The device's strings are foreign text: one line, sanitized. */
	snprintf(raw, sizeof(raw), "%s%s%s", in->manufacturer,
	    in->manufacturer[0] && in->product[0] ? " " : "", in->product);
	n = strlen(raw);
	snprintf(raw + n, sizeof(raw) - n, "%s(USB %04x:%04x%s%s)",
	    n ? " " : "", in->vid, in->pid, in->serial[0] ? ", serial " : "",
	    in->serial);
	tr_text_line_str(buf, len, raw);
}

static int
write_csv(const struct capture *c, const char *path, struct tr_err *err)
{
	const struct hidsrc_info *in = hidsrc_info(c->src);
	const struct tr_hid_field *f = &c->field;
	struct tr_buf b, com;
	char dev[512];
	int rc;

	tr_buf_init(&b, 1UL << 20);
	tr_buf_init(&com, 1UL << 16);
	device_name(in, dev, sizeof(dev));
	if ((rc = tr_buf_printf(&com, err, "Directional-hemispherical "
	    "transmittance, integrating sphere, by transreg capture "
	    "sphere\ndevice: %s\n", dev)) < 0)
		goto done;
	if (c->replay != NULL && (rc = tr_buf_printf(&com, err, "source: "
	    "replay of %s\n", c->replay)) < 0)
		goto done;
	if ((rc = tr_buf_printf(&com, err, "date: %s\nreports per reading: "
	    "%ld; value = E_sample / E_reference, each E the mean of its "
	    "reports\nuncertainty: the standard deviation of the value, "
	    "sqrt((sd_s / E_r)^2 + (E_s sd_r / E_r^2)^2)\nreference: %.6g lx "
	    "(sd %.3g lx), sample port open\nilluminance field: report id "
	    "%u, bits %u..%u, logical %lld..%lld, unit exponent %d",
	    c->when, c->n_reports, c->ref.mean, c->ref.sd, f->report_id,
	    f->bit_offset, f->bit_offset + f->bit_size - 1,
	    (long long)f->logical_min, (long long)f->logical_max,
	    f->unit_exponent)) < 0)
		goto done;
	if ((rc = tr_hid_sphere_csv(&b, (const char *)com.data, c->n,
	    c->theta, c->t, c->u, err)) < 0)
		goto done;
	rc = tr_file_write_atomic(path, b.data, b.len, err);
done:
	tr_buf_release(&com);
	tr_buf_release(&b);
	return rc;
}

/* The largest u(T) / T over the curve, rounded up to 0.001: what the
 * repeatability alone gives, without calibration or sphere errors. */
static double
relative_uncertainty(const struct capture *c)
{
	double r = 0;
	size_t i;

	for (i = 0; i < c->n; i++)
		if (c->t[i] > 0 && c->u[i] / c->t[i] > r)
			r = c->u[i] / c->t[i];
	r = ceil(r * 1000 - 1e-9) / 1000;
	return r > 1 ? 1 : r;
}

static int
write_stub(const struct capture *c, const char *path, struct tr_err *err)
{
	const struct hidsrc_info *in = hidsrc_info(c->src);
	char dev[512], buf[1024];
	struct tr_buf b;
	json_t *j, *s;
	char *text;
	int rc;

	device_name(in, dev, sizeof(dev));
	if ((j = json_object()) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	snprintf(buf, sizeof(buf), "%s, illuminance sensor on an "
	    "integrating sphere", dev);
	if ((s = json_string(buf)) == NULL) {
		json_decref(j);
		return tr_err_set(err, TR_EPARSE, "the device's strings are "
		    "not UTF-8");
	}
	json_object_set_new(j, "instrument", s);
	snprintf(buf, sizeof(buf), "directional-hemispherical transmittance "
	    "T = E_sample / E_reference, reference with the sample port "
	    "open; each E the mean of %ld reports of a USB HID ambient light "
	    "sensor; uncertainty the standard deviation of T from both "
	    "readings' standard deviations", c->n_reports);
	json_object_set_new(j, "method", json_string(buf));
	json_object_set_new(j, "measured_on", json_string(c->day));
	json_object_set_new(j, "relative_uncertainty",
	    json_real(relative_uncertainty(c)));
	snprintf(buf, sizeof(buf), "captured by transreg capture sphere at "
	    "%s%s%s; reference %.6g lx (sd %.3g lx); relative_uncertainty "
	    "is the largest u(T)/T from repeatability alone: add the "
	    "sensor's calibration and the sphere's errors", c->when,
	    c->replay ? " from the replay " : "", c->replay ? c->replay : "",
	    c->ref.mean, c->ref.sd);
	if ((s = json_string(buf)) != NULL)
		json_object_set_new(j, "notes", s);
	text = json_dumps(j, JSON_INDENT(2) | JSON_SORT_KEYS |
	    JSON_REAL_PRECISION(6));
	json_decref(j);
	if (text == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	tr_buf_init(&b, 1UL << 20);
	if ((rc = tr_buf_puts(&b, text, err)) == 0 &&
	    (rc = tr_buf_puts(&b, "\n", err)) == 0)
		rc = tr_file_write_atomic(path, b.data, b.len, err);
	tr_buf_release(&b);
	free(text);
	return rc;
}

static int
stub_path(const char *out, char *buf, size_t len)
{
	size_t n = strlen(out);

	if (n > 4 && strcmp(out + n - 4, ".csv") == 0)
		n -= 4;
	return (size_t)snprintf(buf, len, "%.*s.provenance.json", (int)n,
	    out) >= len ? -1 : 0;
}

static void
stamp(struct capture *c)
{
	time_t now = time(NULL);
	struct tm tm;

	gmtime_r(&now, &tm);
	strftime(c->when, sizeof(c->when), "%Y-%m-%dT%H:%M:%SZ", &tm);
	strftime(c->day, sizeof(c->day), "%Y-%m-%d", &tm);
}

static int
open_source(struct capture *c, const char *device, const char *serial,
    struct tr_err *err)
{
	const struct tr_hid_field *f = &c->field;
	struct tr_hid_layout l;
	const unsigned char *d;
	unsigned vid, pid;
	size_t len;
	int rc;

	if (c->replay != NULL)
		rc = hidsrc_open_replay(&c->src, c->replay, err);
	else if (tr_hid_parse_id(device, &vid, &pid) < 0)
		return cli_usage_error("capture", "--device '%s' is not "
		    "VID:PID in hex", device);
	else
		rc = hidsrc_open_device(&c->src, vid, pid, serial, err);
	if (rc < 0)
		return cli_fail(err);
	d = hidsrc_descriptor(c->src, &len);
	if ((rc = tr_hid_parse(c->replay ? c->replay : "report descriptor",
	    d, len, &l, err)) < 0)
		return cli_fail(err);
	rc = tr_hid_find_illuminance(&l, &c->field, err);
	tr_hid_layout_release(&l);
	if (rc < 0)
		return cli_fail(err);
	fprintf(stderr, "transreg: illuminance: report id %u, bits %u..%u, "
	    "logical %lld..%lld, unit exponent %d\n", f->report_id,
	    f->bit_offset, f->bit_offset + f->bit_size - 1,
	    (long long)f->logical_min, (long long)f->logical_max,
	    f->unit_exponent);
	return CLI_EXIT_OK;
}

static int
run(struct capture *c, const char *out, const char *stub,
    struct tr_err *err)
{
	struct tr_hid_reading s;
	char what[64], prompt[96];
	size_t i;
	int rc;

	if ((rc = confirm("reference reading: open the sample port",
	    "the reference", err)) != 0)
		goto stopped;
	if ((rc = take_reading(c, 1, 0, "reference", &c->ref, err)) < 0)
		return cli_fail(err);
	if (!(c->ref.mean > 0))
		return cli_error(CLI_EXIT_FAIL, "reference reading %.6g lx is "
		    "not above 0; nothing written", c->ref.mean);
	fprintf(stderr, "  reference: %.6g lx (sd %.3g lx, %zu reports)\n",
	    c->ref.mean, c->ref.sd, c->ref.n);
	for (i = 0; i < c->n; i++) {
		snprintf(what, sizeof(what), "sample at %g degrees",
		    c->theta[i]);
		snprintf(prompt, sizeof(prompt), "set the sample at %g "
		    "degrees", c->theta[i]);
		if ((rc = confirm(prompt, what, err)) != 0)
			goto stopped;
		if ((rc = take_reading(c, 0, c->theta[i], what, &s, err)) < 0 ||
		    (rc = tr_hid_transmittance(&c->ref, &s, c->theta[i],
		    &c->t[i], &c->u[i], err)) < 0)
			return cli_fail(err);
		fprintf(stderr, "  %g deg: %.6g lx (sd %.3g lx), T = %.6f "
		    "+- %.6f\n", c->theta[i], s.mean, s.sd, c->t[i], c->u[i]);
	}
	stamp(c);
	if (write_csv(c, out, err) < 0 || write_stub(c, stub, err) < 0)
		return cli_fail(err);
	printf("%s\n%s\n", out, stub);
	return CLI_EXIT_OK;
stopped:
	if (rc < 0)
		return cli_fail(err);
	return cli_error(CLI_EXIT_FAIL, "stopped by the operator; nothing "
	    "written");
}

int
cmd_capture(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "device", required_argument, NULL, 'd' },
		{ "serial", required_argument, NULL, 's' },
		{ "replay", required_argument, NULL, 'r' },
		{ "angles", required_argument, NULL, 'a' },
		{ "out", required_argument, NULL, 'o' },
		{ "reports", required_argument, NULL, 'n' },
		{ "timeout", required_argument, NULL, 't' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct capture *c;
	const char *device = NULL, *serial = NULL, *angles = NULL;
	const char *out = NULL, *reports = NULL, *timeout = NULL, *why;
	char stub[4096];
	int ch, rc;

	(void)ctx;
	if ((c = calloc(1, sizeof(*c))) == NULL)
		return cli_error(CLI_EXIT_FAIL, "out of memory");
	while ((ch = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (ch) {
		case 'd': device = optarg; break;
		case 's': serial = optarg; break;
		case 'r': c->replay = optarg; break;
		case 'a': angles = optarg; break;
		case 'o': out = optarg; break;
		case 'n': reports = optarg; break;
		case 't': timeout = optarg; break;
		default:
			rc = cli_usage_error("capture", "bad option");
			goto done;
		}
	}
	rc = CLI_EXIT_USAGE;
	c->n_reports = DEFAULT_REPORTS;
	c->timeout_s = DEFAULT_TIMEOUT_S;
	if (optind != argc - 1 || strcmp(argv[optind], "sphere") != 0)
		rc = cli_usage_error("capture", "capture what? 'sphere' is the "
		    "only kind");
	else if ((device == NULL) == (c->replay == NULL))
		rc = cli_usage_error("capture", "give --device VID:PID or "
		    "--replay FILE");
	else if (angles == NULL || out == NULL)
		rc = cli_usage_error("capture", "--angles and --out are "
		    "needed");
	else if (parse_angles(angles, c->theta, &c->n, &why) < 0)
		rc = cli_usage_error("capture", "--angles '%s': %s", angles,
		    why);
	else if (reports != NULL && tr_parse_long(reports, 1, MAX_REPORTS,
	    &c->n_reports, &why) < 0)
		rc = cli_usage_error("capture", "--reports '%s': %s (1 to %d)",
		    reports, why, MAX_REPORTS);
	else if (timeout != NULL && tr_parse_long(timeout, 1, 3600,
	    &c->timeout_s, &why) < 0)
		rc = cli_usage_error("capture", "--timeout '%s': %s (1 to 3600 "
		    "seconds)", timeout, why);
	else if (stub_path(out, stub, sizeof(stub)) < 0)
		rc = cli_usage_error("capture", "--out '%s' is too long", out);
	else
		rc = CLI_EXIT_OK;
	if (rc != CLI_EXIT_OK)
		goto done;
	if ((c->values = malloc((size_t)c->n_reports * sizeof(double))) ==
	    NULL) {
		rc = cli_error(CLI_EXIT_FAIL, "out of memory");
		goto done;
	}
	if ((rc = open_source(c, device, serial, &err)) != CLI_EXIT_OK)
		goto done;
	rc = run(c, out, stub, &err);
done:
	hidsrc_close(c->src);
	free(c->values);
	free(c);
	return rc;
}
