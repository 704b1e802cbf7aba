/* scene.c - the "scene" export: a Radiance reference room that renders
 * the product at once.  The side-lit test room of Reinhart & Andersen
 * (2006), section 2.3 (2.85 m wide, 4.5 m deep, 2.96 m high, Table 1
 * reflectances), its facade filled by the product; the product in every
 * material export that can be made from the version (trans-normal,
 * trans-diffuse, transdata, bsdf-xml, each written by its own writer in
 * the format table); a sun and a uniform sky for 21 March 12:00 local
 * solar time in Ottawa, from the solar-position code below; the sensors on
 * the room's centre axis; and a POSIX sh script that runs oconv and rtrace
 * for each model and prints the illuminances side by side.  Radiance is
 * not needed to write any of it.
 *
 * Frame (the room's, Z up): x along the facade (0..W), y from the facade
 * into the room (0..D), z up (0..H).  The facade is the plane y = 0 and
 * faces -y, which is 25.2 degrees east of south; gensky's frame (x east,
 * y north) turns into it by xform -rz -25.2.
 *
 * File names all start with "SLUG-vN-scene", the material exports too
 * (their names, and the names they mention, are renamed from "SLUG-vN"
 * to "SLUG-vN-scene"), so that the bundle and the JSON record, which
 * hold every export side by side, never see one file name twice. */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/textw.h"
#include "export/formats_int.h"
#include "num/angle.h"


/* The test room (section 2.3 of the study). */
#define ROOM_W_M	2.85		/* along the facade, x */
#define ROOM_D_M	4.5		/* depth, y */
#define ROOM_H_M	2.96		/* height, z */
#define FACADE_EAST_OF_SOUTH_DEG 25.2	/* SSE, 25.2 deg from due south */

/* The site and the default moment. */
#define SITE_LAT_DEG	45.32		/* north */
#define SITE_LON_DEG	75.67		/* west (gensky's sign) */
#define SITE_MER_DEG	75.0		/* standard meridian (EST), west */
#define SKY_MONTH	3
#define SKY_DAY		21
#define SKY_SOLAR_HOUR	12.0		/* local solar time */

/* The sky: stated design values for a clear sky (not from the study). */
#define SUN_DN_LUX	80000.0		/* direct normal illuminance */
#define SKY_DH_LUX	15000.0		/* diffuse horizontal */
#define GROUND_REFL	0.22		/* Table 1: outside gravel */
#define SUN_DIAM_DEG	0.533
#define EFFICACY	179.0		/* lm/W, Radiance's white light */

/* Sensors: desk height and the ceiling sensors' offset (assumed: the
 * study's text gives no coordinates, see docs/exports.md). */
#define DESK_Z_M	0.85
#define CEIL_OFFSET_M	0.01
#define FACADE_OFFSET_M	0.01

struct sensor {
	const char	*label;
	double		 p[3], d[3];
	const char	*what;
};

static const struct sensor sensors[] = {
	{ "desk1",  { ROOM_W_M / 2, 1.25, DESK_Z_M }, { 0, 0, 1 },
	    "desk, near the facade, facing up" },
	{ "desk2",  { ROOM_W_M / 2, 3.0, DESK_Z_M }, { 0, 0, 1 },
	    "desk, deep in the room, facing up" },
	{ "ceil1",  { ROOM_W_M / 2, 1.0, ROOM_H_M - CEIL_OFFSET_M },
	    { 0, 0, -1 }, "ceiling, near the facade, facing down" },
	{ "ceil2",  { ROOM_W_M / 2, 2.25, ROOM_H_M - CEIL_OFFSET_M },
	    { 0, 0, -1 }, "ceiling, mid-depth, facing down" },
	{ "ceil3",  { ROOM_W_M / 2, 3.5, ROOM_H_M - CEIL_OFFSET_M },
	    { 0, 0, -1 }, "ceiling, deep in the room, facing down" },
	{ "facade", { ROOM_W_M / 2, -FACADE_OFFSET_M, ROOM_H_M / 2 },
	    { 0, -1, 0 }, "outside, on the facade, facing out (reference)" }
};
#define NSENSOR	(sizeof(sensors) / sizeof(sensors[0]))

/* The product's models: the scene's name, the format that writes it. */
struct model {
	const char	*name;
	const char	*format;
	const char	*what;
};

static const struct model models[] = {
	{ "trans-normal",  "trans-normal",  "trans, total transmittance "
	    "T(0)" },
	{ "trans-diffuse", "trans-diffuse", "trans, total transmittance "
	    "T_dd" },
	{ "transdata",     "transdata",     "transdata, the sphere's "
	    "T(theta) for direct light" },
	{ "bsdf",          "bsdf-xml",      "BSDF, the Klems Full XML" }
};
#define NMODEL	(sizeof(models) / sizeof(models[0]))

/* --- numbers, formatted from integers (no locale) -------------------- */

struct num {
	char	s[48];
};

/* v with dec decimals (rounded), trailing zeros dropped. */
static struct num
fx(double v, int dec)
{
	struct num n;
	long long scale = 1, q, ip, fp;
	int i, neg = v < 0;
	size_t len;

	assert(dec >= 0 && dec <= 9 && isfinite(v) && fabs(v) < 1e9);
	for (i = 0; i < dec; i++)
		scale *= 10;
	q = llround(fabs(v) * (double)scale);
	ip = q / scale;
	fp = q % scale;
	if (q == 0)
		neg = 0;
	if (fp == 0) {
		snprintf(n.s, sizeof(n.s), "%s%lld", neg ? "-" : "", ip);
		return n;
	}
	snprintf(n.s, sizeof(n.s), "%s%lld.%0*lld", neg ? "-" : "", ip, dec,
	    fp);
	len = strlen(n.s);
	while (len > 0 && n.s[len - 1] == '0')
		n.s[--len] = '\0';
	return n;
}

/* --- the sun --------------------------------------------------------- */

struct sun {
	int	 doy;			/* day of the year, 1..365 */
	double	 decl_deg;		/* declination */
	double	 eot_min;		/* equation of time */
	double	 hour_angle_deg;	/* 0 at solar noon, + afternoon */
	double	 alt_deg;
	double	 az_deg;		/* from south, + west */
	double	 std_hour;		/* local standard time of it */
	double	 world[3];		/* to the sun: x east, y north */
	double	 room[3];		/* the same, the room's frame */
	double	 incidence_deg;		/* on the facade (> 90 behind) */
};

/* Spencer's (1971) Fourier series for declination and equation of time,
 * the hour angle from local solar time, and the altitude and azimuth of
 * spherical trigonometry. */
static void
sun_position(int month, int day, double solar_hour, double lat_deg,
    double lon_w_deg, double mer_w_deg, struct sun *s)
{
	static const int mdays[12] = { 31, 28, 31, 30, 31, 30, 31, 31, 30,
	    31, 30, 31 };
	double g, lat = lat_deg * TR_NUM_D2R, d, w, sa, az, th;
	int m;

	memset(s, 0, sizeof(*s));
	s->doy = day;
	for (m = 1; m < month; m++)
		s->doy += mdays[m - 1];
	g = 2 * TR_NUM_PI * (s->doy - 1) / 365.0;
	d = 0.006918 - 0.399912 * cos(g) + 0.070257 * sin(g) -
	    0.006758 * cos(2 * g) + 0.000907 * sin(2 * g) -
	    0.002697 * cos(3 * g) + 0.00148 * sin(3 * g);
	s->decl_deg = d / TR_NUM_D2R;
	s->eot_min = 229.18 * (0.000075 + 0.001868 * cos(g) -
	    0.032077 * sin(g) - 0.014615 * cos(2 * g) -
	    0.040849 * sin(2 * g));
	s->std_hour = solar_hour - (s->eot_min + 4 * (mer_w_deg -
	    lon_w_deg)) / 60.0;
	s->hour_angle_deg = 15 * (solar_hour - 12);
	w = s->hour_angle_deg * TR_NUM_D2R;
	sa = sin(lat) * sin(d) + cos(lat) * cos(d) * cos(w);
	s->alt_deg = asin(sa) / TR_NUM_D2R;
	az = atan2(sin(w), cos(w) * sin(lat) - tan(d) * cos(lat));
	s->az_deg = az / TR_NUM_D2R;
	s->world[0] = -sin(az) * cos(asin(sa));
	s->world[1] = -cos(az) * cos(asin(sa));
	s->world[2] = sa;
	/* Into the room's frame: a turn of -25.2 degrees about z. */
	th = -FACADE_EAST_OF_SOUTH_DEG * TR_NUM_D2R;
	s->room[0] = s->world[0] * cos(th) - s->world[1] * sin(th);
	s->room[1] = s->world[0] * sin(th) + s->world[1] * cos(th);
	s->room[2] = s->world[2];
	s->incidence_deg = acos(-s->room[1]) / TR_NUM_D2R;
}

/* What the scene's writer knows while writing. */
struct scene {
	const struct tr_export_ctx	*ctx;
	const struct tr_export_format	*fmt;
	char		 base[170];	/* SLUG-vN-scene */
	char		 room[200], sky[200], pts[200], run[200];
	const struct tr_export_out *mout[NMODEL];	/* each model's export */
	struct tr_export_out *mtmp[NMODEL];	/* made here (else memo's) */
	int		 have[NMODEL];
	char		 why[NMODEL][512];
	char		 material[NMODEL][200];	/* its material file */
	struct sun	 sun;
};

static void
header(struct tr_textw *w, const struct scene *sc)
{
	if (w->rc == 0)
		w->rc = tr_export_header(sc->ctx, sc->fmt, "# ", w->b, w->err);
	tr_textw_printf(w, "#\n");
}

/* A polygon of four corners, ids and normals documented by the caller. */
static void
quad(struct tr_textw *w, const char *mod, const char *id, const double v[4][3])
{
	int i;

	tr_textw_printf(w, "%s polygon %s\n0\n0\n12", mod, id);
	for (i = 0; i < 4; i++)
		tr_textw_printf(w, "%s%s %s %s", i == 0 ? " " : "\n   ",
		    fx(v[i][0], 4).s,
		    fx(v[i][1], 4).s, fx(v[i][2], 4).s);
	tr_textw_printf(w, "\n\n");
}

static void
write_room(struct tr_textw *w, const struct scene *sc)
{
	const double W = ROOM_W_M, D = ROOM_D_M, H = ROOM_H_M;
	const double floor_[4][3] = { { 0, 0, 0 }, { W, 0, 0 }, { W, D, 0 },
	    { 0, D, 0 } };
	const double ceil_[4][3] = { { 0, 0, H }, { 0, D, H }, { W, D, H },
	    { W, 0, H } };
	const double back[4][3] = { { 0, D, 0 }, { W, D, 0 }, { W, D, H },
	    { 0, D, H } };
	const double left[4][3] = { { 0, 0, 0 }, { 0, D, 0 }, { 0, D, H },
	    { 0, 0, H } };
	const double right[4][3] = { { W, 0, 0 }, { W, 0, H }, { W, D, H },
	    { W, D, 0 } };

	header(w, sc);
	tr_textw_para(w, "# ", "The reference room: the full-scale side-lit "
	    "test room "
	    "of Reinhart & Andersen (2006), section 2.3, %s m wide, %s m deep "
	    "and %s m high, with the surface reflectances of its Table 1. "
	    "The facade (the plane y = 0) is left open here: each "
	    "%s-product-MODEL.rad closes it with the product, one pane filling "
	    "the whole facade. The study's small tinted view window and its "
	    "mullions are not modelled, so that the light in the room is the "
	    "product's alone.", fx(W, 4).s, fx(D, 4).s, fx(H, 4).s, sc->base);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "frame (metres): x along the facade, 0..%s; y "
	    "from the "
	    "facade into the room, 0..%s; z up, 0..%s. The facade faces -y, "
	    "%s degrees east of south (SSE); north is (%s, %s, 0). gensky's "
	    "frame (x east, y north) becomes this one with xform -rz -%s.",
	    fx(W, 4).s, fx(D, 4).s, fx(H, 4).s,
	    fx(FACADE_EAST_OF_SOUTH_DEG, 2).s,
	    fx(sin(FACADE_EAST_OF_SOUTH_DEG * TR_NUM_D2R), 4).s,
	    fx(cos(FACADE_EAST_OF_SOUTH_DEG * TR_NUM_D2R), 4).s,
	    fx(FACADE_EAST_OF_SOUTH_DEG, 2).s);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "normals: every polygon's normal (right-hand "
	    "rule on "
	    "its vertex order) points into the room: floor +z, ceiling -z, "
	    "back wall -y, left wall (x = 0) +x, right wall (x = %s) -x; the "
	    "product pane, in the product files, +y. The six polygons close "
	    "the room: every edge is shared by exactly two of them.",
	    fx(W, 4).s);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "materials (Table 1 of the study; plastic, grey, "
	    "no "
	    "specular part): ceiling 86%%, carpet (floor) 13%% (10%% and 16%% "
	    "patches), side walls 73%%, also used for the back wall. Outside "
	    "gravel 22%% is the sky file's ground; the mullions (74%%, 10%% "
	    "specular), the external wall (40%%), the black cloth on the hedge "
	    "and the tinted glazing are not part of this room.");
	tr_textw_printf(w, "\nvoid plastic ceiling\n0\n0\n5 0.86 0.86 0.86 0 "
	    "0\n\n");
	tr_textw_printf(w, "void plastic carpet\n0\n0\n5 0.13 0.13 0.13 0 "
	    "0\n\n");
	tr_textw_printf(w, "void plastic side_wall\n0\n0\n5 0.73 0.73 0.73 0 "
	    "0\n\n");
	tr_textw_printf(w, "# floor, z = 0, normal +z\n");
	quad(w, "carpet", "floor", floor_);
	tr_textw_printf(w, "# ceiling, z = %s, normal -z\n", fx(H, 4).s);
	quad(w, "ceiling", "ceiling", ceil_);
	tr_textw_printf(w, "# back wall, y = %s, normal -y\n", fx(D, 4).s);
	quad(w, "side_wall", "back_wall", back);
	tr_textw_printf(w, "# left wall, x = 0, normal +x\n");
	quad(w, "side_wall", "left_wall", left);
	tr_textw_printf(w, "# right wall, x = %s, normal -x\n", fx(W, 4).s);
	quad(w, "side_wall", "right_wall", right);
}

static void
write_sky(struct tr_textw *w, const struct scene *sc)
{
	const struct sun *s = &sc->sun;
	double half = SUN_DIAM_DEG / 2 * TR_NUM_D2R;
	double omega = 2 * TR_NUM_PI * (1 - cos(half));
	double l_sun = SUN_DN_LUX / (EFFICACY * omega);
	double l_sky = SKY_DH_LUX / (TR_NUM_PI * EFFICACY);
	double e_gh = SUN_DN_LUX * s->room[2] + SKY_DH_LUX;
	double l_gnd = GROUND_REFL * e_gh / (TR_NUM_PI * EFFICACY);
	double e_vsun = s->room[1] < 0 ? -s->room[1] * SUN_DN_LUX : 0;
	double h = s->std_hour;
	int hh = (int)floor(h), mm = (int)lround((h - hh) * 60);

	if (mm == 60) {
		hh++;
		mm = 0;
	}
	header(w, sc);
	tr_textw_para(w, "# ", "Sun and sky for the reference room, in the "
	    "room's "
	    "frame (x along the facade, y into the room, z up; the facade "
	    "faces -y, %s degrees east of south). %d March %s:00 local solar "
	    "time (%02d:%02d Eastern Standard Time), Ottawa, %s N %s W, the "
	    "site of Reinhart & Andersen (2006).", fx(FACADE_EAST_OF_SOUTH_DEG,
	    2).s, SKY_DAY, fx(SKY_SOLAR_HOUR, 0).s, hh, mm,
	    fx(SITE_LAT_DEG, 2).s, fx(SITE_LON_DEG, 2).s);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "solar position (transreg's own code: Spencer's "
	    "1971 "
	    "series for declination and equation of time, spherical "
	    "trigonometry): day %d, declination %s deg, equation of time %s "
	    "min, hour angle %s deg; altitude %s deg, azimuth %s deg from "
	    "south (+ west); toward the sun (x east, y north, z up) %s %s %s; "
	    "in the room's frame %s %s %s; incidence on the facade %s deg.",
	    s->doy, fx(s->decl_deg, 3).s, fx(s->eot_min, 2).s,
	    fx(s->hour_angle_deg, 2).s, fx(s->alt_deg, 3).s,
	    fx(s->az_deg, 3).s, fx(s->world[0], 6).s, fx(s->world[1], 6).s,
	    fx(s->world[2], 6).s, fx(s->room[0], 6).s, fx(s->room[1], 6).s,
	    fx(s->room[2], 6).s, fx(s->incidence_deg, 2).s);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "a static description, so that transreg needs no "
	    ""
	    "Radiance: a sun (light + source, %s deg wide) of direct normal "
	    "illuminance %s lx, a uniform sky (glow) of diffuse horizontal "
	    "illuminance %s lx and a uniform ground (glow) of reflectance %s "
	    "(Table 1: outside gravel) under the global horizontal "
	    "illuminance %s lx. These are stated design values for a clear "
	    "sky, not measurements. Radiance radiance = illuminance / (%s "
	    "lm/W x solid angle): sun solid angle %se-5 sr; sky and ground: "
	    "illuminance / (pi x %s).", fx(SUN_DIAM_DEG, 3).s,
	    fx(SUN_DN_LUX, 0).s, fx(SKY_DH_LUX, 0).s, fx(GROUND_REFL, 2).s,
	    fx(e_gh, 0).s, fx(EFFICACY, 0).s, fx(omega * 1e5, 4).s,
	    fx(EFFICACY, 0).s);
	tr_textw_para(w, "# ", "Expected on "
	    "the facade sensor (outside, facing out): sun %s lx + sky %s lx + "
	    "ground %s lx = %s lx.", fx(e_vsun, 0).s, fx(SKY_DH_LUX / 2, 0).s,
	    fx(GROUND_REFL * e_gh / 2, 0).s, fx(e_vsun + SKY_DH_LUX / 2 +
	    GROUND_REFL * e_gh / 2, 0).s);
	tr_textw_printf(w, "#\n");
	tr_textw_para(w, "# ", "To use a CIE clear sky instead (Radiance's "
	    "gensky, "
	    "turned into the room's frame), replace everything below this "
	    "comment by these six lines:");
	tr_textw_printf(w, "#   !gensky %d %d +%s -a %s -o %s -m %s +s -g %s | "
	    "xform -rz -%s\n"
	    "#   skyfunc glow sky_glow 0 0 4 1 1 1 0\n"
	    "#   sky_glow source sky 0 0 4 0 0 1 180\n"
	    "#   skyfunc glow ground_glow 0 0 4 1 1 1 0\n"
	    "#   ground_glow source ground 0 0 4 0 0 -1 180\n"
	    "#   (and without the leading '# ')\n",
	    SKY_MONTH, SKY_DAY, fx(SKY_SOLAR_HOUR, 0).s, fx(SITE_LAT_DEG, 2).s,
	    fx(SITE_LON_DEG, 2).s, fx(SITE_MER_DEG, 0).s,
	    fx(GROUND_REFL, 2).s, fx(FACADE_EAST_OF_SOUTH_DEG, 2).s);
	tr_textw_para(w, "# ", "(+12 is solar time; -c for an overcast sky; "
	    "another "
	    "date, hour or site the same way.)");
	tr_textw_printf(w, "\nvoid light solar\n0\n0\n3 %s %s %s\n\n",
	    fx(l_sun, 1).s,
	    fx(l_sun, 1).s, fx(l_sun, 1).s);
	tr_textw_printf(w, "solar source sun\n0\n0\n4 %s %s %s %s\n\n",
	    fx(s->room[0], 6).s,
	    fx(s->room[1], 6).s, fx(s->room[2], 6).s, fx(SUN_DIAM_DEG, 3).s);
	tr_textw_printf(w, "void glow sky_glow\n0\n0\n4 %s %s %s 0\n\n",
	    fx(l_sky, 4).s,
	    fx(l_sky, 4).s, fx(l_sky, 4).s);
	tr_textw_printf(w, "sky_glow source sky\n0\n0\n4 0 0 1 180\n\n");
	tr_textw_printf(w, "void glow ground_glow\n0\n0\n4 %s %s %s 0\n\n",
	    fx(l_gnd, 4).s,
	    fx(l_gnd, 4).s, fx(l_gnd, 4).s);
	tr_textw_printf(w, "ground_glow source ground\n0\n0\n4 0 0 -1 180\n");
}

static void
write_sensors(struct tr_textw *w, const struct scene *sc)
{
	size_t i;

	header(w, sc);
	tr_textw_para(w, "# ", "Sensor points for rtrace -I (one ray a line: x "
	    "y z "
	    "dx dy dz, metres, the room's frame; irradiance, times 179 for "
	    "lux). rtrace reads numbers only: remove the comment lines "
	    "first:");
	tr_textw_printf(w, "#   sed '/^#/d' %s | rtrace -h -I ... room.oct\n",
	    sc->pts);
	tr_textw_para(w, "# ", "The study "
	    "had five sensors on the room's centre axis (x = %s), two on the "
	    "desks and three on the ceiling (its Figure 5), but gives no "
	    "coordinates in its text: the distances from the facade below, the "
	    "desk height %s m and the ceiling sensors %s m below the ceiling "
	    "are this scene's choice. The sixth point is outside, %s m in "
	    "front of the middle of the facade, facing out: the light that "
	    "reaches the product.", fx(ROOM_W_M / 2, 4).s,
	    fx(DESK_Z_M, 2).s, fx(CEIL_OFFSET_M, 2).s,
	    fx(FACADE_OFFSET_M, 2).s);
	tr_textw_printf(w, "#\n# %-7s %-24s %-10s  %s\n", "sensor", "x y z",
	    "dx dy dz",
	    "where");
	for (i = 0; i < NSENSOR; i++) {
		char pos[160], dir[160];

		snprintf(pos, sizeof(pos), "%s %s %s", fx(sensors[i].p[0], 4).s,
		    fx(sensors[i].p[1], 4).s, fx(sensors[i].p[2], 4).s);
		snprintf(dir, sizeof(dir), "%s %s %s", fx(sensors[i].d[0], 0).s,
		    fx(sensors[i].d[1], 0).s, fx(sensors[i].d[2], 0).s);
		tr_textw_printf(w, "# %-7s %-24s %-10s  %s\n",
		    sensors[i].label, pos, dir,
		    sensors[i].what);
	}
	for (i = 0; i < NSENSOR; i++)
		tr_textw_printf(w, "%s %s %s %s %s %s\n", fx(sensors[i].p[0],
		    4).s,
		    fx(sensors[i].p[1], 4).s, fx(sensors[i].p[2], 4).s,
		    fx(sensors[i].d[0], 0).s, fx(sensors[i].d[1], 0).s,
		    fx(sensors[i].d[2], 0).s);
}

static void
write_product(struct tr_textw *w, const struct scene *sc, size_t k)
{
	const double W = ROOM_W_M, H = ROOM_H_M;
	const double pane[4][3] = { { 0, 0, 0 }, { 0, 0, H }, { W, 0, H },
	    { W, 0, 0 } };
	const char *slug = sc->ctx->slug;

	header(w, sc);
	if (strcmp(models[k].name, "bsdf") == 0) {
		tr_textw_para(w, "# ", "The product as model 'bsdf' (%s): the "
		    "BSDF XML "
		    "%s (the bsdf-xml export, renamed into the scene) on the "
		    "pane that fills the room's facade, y = 0. The pane's "
		    "normal points into the room (+y): Radiance's BSDF front is "
		    ""
		    "the normal's side, and the XML's front (WINDOW's "
		    "exterior) is then the outside, as radiance-materials.md 5 "
		    "requires. Up vector 0 0 1 (the local Y axis is the "
		    "room's z); thickness 0 (a plain BSDF surface, no proxy "
		    "geometry); no added diffuse components. Radiance finds "
		    "the XML along RAYPATH (the current directory first). The "
		    "XML has both reflection blocks whenever the data or the "
		    "declared reflectances allow (its opening comment says "
		    "what each came from): its Reflection Back is the room "
		    "side, so that light in the room is reflected by the pane "
		    "as in the other three models, not lost on a black "
		    "surface.",
		    models[k].what, sc->material[k]);
		tr_textw_printf(w, "\nvoid BSDF %s\n6 0 %s 0 0 1 .\n0\n0\n\n",
		    slug,
		    sc->material[k]);
	} else {
		tr_textw_para(w, "# ", "The product as model '%s' (%s): the "
		    "material "
		    "of %s (the %s export, renamed into the scene), inserted by "
		    ""
		    "xform, on the pane that fills the room's facade, y = 0, "
		    "normal +y into the room. The material's identifier is the "
		    ""
		    "product slug in every model.", models[k].name,
		    models[k].what, sc->material[k], models[k].format);
		tr_textw_printf(w, "\n!xform %s\n\n", sc->material[k]);
	}
	tr_textw_printf(w, "# the pane: the whole facade, y = 0, normal +y "
	    "(into the "
	    "room)\n");
	quad(w, slug, "facade_pane", pane);
}

static void
write_run(struct tr_textw *w, const struct scene *sc)
{
	char list[256];
	size_t k, i, n = 0, len = 0;

	list[0] = '\0';
	for (k = 0; k < NMODEL; k++) {
		if (!sc->have[k])
			continue;
		len += (size_t)snprintf(list + len, sizeof(list) - len, "%s%s",
		    n ? " " : "", models[k].name);
		n++;
	}
	tr_textw_printf(w, "#!/bin/sh\n");
	header(w, sc);
	tr_textw_para(w, "# ", "Renders the reference room with each model of "
	    "the "
	    "product and prints the illuminances (lux) at the sensors side by "
	    "side. Needs Radiance (oconv, rtrace, rcalc, xform) on PATH; "
	    "transreg does not. Run it from anywhere:");
	tr_textw_printf(w, "#   sh %s\n", sc->run);
	tr_textw_para(w, "# ", "It works in its own directory and writes "
	    "%s-MODEL.oct "
	    "and %s-MODEL.lux there. rtrace options: $RTRACE_OPTS, by default "
	    "those of the "
	    "study's Table 2 (-ab 7 -ad 1500 -as 100 -aa 0.1 -ar 200 -dt 0 "
	    "-ds 0).", sc->base, sc->base);
	for (k = 0; k < NMODEL; k++)
		if (!sc->have[k])
			tr_textw_para(w, "# ", "model '%s' is not in this "
			    "scene: %s",
			    models[k].name, sc->why[k]);
	tr_textw_printf(w, "\nset -u\nme=%s\n", sc->run);
	tr_textw_printf(w, "for tool in oconv rtrace rcalc xform; do\n"
	    "\tif ! command -v \"$tool\" >/dev/null 2>&1; then\n"
	    "\t\techo \"$me: '$tool' is not installed: this scene needs "
	    "Radiance (oconv, rtrace, rcalc, xform) on PATH\" >&2\n"
	    "\t\texit 1\n\tfi\ndone\n");
	tr_textw_printf(w, "case $0 in */*) cd \"${0%%/*}\" || exit 1 ;; esac\n"
	    "if [ -n \"${RAYPATH:-}\" ]; then RAYPATH=.:$RAYPATH; export "
	    "RAYPATH; fi\n");
	tr_textw_printf(w, "opts=${RTRACE_OPTS:--ab 7 -ad 1500 -as 100 -aa 0.1 "
	    "-ar 200 "
	    "-dt 0 -ds 0}\n");
	tr_textw_printf(w, "base=%s\nmodels='%s'\nnsensor=%zu\n", sc->base,
	    list, NSENSOR);
	tr_textw_printf(w, "for m in $models; do\n"
	    "\techo \"$me: $m\" >&2\n"
	    "\tif ! oconv %s %s \"$base-product-$m.rad\" >\"$base-$m.oct\"; "
	    "then\n"
	    "\t\techo \"$me: oconv failed for model '$m'\" >&2\n"
	    "\t\texit 1\n\tfi\n"
	    "\tsed '/^#/d' %s | rtrace -h -I $opts \"$base-$m.oct\" |\n"
	    "\t    rcalc -e '$1=179*(.265*$1+.670*$2+.065*$3)' "
	    ">\"$base-$m.lux\"\n"
	    "\tif [ \"$(wc -l <\"$base-$m.lux\")\" -ne \"$nsensor\" ]; then\n"
	    "\t\techo \"$me: rtrace failed for model '$m'\" >&2\n"
	    "\t\texit 1\n\tfi\n"
	    "done\n", sc->sky, sc->room, sc->pts);
	tr_textw_printf(w, "files=\nfor m in $models; do files=\"$files "
	    "$base-$m.lux\"; "
	    "done\n");
	tr_textw_printf(w, "echo \"illuminance (lux): %s@%d%s%s%s, %d March "
	    "%s:00 solar time, Ottawa\"\n", sc->ctx->slug, sc->ctx->version,
	    tr_export__variant_name(sc->ctx->flags) != NULL ? " (variant " :
	    "", tr_export__variant_name(sc->ctx->flags) != NULL ?
	    tr_export__variant_name(sc->ctx->flags) : "",
	    tr_export__variant_name(sc->ctx->flags) != NULL ? ": the -1/+1 "
	    "sigma materials)" : "", SKY_DAY, fx(SKY_SOLAR_HOUR, 0).s);
	tr_textw_printf(w, "# shellcheck disable=SC2086\npaste $files | awk -v "
	    "models=\"$models\" '\nBEGIN {\n");
	for (i = 0; i < NSENSOR; i++)
		tr_textw_printf(w, "\tlabel[%zu] = \"%s\"; pos[%zu] = \"%s %s "
		    "%s\"\n", i + 1,
		    sensors[i].label, i + 1, fx(sensors[i].p[0], 4).s,
		    fx(sensors[i].p[1], 4).s, fx(sensors[i].p[2], 4).s);
	tr_textw_printf(w, "\tn = split(models, m, \" \")\n"
	    "\tprintf \"%%-7s %%-18s\", \"sensor\", \"x y z (m)\"\n"
	    "\tfor (i = 1; i <= n; i++) printf \" %%14s\", m[i]\n"
	    "\tprintf \"\\n\"\n}\n"
	    "{\n\tprintf \"%%-7s %%-18s\", label[NR], pos[NR]\n"
	    "\tfor (i = 1; i <= NF; i++) printf \" %%14.0f\", $i\n"
	    "\tprintf \"\\n\"\n}'\n");
}

/* Copy the files of one model's export into out, renamed from base to
 * base-scene, with every name they mention renamed the same way. */
static int
add_renamed(struct scene *sc, size_t k, struct tr_export_out *out,
    struct tr_err *err)
{
	const struct tr_export_out *mo = sc->mout[k];
	char plain[170];
	size_t i, j, f;
	int rc = 0;

	tr_export_basename(sc->ctx, plain, sizeof(plain));
	for (f = 0; f < mo->n && rc == 0; f++) {
		const struct tr_export_file *src = &mo->file[f];
		const char *t = src->data.data ? (const char *)src->data.data :
		    "";
		size_t n = src->data.len, pl = strlen(plain);
		char name[200];
		struct tr_buf *b;

		if (strncmp(src->name, plain, pl) != 0)
			return tr_err_set(err, TR_EUSAGE, "scene: '%s' does not "
			    ""
			    "start with '%s'", src->name, plain);
		snprintf(name, sizeof(name), "%s%s", sc->base, src->name + pl);
		if (f == 0)
			snprintf(sc->material[k], sizeof(sc->material[k]), "%s",
			    name);
		if ((rc = tr_export_out_add(out, name, src->media_type, &b,
		    err)) < 0)
			return rc;
		for (i = 0; i < n && rc == 0;) {
			size_t hit = 0, hl = 0;

			for (j = 0; j < mo->n; j++) {
				size_t l = strlen(mo->file[j].name);

				if (l <= n - i && memcmp(t + i,
				    mo->file[j].name, l) == 0) {
					hit = j + 1;
					hl = l;
					break;
				}
			}
			if (hit) {
				if ((rc = tr_buf_puts(b, sc->base, err)) == 0)
					rc = tr_buf_add(b, t + i + pl, hl - pl,
					    err);
				i += hl;
			} else {
				rc = tr_buf_add(b, t + i, 1, err);
				i++;
			}
		}
	}
	return rc;
}

/* Add one scene file, written by fn. */
static int
add_file(struct scene *sc, struct tr_export_out *out, const char *name,
    void (*fn)(struct tr_textw *, const struct scene *), struct tr_err *err)
{
	struct tr_textw w;
	int rc;

	if ((rc = tr_export_out_add(out, name, "text/plain", &w.b, err)) < 0)
		return rc;
	tr_textw_init(&w, w.b, err);
	fn(&w, sc);
	return w.rc;
}

int
tr_export__scene(const struct tr_export_ctx *ctx, struct tr_export_out *out,
    struct tr_err *err)
{
	struct scene sc;
	char plain[150], name[220], why[2048];
	size_t k, nhave = 0, wl = 0;
	int rc = 0;

	memset(&sc, 0, sizeof(sc));
	sc.ctx = ctx;
	if ((sc.fmt = tr_export_format_find("scene")) == NULL)
		return tr_err_set(err, TR_EUSAGE, "format 'scene' is not in "
		    "the table");
	tr_export_basename(ctx, plain, sizeof(plain));
	snprintf(sc.base, sizeof(sc.base), "%s-scene", plain);
	snprintf(sc.room, sizeof(sc.room), "%s-room.rad", sc.base);
	snprintf(sc.sky, sizeof(sc.sky), "%s-sky.rad", sc.base);
	snprintf(sc.pts, sizeof(sc.pts), "%s-sensors.pts", sc.base);
	snprintf(sc.run, sizeof(sc.run), "%s-run.sh", sc.base);
	sun_position(SKY_MONTH, SKY_DAY, SKY_SOLAR_HOUR, SITE_LAT_DEG,
	    SITE_LON_DEG, SITE_MER_DEG, &sc.sun);
	why[0] = '\0';

	/* Every model through its own writer. */
	for (k = 0; k < NMODEL; k++) {
		const struct tr_export_format *f = tr_export_format_find(
		    models[k].format);
		struct tr_err e = TR_ERR_INIT;

		if (f == NULL) {
			snprintf(sc.why[k], sizeof(sc.why[k]), "format '%s' is "
			    "not in the table", models[k].format);
			continue;
		}
		if ((sc.mtmp[k] = malloc(sizeof(*sc.mtmp[k]))) == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
		rc = tr_export__other(ctx, f, sc.mtmp[k], &sc.mout[k], &e);
		if (rc == TR_ENOMEM) {
			rc = tr_err_set(err, TR_ENOMEM, "%s", e.msg);
			goto done;
		}
		if (rc < 0) {
			snprintf(sc.why[k], sizeof(sc.why[k]), "%s", e.msg);
			if (wl < sizeof(why))
				wl += (size_t)snprintf(why + wl, sizeof(why) -
				    wl, "%s%s: %s", wl ? "; " : "",
				    models[k].format, e.msg);
			rc = 0;
			continue;
		}
		sc.have[k] = 1;
		nhave++;
	}
	if (nhave == 0) {
		rc = tr_err_set(err, TR_ENOTFOUND, "scene needs at least one "
		    "material export of the product: %s", why);
		goto done;
	}
	if ((rc = add_file(&sc, out, sc.room, write_room, err)) < 0 ||
	    (rc = add_file(&sc, out, sc.sky, write_sky, err)) < 0 ||
	    (rc = add_file(&sc, out, sc.pts, write_sensors, err)) < 0)
		goto done;
	for (k = 0; k < NMODEL; k++) {
		struct tr_textw w;

		if (!sc.have[k])
			continue;
		if ((rc = add_renamed(&sc, k, out, err)) < 0)
			goto done;
		snprintf(name, sizeof(name), "%s-product-%s.rad", sc.base,
		    models[k].name);
		if ((rc = tr_export_out_add(out, name, "text/plain", &w.b,
		    err)) < 0)
			goto done;
		tr_textw_init(&w, w.b, err);
		write_product(&w, &sc, k);
		if ((rc = w.rc) < 0)
			goto done;
	}
	if ((rc = add_file(&sc, out, sc.run, write_run, err)) < 0)
		goto done;
done:
	for (k = 0; k < NMODEL; k++) {
		if (sc.mtmp[k] != NULL)
			tr_export_out_release(sc.mtmp[k]);
		free(sc.mtmp[k]);
	}
	return rc;
}
