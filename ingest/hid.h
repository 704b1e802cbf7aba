/* hid.h - USB HID for illuminance sensors that follow the HID Sensor
 * Usage Tables (usage page 0x20): the report descriptor parser, the input
 * report decoder, the arithmetic of a sphere capture and the replay file
 * format (docs/formats.md, "Capture from a HID illuminance sensor").
 *
 * Everything here works on bytes in memory, so that it can be tested and
 * fuzzed; no device is opened here (the CLI's cli/hidsrc.c does that with
 * hidapi and feeds the bytes in).  Usages are 32-bit: usage page << 16 |
 * usage id. */
#ifndef TR_INGEST_HID_H
#define TR_INGEST_HID_H

#include <stddef.h>
#include <stdint.h>

#include "common/buf.h"
#include "common/err.h"

/* Caps on a report descriptor (bad input past a cap is TR_ETOOBIG). */
#define TR_HID_MAX_DESCRIPTOR	4096	/* bytes, as Linux's HID core */
#define TR_HID_MAX_DEPTH	16	/* nested collections */
#define TR_HID_MAX_PUSH		8	/* Push items without their Pop */
#define TR_HID_MAX_USAGES	256	/* local usage items before a main item */
#define TR_HID_MAX_FIELDS	1024	/* fields of the whole descriptor */
#define TR_HID_MAX_COLLECTIONS	256
#define TR_HID_MAX_REPORT_SIZE	256	/* bits of one field */
#define TR_HID_MAX_REPORT_COUNT	4096	/* fields of one main item */
#define TR_HID_MAX_REPORT	4096	/* bytes of one report, without its id */

/* Usages of the HID Sensor Usage Tables used here. */
#define TR_HID_PAGE_SENSOR	0x20
#define TR_HID_USAGE_ALS	0x00200041UL	/* Light: Ambient Light */
#define TR_HID_USAGE_ILLUMINANCE 0x002004D1UL	/* Data Field: Illuminance */
#define TR_HID_USAGE_MODIFIER	0x0000F000UL	/* data field modifier bits */
#define TR_HID_UNIT_LUX		0x010000E1UL	/* SI linear, cm^-2 cd */

enum tr_hid_kind { TR_HID_INPUT = 0, TR_HID_OUTPUT = 1, TR_HID_FEATURE = 2 };

/* Bits of a main item's data (HID 1.11, 6.2.2.5). */
enum tr_hid_main_flags {
	TR_HID_F_CONSTANT = 1 << 0,	/* else data */
	TR_HID_F_VARIABLE = 1 << 1,	/* else array */
	TR_HID_F_RELATIVE = 1 << 2	/* else absolute */
};

/* One field of a report, or a run of count fields of the same usage laid
 * out one after the other (a variable item with Report Count > 1).  For
 * an array item it is the whole item: usage is its first usage and count
 * its Report Count. */
struct tr_hid_field {
	enum tr_hid_kind kind;
	unsigned	 flags;		/* enum tr_hid_main_flags and the rest */
	uint32_t	 usage;		/* 0: none (padding) */
	unsigned	 report_id;	/* 0: the device numbers no reports */
	unsigned	 bit_offset;	/* of the first field, from the first
					 * data byte (after the report id) */
	unsigned	 bit_size;	/* 1..TR_HID_MAX_REPORT_SIZE */
	unsigned	 count;
	int64_t		 logical_min, logical_max;
	int64_t		 physical_min, physical_max;	/* both 0: none */
	int		 is_signed;	/* logical_min < 0: two's complement */
	uint32_t	 unit;		/* HID unit code, 0 none */
	int		 unit_exponent;	/* -8..7 */
	int		 collection;	/* innermost, index into colls; -1 none */
	size_t		 offset;	/* byte offset of the main item */
};

struct tr_hid_collection {
	unsigned	 type;		/* 0 physical, 1 application, 2 logical.. */
	uint32_t	 usage;
	int		 parent;	/* -1 at the top level */
	size_t		 offset;	/* byte offset of the Collection item */
};

/* A parsed report descriptor. */
struct tr_hid_layout {
	struct tr_hid_field	 *fields;
	size_t			  n_fields;
	struct tr_hid_collection *colls;
	size_t			  n_colls;
	int			  numbered;	/* reports start with an id byte */
	unsigned		  bits[3][256];	/* report length in bits, by
						 * kind and report id */
};

/* Parse the HID report descriptor of len bytes at desc (name is used in
 * messages): short items (main, global, local, Push and Pop) and long
 * items (skipped).  Errors name the byte offset of the item, as
 * "name: byte 12: pop without push"; malformed input is TR_EPARSE, input
 * past a cap TR_ETOOBIG.  *out is zeroed on entry; on success it owns its
 * arrays (free them with tr_hid_layout_release), on error it is empty.
 * Returns 0 or a negative TR_E* code. */
int	tr_hid_parse(const char *name, const unsigned char *desc, size_t len,
	    struct tr_hid_layout *out, struct tr_err *err);

void	tr_hid_layout_release(struct tr_hid_layout *l);	/* NULL is a no-op */

/* Find the illuminance of the first ambient light sensor in l: the input
 * variable field of usage 0x2004D1 (no modifier) inside a collection of
 * usage 0x200041, at most 32 bits wide, with unit lux or none.  Copies it
 * to *out.  Returns 0, or TR_ENOTFOUND (no such sensor, or a sensor
 * without such a field) or TR_EPARSE (a field that cannot be read as
 * lux), with err saying which. */
int	tr_hid_find_illuminance(const struct tr_hid_layout *l,
	    struct tr_hid_field *out, struct tr_err *err);

/* Read field f's raw value from a report of len bytes as hidapi returns
 * it (the report id byte first when f->report_id is not 0): the bits
 * little-endian, sign-extended when f->is_signed.  Returns 0; 1 when the
 * report is one of another id (not an error: skip it); TR_EPARSE when the
 * report is too short to hold the field. */
int	tr_hid_extract(const struct tr_hid_field *f, const unsigned char *report,
	    size_t len, int64_t *raw, struct tr_err *err);

/* Decode field f from a report (as tr_hid_extract), into *value in the
 * field's unit: a raw value outside the logical range is refused (HID
 * devices send such a value for "no reading"), then it is mapped onto the
 * physical range when one is given and scaled by 10^unit_exponent.
 * Returns 0, 1 (another report id), TR_EPARSE or TR_ERANGE. */
int	tr_hid_decode(const struct tr_hid_field *f, const unsigned char *report,
	    size_t len, double *value, struct tr_err *err);

/* What one reading of the sensor is: the mean of n values and their
 * (sample, n - 1) standard deviation; sd is 0 when n is 1. */
struct tr_hid_reading {
	size_t	 n;
	double	 mean;
	double	 sd;
};

/* Fill *out from the n >= 1 values v.  Returns 0 or TR_EUSAGE (n 0) or
 * TR_ERANGE (a value not finite). */
int	tr_hid_reading_stats(const double *v, size_t n,
	    struct tr_hid_reading *out, struct tr_err *err);

/* The transmittance T = E_s / E_r of a sample reading s against the
 * reference r at incidence theta_deg, and its standard deviation from
 * both readings' standard deviations (independent, first order):
 *	u(T) = sqrt((sd_s / E_r)^2 + (E_s sd_r / E_r^2)^2)
 * Refuses (TR_ERANGE, the message naming theta_deg) a reference that is
 * not above 0, a sample reading below 0 or above the reference, and u(T)
 * above 1.  Returns 0 or TR_ERANGE. */
int	tr_hid_transmittance(const struct tr_hid_reading *r,
	    const struct tr_hid_reading *s, double theta_deg, double *t,
	    double *u, struct tr_err *err);

/* Append the sphere-curve CSV of n points (docs/formats.md, "Sphere
 * curve CSV") to out: each line of comment (may be NULL; its lines may
 * not hold control characters other than tab, which become '?') as a
 * "# " line, the header "theta_deg,value,uncertainty" and one row per
 * point.  Returns 0 or a negative TR_E* code (TR_ETOOBIG past out->max). */
int	tr_hid_sphere_csv(struct tr_buf *out, const char *comment, size_t n,
	    const double *theta_deg, const double *t, const double *u,
	    struct tr_err *err);

/* A recorded capture session (docs/formats.md, "Replay files"): the
 * device's strings, its report descriptor and its input reports, grouped
 * into readings (the reference first, then one per angle). */
#define TR_HID_REPLAY_MAX_REPORTS 100000
#define TR_HID_REPLAY_MAX_READINGS 1001
#define TR_HID_REPLAY_TEXT	128	/* bytes of a device string, with NUL */

struct tr_hid_replay_reading {
	int	 reference;		/* 1: "reading reference" */
	double	 theta_deg;		/* else the angle, 0..90 */
	size_t	 first, n;		/* its reports */
	long	 line;			/* of the "reading" line */
};

struct tr_hid_replay {
	unsigned	 vid, pid;
	char		 manufacturer[TR_HID_REPLAY_TEXT];
	char		 product[TR_HID_REPLAY_TEXT];
	char		 serial[TR_HID_REPLAY_TEXT];
	unsigned char	*descriptor;
	size_t		 descriptor_len;
	unsigned char	*data;		/* every report, one after the other */
	size_t		*report_off;	/* report i is data + report_off[i] */
	size_t		*report_len;
	size_t		 n_reports;
	struct tr_hid_replay_reading *readings;
	size_t		 n_readings;
};

/* Parse a replay file of len bytes at data (name is used in messages).
 * *out is zeroed on entry; on success it owns its arrays
 * (tr_hid_replay_release).  The descriptor is not parsed here.  Errors
 * name file:line:col.  Returns 0 or a negative TR_E* code. */
int	tr_hid_replay_parse(const char *name, const unsigned char *data,
	    size_t len, struct tr_hid_replay *out, struct tr_err *err);

void	tr_hid_replay_release(struct tr_hid_replay *r);	/* NULL: no-op */

/* Parse a USB id pair "VID:PID", four hex digits each (1 to 4 allowed).
 * Returns 0 or -1. */
int	tr_hid_parse_id(const char *s, unsigned *vid, unsigned *pid);

#endif
