/* hidsrc.c - HID report sources for `transreg capture` and `transreg
 * devices`: a USB device through hidapi, and a replay file that hands out
 * recorded reports through the same calls (cli/hidsrc.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include <hidapi.h>

#include "cli/hidsrc.h"
#include "common/buf.h"
#include "common/model.h"
#include "ingest/hid.h"

struct src_ops {
	int	(*begin)(struct hidsrc *s, int reference, double theta_deg,
		    struct tr_err *err);
	int	(*read)(struct hidsrc *s, unsigned report_id,
		    unsigned char *buf, size_t cap, int timeout_ms,
		    struct tr_err *err);
	void	(*close)(struct hidsrc *s);
};

struct hidsrc {
	const struct src_ops	*ops;
	struct hidsrc_info	 info;
	unsigned char		*desc;		/* device: malloc'ed */
	size_t			 desc_len;
	hid_device		*dev;
	struct tr_hid_replay	 rp;
	size_t			 reading;	/* replay: readings begun */
	size_t			 next;		/* replay: next report */
};

/* A wide string from hidapi as UTF-8 (wchar_t holds code points on the
 * systems hidapi supports), control characters as '?', cut to fit. */
static void
to_utf8(char *dst, size_t cap, const wchar_t *w)
{
	unsigned char t[4];
	unsigned long c;
	size_t n = 0, k;

	dst[0] = '\0';
	if (w == NULL)
		return;
	for (; *w != L'\0'; w++) {
		c = (unsigned long)*w;
		if (c < 0x20 || c == 0x7F)
			c = '?';
		else if (c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))
			c = 0xFFFD;
		if (c < 0x80) {
			t[0] = (unsigned char)c;
			k = 1;
		} else if (c < 0x800) {
			t[0] = (unsigned char)(0xC0 | c >> 6);
			t[1] = (unsigned char)(0x80 | (c & 0x3F));
			k = 2;
		} else if (c < 0x10000) {
			t[0] = (unsigned char)(0xE0 | c >> 12);
			t[1] = (unsigned char)(0x80 | ((c >> 6) & 0x3F));
			t[2] = (unsigned char)(0x80 | (c & 0x3F));
			k = 3;
		} else {
			t[0] = (unsigned char)(0xF0 | c >> 18);
			t[1] = (unsigned char)(0x80 | ((c >> 12) & 0x3F));
			t[2] = (unsigned char)(0x80 | ((c >> 6) & 0x3F));
			t[3] = (unsigned char)(0x80 | (c & 0x3F));
			k = 4;
		}
		if (n + k >= cap)
			break;
		memcpy(dst + n, t, k);
		n += k;
	}
	dst[n] = '\0';
}

/* hidapi's last error for dev (NULL: the library's) into err. */
static int
hid_fail(hid_device *dev, struct tr_err *err, const char *what)
{
	char msg[256];
	const wchar_t *w = hid_error(dev);

	to_utf8(msg, sizeof(msg), w);
	return tr_err_set(err, TR_EIO, "%s%s%s", what, msg[0] ? ": " : "",
	    msg);
}

static void
info_from(struct hidsrc_info *info, const struct hid_device_info *d)
{
	memset(info, 0, sizeof(*info));
	info->vid = d->vendor_id;
	info->pid = d->product_id;
	info->usage_page = d->usage_page;
	info->usage = d->usage;
	to_utf8(info->manufacturer, sizeof(info->manufacturer),
	    d->manufacturer_string);
	to_utf8(info->product, sizeof(info->product), d->product_string);
	to_utf8(info->serial, sizeof(info->serial), d->serial_number);
	if (d->path != NULL)
		snprintf(info->path, sizeof(info->path), "%s", d->path);
}

/* Devices ------------------------------------------------------------ */

#if HID_API_VERSION >= HID_API_MAKE_VERSION(0, 14, 0)
static int
device_descriptor(struct hidsrc *s, struct tr_err *err)
{
	unsigned char buf[TR_HID_MAX_DESCRIPTOR];
	int n;

	if ((n = hid_get_report_descriptor(s->dev, buf, sizeof(buf))) < 0)
		return hid_fail(s->dev, err, "cannot read the report "
		    "descriptor");
	if ((s->desc = malloc((size_t)n + 1)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	memcpy(s->desc, buf, (size_t)n);
	s->desc_len = (size_t)n;
	return 0;
}
#else
/* hidapi before 0.14 has no hid_get_report_descriptor: with the hidraw
 * backend the device node is /dev/hidrawN and the kernel shows the
 * descriptor in sysfs. */
static int
device_descriptor(struct hidsrc *s, struct tr_err *err)
{
	const char *base = strrchr(s->info.path, '/');
	char sys[320];
	FILE *fp;
	size_t n;
	int rc = 0;

	base = base != NULL ? base + 1 : s->info.path;
	if (strncmp(base, "hidraw", 6) != 0)
		return tr_err_set(err, TR_EIO, "device '%s' is not a hidraw "
		    "node: with hidapi %s the report descriptor is read from "
		    "sysfs, which needs the hidraw backend", s->info.path,
		    HID_API_VERSION_STR);
	if ((size_t)snprintf(sys, sizeof(sys), "/sys/class/hidraw/%s/device/"
	    "report_descriptor", base) >= sizeof(sys))
		return tr_err_set(err, TR_EIO, "device path '%s' is too long",
		    s->info.path);
	if ((s->desc = malloc(TR_HID_MAX_DESCRIPTOR + 1)) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	if ((fp = fopen(sys, "rb")) == NULL)
		return tr_err_sys(err, TR_EIO, sys, "cannot open the report "
		    "descriptor");
	n = fread(s->desc, 1, TR_HID_MAX_DESCRIPTOR + 1, fp);
	if (ferror(fp))
		rc = tr_err_sys(err, TR_EIO, sys, "cannot read the report "
		    "descriptor");
	else if (n > TR_HID_MAX_DESCRIPTOR)
		rc = tr_err_set(err, TR_ETOOBIG, "%s: report descriptor above "
		    "the cap of %d bytes", sys, TR_HID_MAX_DESCRIPTOR);
	fclose(fp);
	s->desc_len = n;
	return rc;
}
#endif

static int
device_begin(struct hidsrc *s, int reference, double theta_deg,
    struct tr_err *err)
{
	unsigned char buf[TR_HID_MAX_REPORT + 1];
	int i, n;

	(void)reference;
	(void)theta_deg;
	/* Reports queued while the operator moved the sample are stale. */
	for (i = 0; i < 100000; i++) {
		if ((n = hid_read_timeout(s->dev, buf, sizeof(buf), 0)) < 0)
			return hid_fail(s->dev, err, "cannot read from the "
			    "device");
		if (n == 0)
			return 0;
	}
	return 0;
}

static int
device_read(struct hidsrc *s, unsigned report_id, unsigned char *buf,
    size_t cap, int timeout_ms, struct tr_err *err)
{
	unsigned char tmp[TR_HID_MAX_REPORT + 1];
	int n;

	if ((n = hid_read_timeout(s->dev, buf, cap, timeout_ms)) < 0)
		return hid_fail(s->dev, err, "cannot read from the device");
	if (n > 0)
		return n;
	/* Nothing came: ask for the input report.  hidapi keeps the report
	 * id (0 for unnumbered reports) in the first byte. */
	tmp[0] = (unsigned char)report_id;
	if ((n = hid_get_input_report(s->dev, tmp, sizeof(tmp))) <= 1)
		return 0;
	if (report_id == 0) {
		n--;
		memmove(tmp, tmp + 1, (size_t)n);
	}
	if ((size_t)n > cap)
		n = (int)cap;
	memcpy(buf, tmp, (size_t)n);
	return n;
}

static void
device_close(struct hidsrc *s)
{
	if (s->dev != NULL)
		hid_close(s->dev);
	free(s->desc);
	hid_exit();
}

static const struct src_ops device_ops = {
	device_begin, device_read, device_close
};

int
hidsrc_open_device(struct hidsrc **out, unsigned vid, unsigned pid,
    const char *serial, struct tr_err *err)
{
	struct hid_device_info *all, *d, *pick = NULL;
	struct hidsrc *s;
	char sn[HIDSRC_TEXT];
	int rc;

	*out = NULL;
	if (hid_init() < 0)
		return hid_fail(NULL, err, "cannot start hidapi");
	all = hid_enumerate((unsigned short)vid, (unsigned short)pid);
	for (d = all; d != NULL; d = d->next) {
		to_utf8(sn, sizeof(sn), d->serial_number);
		if (serial != NULL && strcmp(sn, serial) != 0)
			continue;
		if (pick == NULL || (pick->usage_page != TR_HID_PAGE_SENSOR &&
		    d->usage_page == TR_HID_PAGE_SENSOR))
			pick = d;
	}
	if (pick == NULL) {
		hid_free_enumeration(all);
		hid_exit();
		return tr_err_set(err, TR_ENOTFOUND, "no HID device %04x:%04x%s"
		    "%s%s", vid, pid, serial ? " with serial '" : "",
		    serial ? serial : "", serial ? "'" : "");
	}
	if ((s = calloc(1, sizeof(*s))) == NULL) {
		hid_free_enumeration(all);
		hid_exit();
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	s->ops = &device_ops;
	info_from(&s->info, pick);
	hid_free_enumeration(all);
	if ((s->dev = hid_open_path(s->info.path)) == NULL) {
		rc = hid_fail(NULL, err, "cannot open the device");
		if (err != NULL)
			snprintf(err->where, sizeof(err->where), "%s",
			    s->info.path);
		hidsrc_close(s);
		return rc;
	}
	if ((rc = device_descriptor(s, err)) < 0) {
		hidsrc_close(s);
		return rc;
	}
	*out = s;
	return 0;
}

int
hidsrc_list(int (*fn)(const struct hidsrc_info *info, void *arg), void *arg,
    struct tr_err *err)
{
	struct hid_device_info *all, *d;
	struct hidsrc_info info;

	if (hid_init() < 0)
		return hid_fail(NULL, err, "cannot start hidapi");
	all = hid_enumerate(0, 0);
	for (d = all; d != NULL; d = d->next) {
		info_from(&info, d);
		if (fn(&info, arg) != 0)
			break;
	}
	hid_free_enumeration(all);
	hid_exit();
	return 0;
}

/* Replay files ------------------------------------------------------- */

static void
reading_name(char *buf, size_t len, int reference, double theta_deg)
{
	if (reference)
		snprintf(buf, len, "the reference");
	else
		snprintf(buf, len, "%g degrees", theta_deg);
}

static int
replay_begin(struct hidsrc *s, int reference, double theta_deg,
    struct tr_err *err)
{
	const struct tr_hid_replay_reading *rd;
	char want[64], have[64];

	reading_name(want, sizeof(want), reference, theta_deg);
	if (s->reading == s->rp.n_readings)
		return tr_err_at(err, TR_ENOTFOUND, s->info.path, 0, 0,
		    "the recording has no reading for %s", want);
	rd = &s->rp.readings[s->reading];
	reading_name(have, sizeof(have), rd->reference, rd->theta_deg);
	if (rd->reference != (reference != 0) ||
	    (!reference && fabs(rd->theta_deg - theta_deg) > 1e-9))
		return tr_err_at(err, TR_EPARSE, s->info.path, rd->line, 0,
		    "the recording's next reading is for %s, not for %s",
		    have, want);
	s->next = rd->first;
	s->reading++;
	return 0;
}

static int
replay_read(struct hidsrc *s, unsigned report_id, unsigned char *buf,
    size_t cap, int timeout_ms, struct tr_err *err)
{
	const struct tr_hid_replay_reading *rd;
	char name[64];
	size_t n;

	(void)report_id;
	(void)timeout_ms;
	if (s->reading == 0)
		return tr_err_set(err, TR_EUSAGE, "read before a reading");
	rd = &s->rp.readings[s->reading - 1];
	if (s->next >= rd->first + rd->n) {
		reading_name(name, sizeof(name), rd->reference, rd->theta_deg);
		return tr_err_at(err, TR_ENOTFOUND, s->info.path, rd->line, 0,
		    "the recorded reading for %s ends after %zu reports", name,
		    rd->n);
	}
	n = s->rp.report_len[s->next];
	if (n > cap)
		n = cap;
	memcpy(buf, s->rp.data + s->rp.report_off[s->next], n);
	s->next++;
	return (int)n;
}

static void
replay_close(struct hidsrc *s)
{
	tr_hid_replay_release(&s->rp);
}

static const struct src_ops replay_ops = {
	replay_begin, replay_read, replay_close
};

int
hidsrc_open_replay(struct hidsrc **out, const char *path, struct tr_err *err)
{
	struct tr_buf b = TR_BUF_INIT;
	struct hidsrc *s;
	int rc;

	*out = NULL;
	if ((s = calloc(1, sizeof(*s))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	s->ops = &replay_ops;
	if ((rc = tr_file_read(path, TR_MAX_FILE_BYTES, &b, err)) < 0 ||
	    (rc = tr_hid_replay_parse(path, b.data, b.len, &s->rp, err)) < 0) {
		tr_buf_release(&b);
		free(s);
		return rc;
	}
	tr_buf_release(&b);
	s->info.vid = s->rp.vid;
	s->info.pid = s->rp.pid;
	snprintf(s->info.manufacturer, sizeof(s->info.manufacturer), "%s",
	    s->rp.manufacturer);
	snprintf(s->info.product, sizeof(s->info.product), "%s",
	    s->rp.product);
	snprintf(s->info.serial, sizeof(s->info.serial), "%s", s->rp.serial);
	snprintf(s->info.path, sizeof(s->info.path), "%s", path);
	s->desc = s->rp.descriptor;
	s->desc_len = s->rp.descriptor_len;
	*out = s;
	return 0;
}

/* Both -------------------------------------------------------------- */

const struct hidsrc_info *
hidsrc_info(const struct hidsrc *s)
{
	return &s->info;
}

const unsigned char *
hidsrc_descriptor(const struct hidsrc *s, size_t *len)
{
	*len = s->desc_len;
	return s->desc;
}

int
hidsrc_begin(struct hidsrc *s, int reference, double theta_deg,
    struct tr_err *err)
{
	return s->ops->begin(s, reference, theta_deg, err);
}

int
hidsrc_read(struct hidsrc *s, unsigned report_id, unsigned char *buf,
    size_t cap, int timeout_ms, struct tr_err *err)
{
	return s->ops->read(s, report_id, buf, cap, timeout_ms, err);
}

void
hidsrc_close(struct hidsrc *s)
{
	if (s == NULL)
		return;
	s->ops->close(s);
	free(s);
}
