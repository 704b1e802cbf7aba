/* hidsrc.h - where `transreg capture` gets its HID input reports: a USB
 * device through hidapi, or a replay file (docs/formats.md, "Replay
 * files"), behind one interface, so that a replay runs the same capture
 * code as a device.  Used by cli/cmd_capture.c and cli/cmd_devices.c
 * only; hidapi stays inside cli/hidsrc.c. */
#ifndef TR_CLI_HIDSRC_H
#define TR_CLI_HIDSRC_H

#include <stddef.h>

#include "common/err.h"

#define HIDSRC_TEXT	128		/* bytes of a device string, with NUL */

/* What a source says about its device; strings are UTF-8, "" when the
 * device gives none. */
struct hidsrc_info {
	unsigned	 vid, pid;
	unsigned	 usage_page, usage;	/* of the top-level collection */
	char		 manufacturer[HIDSRC_TEXT];
	char		 product[HIDSRC_TEXT];
	char		 serial[HIDSRC_TEXT];
	char		 path[256];		/* device node, or the file */
};

struct hidsrc;					/* opaque */

/* Open the HID device vid:pid (the first one when several match, unless
 * serial is not NULL; an interface on the sensor usage page 0x20 is
 * preferred) and read its report descriptor: with hidapi >= 0.14 through
 * hid_get_report_descriptor, with older ones (Debian 12 has 0.13) from
 * /sys/class/hidraw/hidrawN/device/report_descriptor, which needs the
 * hidraw backend.  *out is freed with hidsrc_close. */
int	hidsrc_open_device(struct hidsrc **out, unsigned vid, unsigned pid,
	    const char *serial, struct tr_err *err);

/* Open a replay file: its reports are handed out reading by reading, in
 * the order the file gives. */
int	hidsrc_open_replay(struct hidsrc **out, const char *path,
	    struct tr_err *err);

const struct hidsrc_info *hidsrc_info(const struct hidsrc *s);

/* The report descriptor, borrowed from s. */
const unsigned char *hidsrc_descriptor(const struct hidsrc *s, size_t *len);

/* Start a reading (the reference when reference is not 0, else the
 * sample at theta_deg): forget the reports queued so far.  A replay
 * moves to its next reading, which must be the one asked for.  Returns 0
 * or a negative TR_E* code. */
int	hidsrc_begin(struct hidsrc *s, int reference, double theta_deg,
	    struct tr_err *err);

/* Wait up to timeout_ms for the next input report and copy it to buf (at
 * most cap bytes), the report id byte first when the device numbers its
 * reports.  A device that sent nothing in time is asked for report_id
 * with a GET_REPORT request, for sensors that only report on change.
 * Returns the report's length, 0 when none came, or a negative TR_E*
 * code (TR_ENOTFOUND: the replay's reading has no more reports). */
int	hidsrc_read(struct hidsrc *s, unsigned report_id, unsigned char *buf,
	    size_t cap, int timeout_ms, struct tr_err *err);

void	hidsrc_close(struct hidsrc *s);		/* NULL is a no-op */

/* Call fn for every HID device (one call per top-level collection with
 * the hidraw backend), until it returns nonzero.  Returns 0 or a negative
 * TR_E* code. */
int	hidsrc_list(int (*fn)(const struct hidsrc_info *info, void *arg),
	    void *arg, struct tr_err *err);

#endif
