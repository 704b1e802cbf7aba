/* cmd_devices.c - transreg devices: list the HID devices hidapi sees, one
 * line per device (per top-level collection with the hidraw backend):
 * VID:PID, usage page:usage, manufacturer, product, serial and path,
 * tab-separated.  Ambient light sensors are marked; --sensors keeps only
 * the HID sensor usage page (0x20). */
#include <getopt.h>
#include <stdio.h>

#include "cli/cli.h"
#include "cli/hidsrc.h"
#include "ingest/hid.h"

struct list {
	int	 sensors_only;
	size_t	 n;
};

static int
print_one(const struct hidsrc_info *in, void *arg)
{
	struct list *l = arg;
	int als = in->usage_page == TR_HID_PAGE_SENSOR &&
	    in->usage == (TR_HID_USAGE_ALS & 0xFFFF);

	if (l->sensors_only && in->usage_page != TR_HID_PAGE_SENSOR)
		return 0;
	printf("%04x:%04x\t%04x:%04x\t%s\t%s\t%s\t%s%s\n", in->vid, in->pid,
	    in->usage_page, in->usage, in->manufacturer[0] ?
	    in->manufacturer : "-", in->product[0] ? in->product : "-",
	    in->serial[0] ? in->serial : "-", in->path,
	    als ? "\tambient light sensor" : "");
	l->n++;
	return 0;
}

int
cmd_devices(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "sensors", no_argument, NULL, 's' },
		{ NULL, 0, NULL, 0 }
	};
	struct tr_err err = TR_ERR_INIT;
	struct list l = { 0, 0 };
	int c;

	(void)ctx;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 's': l.sensors_only = 1; break;
		default: return cli_usage_error("devices", "bad option");
		}
	}
	if (optind != argc)
		return cli_usage_error("devices", "unexpected '%s'",
		    argv[optind]);
	if (hidsrc_list(print_one, &l, &err) < 0)
		return cli_fail(&err);
	if (l.n == 0)
		fprintf(stderr, "transreg: no HID %s found\n", l.sensors_only ?
		    "sensors" : "devices");
	return CLI_EXIT_OK;
}
