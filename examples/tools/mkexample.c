/* mkexample.c - write synthetic submissions: the example product that is
 * committed under examples/lumen-sandwich-70, and large BTDF sets for the
 * benchmarks.
 *
 *	mkexample example OUTDIR
 *	mkexample large OUTDIR NFILES NSAMPLES
 *	mkexample klems OUTDIR NFILES NSAMPLES
 *
 * The example is a translucent sandwich panel modelled on the panel of
 * the validation study (Reinhart and Andersen 2006): an almost ideal
 * diffuser in transmission whose goniophotometer transmittance reads low
 * at high incidence, a diffuse + specular reflector, and an integrating-
 * sphere transmittance curve.  OUTDIR/README.md says what every file is.
 *
 * Output is deterministic: a private PRNG (splitmix64) with fixed seeds,
 * one stream per file, and numbers printed by printf in the "C" locale
 * (this program never calls setlocale).  Stand-alone: it does not link
 * libtransreg, so it only needs libc and libm. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#define PI		3.14159265358979323846
#define D2R		(PI / 180.0)
#define PATH_CAP	4096
#define SEED		UINT64_C(0x7472616e73726567)	/* "transreg" */

#define MAX_LARGE_FILES		4096	/* TR_MAX_INCIDENCES */
#define MAX_LARGE_SAMPLES	200000	/* TR_MAX_SAMPLES */

/* The product. */
#define MFR_SLUG	"lumen-panels"
#define MFR_NAME	"Lumen Panels AG"
#define MFR_CONTACT	"lab@lumen-panels.example"
#define PROD_SLUG	"lumen-sandwich-70"
#define PROD_NAME	"Lumen Sandwich 70 (synthetic)"
#define PROD_TYPE	"translucent-panel"
#define THICKNESS_MM	70

/* Integrating-sphere transmittance at 0, 5, ..., 75 degrees. */
#define N_SPHERE	16
static const double sphere_T[N_SPHERE] = {
	0.240, 0.238, 0.235, 0.229, 0.222, 0.213, 0.203, 0.192,
	0.180, 0.167, 0.154, 0.140, 0.127, 0.114, 0.101, 0.085
};
#define SPHERE_REL_UNC	0.05

/* Reflection model. */
#define RD		0.21		/* diffuse reflectance */
#define RS		0.08		/* specular, within the cone */
#define LOBE_SIGMA_DEG	4.0
#define LOBE_CONE_DEG	15.0
#define BRDF_NOISE	0.03
#define BRDF_SUB	8		/* sub-points per sector side */

/* Transmission model. */
#define BTDF_SHAPE	0.05		/* x (cos theta_out - 2/3) */
#define BTDF_NOISE	0.04
#define RIPPLE_BELOW	0.04		/* sr^-1: BTDF where ripple shows */
#define RIPPLE_AMP	0.05

/* BTDF incidences of the example: theta_in on the C0 and C90 planes. */
static const double btdf_theta_in[] = { 15, 20, 30, 40, 45, 60, 75 };
#define N_BTDF_THETA	(sizeof(btdf_theta_in) / sizeof(btdf_theta_in[0]))

/* BRDF incidences of the example (registry convention). */
static const double brdf_inc[][2] = {
	{ 0, 0 }, { 20, 0 }, { 40, 0 }, { 60, 0 },
	{ 20, 90 }, { 40, 90 }, { 60, 90 }
};
#define N_BRDF_INC	(sizeof(brdf_inc) / sizeof(brdf_inc[0]))

/* A file being written: path.tmp, renamed to path when closed. */
struct out {
	FILE	*fp;
	char	 path[PATH_CAP];
	char	 tmp[PATH_CAP];
};

struct rng {
	uint64_t	s;
};

/* Provenance of one measurement, as written into the manifest. */
struct prov {
	const char	*lab;
	const char	*instrument;
	const char	*method;
	const char	*operator_name;
	const char	*measured_on;
	const char	*sample_id;
	const char	*sample_size;
	double		 illuminated_diameter_mm;
	double		 detector_solid_angle_sr;	/* < 0: omitted */
	double		 relative_uncertainty;
	double		 detection_limit;		/* < 0: omitted */
	const char	*orientation;
	const char	*notes;
};

static const char *progname = "mkexample";

static _Noreturn void	die(const char *fmt, ...)
	    __attribute__((format(printf, 1, 2)));
static void		out_printf(struct out *o, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));

static _Noreturn void
die(const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s: ", progname);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(1);
}

static void
usage(void)
{
	fprintf(stderr,
	    "usage: %s example OUTDIR\n"
	    "       %s large OUTDIR NFILES NSAMPLES\n"
	    "       %s klems OUTDIR NFILES NSAMPLES\n", progname, progname,
	    progname);
	exit(2);
}

/* splitmix64 (Steele, Lea and Flood 2014): small, fast, good enough. */
static uint64_t
rng_next(struct rng *r)
{
	uint64_t z;

	r->s += UINT64_C(0x9e3779b97f4a7c15);
	z = r->s;
	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	return z ^ (z >> 31);
}

static void
rng_seed(struct rng *r, uint64_t stream)
{
	r->s = SEED ^ (stream * UINT64_C(0xd1b54a32d192ed03));
	(void)rng_next(r);
}

/* Uniform in [-1, 1). */
static double
rng_sym(struct rng *r)
{
	double u = (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);

	return 2.0 * u - 1.0;
}

static void
join(char *buf, size_t cap, const char *dir, const char *name)
{
	int n = snprintf(buf, cap, "%s/%s", dir, name);

	if (n < 0 || (size_t)n >= cap)
		die("'%s/%s': path too long", dir, name);
}

/* mkdir -p for a directory path. */
static void
mkdirs(const char *path)
{
	char buf[PATH_CAP];
	size_t i, len = strlen(path);

	if (len == 0 || len >= sizeof(buf))
		die("'%s': bad directory name", path);
	memcpy(buf, path, len + 1);
	for (i = 1; i <= len; i++) {
		if (buf[i] != '/' && buf[i] != '\0')
			continue;
		buf[i] = '\0';
		if (mkdir(buf, 0777) < 0 && errno != EEXIST)
			die("'%s': cannot create directory: %s", buf,
			    strerror(errno));
		if (i < len)
			buf[i] = '/';
	}
}

static void
out_open(struct out *o, const char *dir, const char *name)
{
	int n;

	join(o->path, sizeof(o->path), dir, name);
	n = snprintf(o->tmp, sizeof(o->tmp), "%s.tmp", o->path);
	if (n < 0 || (size_t)n >= sizeof(o->tmp))
		die("'%s': path too long", o->path);
	if ((o->fp = fopen(o->tmp, "w")) == NULL)
		die("'%s': cannot create file: %s", o->tmp, strerror(errno));
}

static void
out_printf(struct out *o, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vfprintf(o->fp, fmt, ap);
	va_end(ap);
}

static void
out_close(struct out *o)
{
	int bad = ferror(o->fp);

	if (fclose(o->fp) != 0 || bad)
		die("'%s': write error: %s", o->tmp, strerror(errno));
	o->fp = NULL;
	if (rename(o->tmp, o->path) < 0)
		die("'%s': cannot rename to '%s': %s", o->tmp, o->path,
		    strerror(errno));
}

/* Write s as a JSON string, quoted and escaped. */
static void
json_str(struct out *o, const char *s)
{
	const unsigned char *p;

	fputc('"', o->fp);
	for (p = (const unsigned char *)s; *p != '\0'; p++) {
		switch (*p) {
		case '"':	fputs("\\\"", o->fp); break;
		case '\\':	fputs("\\\\", o->fp); break;
		case '\b':	fputs("\\b", o->fp); break;
		case '\f':	fputs("\\f", o->fp); break;
		case '\n':	fputs("\\n", o->fp); break;
		case '\r':	fputs("\\r", o->fp); break;
		case '\t':	fputs("\\t", o->fp); break;
		default:
			if (*p < 0x20)
				fprintf(o->fp, "\\u%04x", (unsigned)*p);
			else
				fputc(*p, o->fp);
		}
	}
	fputc('"', o->fp);
}

/* "key": "value" at the given indent, with a trailing comma unless last. */
static void
json_kv_str(struct out *o, int indent, const char *key, const char *val,
    int last)
{
	out_printf(o, "%*s", indent, "");
	json_str(o, key);
	fputs(": ", o->fp);
	json_str(o, val);
	fputs(last ? "\n" : ",\n", o->fp);
}

static void
json_kv_num(struct out *o, int indent, const char *key, double val,
    int last)
{
	out_printf(o, "%*s", indent, "");
	json_str(o, key);
	out_printf(o, ": %.6g%s\n", val, last ? "" : ",");
}

static void
json_prov(struct out *o, int indent, const struct prov *p)
{
	int in = indent + 2;

	out_printf(o, "%*s\"provenance\": {\n", indent, "");
	json_kv_str(o, in, "lab", p->lab, 0);
	json_kv_str(o, in, "instrument", p->instrument, 0);
	json_kv_str(o, in, "method", p->method, 0);
	json_kv_str(o, in, "operator", p->operator_name, 0);
	json_kv_str(o, in, "measured_on", p->measured_on, 0);
	json_kv_str(o, in, "sample_id", p->sample_id, 0);
	json_kv_str(o, in, "sample_size", p->sample_size, 0);
	json_kv_num(o, in, "illuminated_diameter_mm",
	    p->illuminated_diameter_mm, 0);
	if (p->detector_solid_angle_sr >= 0)
		json_kv_num(o, in, "detector_solid_angle_sr",
		    p->detector_solid_angle_sr, 0);
	json_kv_num(o, in, "relative_uncertainty", p->relative_uncertainty, 0);
	if (p->detection_limit >= 0)
		json_kv_num(o, in, "detection_limit", p->detection_limit, 0);
	json_kv_str(o, in, "orientation", p->orientation, 0);
	json_kv_str(o, in, "notes", p->notes, 1);
	out_printf(o, "%*s}\n", indent, "");
}

/* The manufacturer and product objects, shared by both modes. */
static void
json_head(struct out *o, const char *slug, const char *name,
    const char *description)
{
	fputs("{\n", o->fp);
	json_kv_str(o, 2, "format", "transreg-submission/1", 0);
	fputs("  \"manufacturer\": {\n", o->fp);
	json_kv_str(o, 4, "slug", MFR_SLUG, 0);
	json_kv_str(o, 4, "name", MFR_NAME, 0);
	json_kv_str(o, 4, "contact", MFR_CONTACT, 1);
	fputs("  },\n", o->fp);
	fputs("  \"product\": {\n", o->fp);
	json_kv_str(o, 4, "slug", slug, 0);
	json_kv_str(o, 4, "name", name, 0);
	json_kv_str(o, 4, "type", PROD_TYPE, 0);
	json_kv_num(o, 4, "thickness_mm", THICKNESS_MM, 0);
	json_kv_str(o, 4, "description", description, 1);
	fputs("  },\n", o->fp);
}

static void
json_files(struct out *o, int indent, char names[][32], size_t n)
{
	size_t i;

	out_printf(o, "%*s\"files\": [\n", indent, "");
	for (i = 0; i < n; i++) {
		out_printf(o, "%*s", indent + 2, "");
		json_str(o, names[i]);
		fputs(i + 1 < n ? ",\n" : "\n", o->fp);
	}
	out_printf(o, "%*s],\n", indent, "");
}

/* Sphere transmittance at theta_deg: linear between the 5-degree points,
 * then linear from 75 degrees down to 0 at 90. */
static double
sphere_at(double theta_deg)
{
	double x = theta_deg / 5.0;
	int k = (int)floor(x);

	if (k < 0)
		return sphere_T[0];
	if (k >= N_SPHERE - 1) {
		if (theta_deg >= 90.0)
			return 0.0;
		return sphere_T[N_SPHERE - 1] * (90.0 - theta_deg) / 15.0;
	}
	return sphere_T[k] + (x - k) * (sphere_T[k + 1] - sphere_T[k]);
}

/* Goniophotometer / sphere ratio: 0.93 at normal incidence, 0.75 at 75
 * degrees.  With 15 % (gonio) and 5 % (sphere) error bars the intervals
 * overlap while g > 0.95 / 1.15 = 0.826, i.e. below about 55 degrees
 * (g(45) = 0.856), and part from 60 degrees on (g(60) = 0.808). */
static double
gonio_ratio(double theta_in_deg)
{
	return 0.93 - 0.18 * pow(theta_in_deg / 75.0, 1.75);
}

/* Hemispherical transmittance the goniophotometer reports. */
static double
gonio_T(double theta_in_deg)
{
	return sphere_at(theta_in_deg) * gonio_ratio(theta_in_deg);
}

/* One BTDF sample: near-Lambertian, a zero-mean shape term, the 6-fold
 * ripple of the instrument's screen positions (in the file's azimuth)
 * when the signal is weak, and uniform noise. */
static double
btdf_sample(double tg, int ripple, double theta_out_deg,
    double phi_file_deg, struct rng *r)
{
	double v;

	v = tg / PI * (1.0 + BTDF_SHAPE * (cos(theta_out_deg * D2R) -
	    2.0 / 3.0));
	if (ripple) {
		double ramp = theta_out_deg < 20.0 ? theta_out_deg / 20.0 : 1.0;

		v *= 1.0 + RIPPLE_AMP * ramp * cos(6.0 * phi_file_deg * D2R);
	}
	return v * (1.0 + BTDF_NOISE * rng_sym(r));
}

/* Write one PAB-Opto transmission file.  Registry theta_out values are
 * written as file theta 180 - theta_out; azimuths are the file's.  Angles
 * get prec decimals. */
static void
write_pab(const char *dir, const char *name, const char *sample_name,
    double theta_in, double phi_in, const double *theta_out,
    const double *phi_out, size_t n, uint64_t stream, int prec)
{
	struct out o;
	struct rng r;
	double tg = gonio_T(theta_in);
	int ripple = tg / PI < RIPPLE_BELOW;
	char line[128];
	size_t i;
	int k;

	rng_seed(&r, stream);
	out_open(&o, dir, name);
	out_printf(&o, "#sample_name \"%s\"\n", sample_name);
	out_printf(&o, "#comment synthetic data written by mkexample\n");
	out_printf(&o, "#format: theta phi BSDF\n");
	out_printf(&o, "#intheta %g\n", theta_in);
	out_printf(&o, "#inphi %g\n", phi_in);
	out_printf(&o, "#upphi 0\n");
	out_printf(&o, "#colorimetry: CIE-Y\n");
	out_printf(&o, "#datapoints_in_file: %zu\n", n);
	for (i = 0; i < n; i++) {
		double v = btdf_sample(tg, ripple, theta_out[i], phi_out[i],
		    &r);

		k = snprintf(line, sizeof(line), "%.*f %.*f %.6f\n", prec,
		    180.0 - theta_out[i], prec, phi_out[i], v);
		if (k < 0 || (size_t)k >= sizeof(line))
			die("'%s': line too long", o.path);
		fputs(line, o.fp);
	}
	out_close(&o);
}

/* The example's outgoing grid: theta_out 0..85 step 5 by phi 0..345 step
 * 15, the pole once.  Returns the number of directions (409). */
static size_t
example_grid(double *theta, double *phi)
{
	size_t n = 0;
	int t, p;

	theta[n] = 0.0;
	phi[n++] = 0.0;
	for (t = 5; t <= 85; t += 5)
		for (p = 0; p < 360; p += 15) {
			theta[n] = t;
			phi[n++] = p;
		}
	return n;
}

static void
example_btdf(const char *outdir, char names[][32], size_t *n_names)
{
	double theta[409], phi[409];
	char dir[PATH_CAP];
	size_t n = example_grid(theta, phi), i, nf = 0;
	int plane;

	join(dir, sizeof(dir), outdir, "btdf");
	mkdirs(dir);
	snprintf(names[nf], 32, "btdf/t00-c0.txt");
	write_pab(dir, names[nf] + 5, PROD_NAME, 0, 0, theta, phi, n, nf, 1);
	nf++;
	for (plane = 0; plane <= 90; plane += 90)
		for (i = 0; i < N_BTDF_THETA; i++) {
			snprintf(names[nf], 32, "btdf/t%02d-c%d.txt",
			    (int)btdf_theta_in[i], plane);
			write_pab(dir, names[nf] + 5, PROD_NAME,
			    btdf_theta_in[i], plane, theta, phi, n, nf, 1);
			nf++;
		}
	*n_names = nf;
}

/* Unit vector for (theta, phi) in degrees. */
static void
dirvec(double theta_deg, double phi_deg, double v[3])
{
	double t = theta_deg * D2R, p = phi_deg * D2R;

	v[0] = sin(t) * cos(p);
	v[1] = sin(t) * sin(p);
	v[2] = cos(t);
}

/* Angle between unit vectors, in degrees (atan2: exact near 0). */
static double
angle_deg(const double a[3], const double b[3])
{
	double c[3], s, d;

	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
	s = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
	d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
	return atan2(s, d) / D2R;
}

/* Projected solid angle of a sector, degrees in. */
static double
sector_lambda(double t1, double t2, double p1, double p2)
{
	double c1 = cos(t1 * D2R), c2 = cos(t2 * D2R);

	return (p2 - p1) * D2R / 2.0 * (c1 * c1 - c2 * c2);
}

/* Unnormalised specular lobe: a Gaussian in the angle from the mirror
 * direction, cut at the cone. */
static double
lobe(double gamma_deg)
{
	if (gamma_deg > LOBE_CONE_DEG)
		return 0.0;
	return exp(-gamma_deg * gamma_deg /
	    (2.0 * LOBE_SIGMA_DEG * LOBE_SIGMA_DEG));
}

#define BRDF_NT	18		/* 5-degree bands, 0..90 */
#define BRDF_NP	24		/* 15-degree sectors */

static void
example_brdf(const char *outdir)
{
	static double avg[BRDF_NT][BRDF_NP];
	char dir[PATH_CAP];
	struct out o;
	size_t k;
	int bt, bp, i, j;

	join(dir, sizeof(dir), outdir, "brdf");
	mkdirs(dir);
	out_open(&o, dir, "grid.csv");
	out_printf(&o,
	    "# Sector-grid BRDF, front side: synthetic data written by "
	    "mkexample.\n"
	    "# Angles in the registry convention (docs/conventions.md), "
	    "degrees.\n"
	    "# bsdf = BRDF averaged over the sector with projected-solid-"
	    "angle weighting, sr^-1.\n"
	    "# Sectors: 5 deg in theta by 15 deg in phi over the whole "
	    "hemisphere.\n"
	    "theta_in_deg,phi_in_deg,theta_lo_deg,theta_hi_deg,"
	    "phi_lo_deg,phi_hi_deg,bsdf\n");
	for (k = 0; k < N_BRDF_INC; k++) {
		double ti = brdf_inc[k][0], pi = brdf_inc[k][1];
		double m[3], sum = 0.0, scale;
		struct rng r;

		rng_seed(&r, 1000 + k);
		dirvec(ti, pi + 180.0, m);
		for (bt = 0; bt < BRDF_NT; bt++)
			for (bp = 0; bp < BRDF_NP; bp++) {
				double t1 = 5.0 * bt, p1 = 15.0 * bp;
				double fs = 0.0, ws = 0.0;

				for (i = 0; i < BRDF_SUB; i++)
					for (j = 0; j < BRDF_SUB; j++) {
						double ta = t1 + 5.0 * i /
						    BRDF_SUB;
						double tb = t1 + 5.0 *
						    (i + 1) / BRDF_SUB;
						double pa = p1 + 15.0 * j /
						    BRDF_SUB;
						double pb = p1 + 15.0 *
						    (j + 1) / BRDF_SUB;
						double v[3], w;

						dirvec((ta + tb) / 2.0,
						    (pa + pb) / 2.0, v);
						w = sector_lambda(ta, tb, pa,
						    pb);
						fs += w * lobe(angle_deg(v, m));
						ws += w;
					}
				avg[bt][bp] = fs / ws;
				sum += avg[bt][bp] * sector_lambda(t1,
				    t1 + 5.0, p1, p1 + 15.0);
			}
		scale = RS / sum;
		out_printf(&o, "# incidence theta_in %g phi_in %g\n", ti, pi);
		for (bt = 0; bt < BRDF_NT; bt++)
			for (bp = 0; bp < BRDF_NP; bp++) {
				double f = RD / PI + scale * avg[bt][bp];

				f *= 1.0 + BRDF_NOISE * rng_sym(&r);
				out_printf(&o, "%g,%g,%d,%d,%d,%d,%.6f\n",
				    ti, pi, 5 * bt, 5 * (bt + 1), 15 * bp,
				    15 * (bp + 1), f);
			}
	}
	out_close(&o);
}

static void
example_sphere(const char *outdir)
{
	struct out o;
	int k;

	out_open(&o, outdir, "sphere.csv");
	out_printf(&o,
	    "# Directional-hemispherical transmittance, front side, "
	    "integrating sphere.\n"
	    "# Synthetic data written by mkexample.\n"
	    "# theta_deg: angle of incidence from the front normal; "
	    "value: transmittance;\n"
	    "# uncertainty: absolute, %g x value.\n"
	    "theta_deg,value,uncertainty\n", SPHERE_REL_UNC);
	for (k = 0; k < N_SPHERE; k++)
		out_printf(&o, "%d,%.3f,%.5f\n", 5 * k, sphere_T[k],
		    SPHERE_REL_UNC * sphere_T[k]);
	out_close(&o);
}

static const struct prov btdf_prov = {
	"Synthetic Goniophotometry Lab",
	"video-goniophotometer (CCD camera, projection screen)",
	"BTDF from calibrated screen luminance images, averaged on a "
	    "5 x 15 degree grid; six screen positions per hemisphere",
	"A. Example",
	"2005-03-01",
	"LS70-S01",
	"300 x 300 mm",
	280,
	0.016,
	0.15,
	0.015,
	"front = exterior face; up = panel top edge",
	"synthetic; file azimuths are the instrument's (#upphi 0: the "
	    "C0 plane contains the panel's up direction); values below "
	    "0.04 sr^-1 show a faint 6-fold ripple from the screen "
	    "positions"
};

static const struct prov brdf_prov = {
	"Synthetic Goniophotometry Lab",
	"video-goniophotometer (CCD camera, projection screen)",
	"BRDF from calibrated screen luminance images, averaged over "
	    "5 x 15 degree sectors (projected-solid-angle weighted)",
	"A. Example",
	"2005-03-02",
	"LS70-S01",
	"300 x 300 mm",
	150,
	0.016,
	0.10,
	0.015,
	"front = exterior face; up = panel top edge",
	"synthetic; diffuse reflectance 0.21 plus a specular lobe of 0.08 "
	    "within 15 degrees of the mirror direction"
};

static const struct prov sphere_prov = {
	"Synthetic Photometry Lab",
	"integrating sphere 0.65 m, PTFE",
	"directional-hemispherical transmittance, V(lambda)-corrected "
	    "detector, incidence 0 to 75 degrees in 5-degree steps",
	"B. Example",
	"2005-05-10",
	"LS70-S02",
	"600 x 600 mm",
	500,
	-1,
	0.05,
	-1,
	"front = exterior face, lit",
	"synthetic; exit port 100 mm"
};

static void
example_manifest(const char *outdir, char names[][32], size_t n_names)
{
	struct out o;

	out_open(&o, outdir, "manifest.json");
	json_head(&o, PROD_SLUG, PROD_NAME,
	    "Translucent sandwich panel, 70 mm: two glass-fibre reinforced "
	    "polyester face sheets around a white glass-fibre core; "
	    "diffusing in transmission");
	json_kv_str(&o, 2, "note",
	    "Synthetic example data, modelled on the translucent panel of "
	    "Reinhart and Andersen (2006); not a real product", 0);
	fputs("  \"surface\": {\n", o.fp);
	json_kv_num(&o, 4, "diffuse_reflectance", RD, 0);
	json_kv_num(&o, 4, "specular_reflectance", RS, 1);
	fputs("  },\n", o.fp);
	fputs("  \"measurements\": [\n", o.fp);

	fputs("    {\n", o.fp);
	json_kv_str(&o, 6, "kind", "btdf", 0);
	json_kv_str(&o, 6, "side", "front", 0);
	json_kv_str(&o, 6, "format", "pab-opto", 0);
	json_files(&o, 6, names, n_names);
	json_prov(&o, 6, &btdf_prov);
	fputs("    },\n", o.fp);

	fputs("    {\n", o.fp);
	json_kv_str(&o, 6, "kind", "brdf", 0);
	json_kv_str(&o, 6, "side", "front", 0);
	json_kv_str(&o, 6, "format", "sector-grid", 0);
	json_kv_str(&o, 6, "file", "brdf/grid.csv", 0);
	json_prov(&o, 6, &brdf_prov);
	fputs("    },\n", o.fp);

	fputs("    {\n", o.fp);
	json_kv_str(&o, 6, "kind", "sphere-transmittance", 0);
	json_kv_str(&o, 6, "side", "front", 0);
	json_kv_str(&o, 6, "format", "csv", 0);
	json_kv_str(&o, 6, "file", "sphere.csv", 0);
	json_prov(&o, 6, &sphere_prov);
	fputs("    }\n", o.fp);

	fputs("  ]\n}\n", o.fp);
	out_close(&o);
}

static void
example_readme(const char *outdir)
{
	struct out o;
	size_t i;

	out_open(&o, outdir, "README.md");
	out_printf(&o,
"# %s\n"
"\n"
"**Synthetic data.**  Everything here was written by\n"
"`examples/tools/mkexample.c` (`mkexample example DIR`); `make examples`\n"
"regenerates it and fails if the committed copy differs.  The product is\n"
"fictional.  It is modelled on the translucent sandwich panel of the\n"
"validation study by Reinhart and Andersen (Energy and Buildings 38,\n"
"2006): glass-fibre reinforced polyester face sheets around a white\n"
"glass-fibre core, an almost ideal diffuser in transmission.  The\n"
"numbers follow that study's findings, not its measurements.\n"
"\n"
"Manufacturer `%s` (%s), product `%s`,\n"
"type `%s`, %d mm.\n"
"\n"
"## Files\n"
"\n"
"| file | what it is |\n"
"|---|---|\n"
"| `manifest.json` | the submission: manufacturer, product, surface "
"reflectances, the three measurement sets and their provenance |\n"
"| `btdf/t*-c*.txt` | front BTDF, PAB-Opto text files, one per incident "
"direction (15) |\n"
"| `brdf/grid.csv` | front BRDF, sector grid, 7 incident directions |\n"
"| `sphere.csv` | integrating-sphere transmittance, 0..75 degrees |\n"
"\n",
	    PROD_NAME, MFR_SLUG, MFR_NAME, PROD_SLUG, PROD_TYPE,
	    THICKNESS_MM);
	out_printf(&o,
"## Sphere curve (`sphere.csv`)\n"
"\n"
"Directional-hemispherical transmittance T(theta) at incidence 0, 5, ...,\n"
"75 degrees, falling from 0.240 at normal incidence to 0.085 at 75 degrees\n"
"(T(45) = 0.167).  The uncertainty column is absolute, 5 %% of the value.\n"
"\n"
"## BTDF (`btdf/`)\n"
"\n"
"PAB-Opto files, `#format: theta phi BSDF`, `#colorimetry: CIE-Y`,\n"
"`#upphi 0`.  `tNN-cP.txt` holds incidence theta_in = NN degrees on the\n"
"instrument's C-plane P (`#inphi` P): theta_in 0, and 15, 20, 30, 40, 45,\n"
"60, 75 on C0 and C90.  Light falls on the file's front (theta_in < 90);\n"
"the transmitted samples are at file theta 180 - theta_out for\n"
"theta_out = 0, 5, ..., 85 degrees by phi = 0, 15, ..., 345 (the pole\n"
"once): 409 samples per file.  File azimuths are the instrument's: with\n"
"`#upphi 0` the registry adds 90 degrees (docs/conventions.md), so C0 becomes\n"
"phi_in = 90 and C90 becomes phi_in = 180 in the registry.\n"
"\n"
"Model: an almost ideal diffuser whose hemispherical transmittance is\n"
"T_g(theta_in) = T_sphere(theta_in) g(theta_in) with\n"
"g(theta_in) = 0.93 - 0.18 (theta_in/75)^1.75\n"
"(0.93 at normal incidence, 0.75 at 75 degrees: the goniophotometer reads\n"
"low at high incidence).  With 15 %% and 5 %% error bars the goniophotometer\n"
"and sphere values overlap below 60 degrees and do not from 60 degrees "
"on.\n"
"BTDF = T_g/pi (1 + 0.05 (cos theta_out - 2/3)) (1 + uniform noise +-4 %%);\n"
"where T_g/pi < 0.04 sr^-1 (theta_in 60 and 75) a 6-fold azimuthal ripple\n"
"of +-5 %% (cos 6 phi, in the file's azimuth) is added, as the study saw\n"
"near the instrument's detection limit.\n"
"\n"
"| theta_in | T_sphere | g | T_g |\n"
"|---|---|---|---|\n"
"| 0 | %.3f | %.3f | %.4f |\n",
	    sphere_at(0), gonio_ratio(0), gonio_T(0));
	for (i = 0; i < N_BTDF_THETA; i++)
		out_printf(&o, "| %g | %.3f | %.3f | %.4f |\n",
		    btdf_theta_in[i], sphere_at(btdf_theta_in[i]),
		    gonio_ratio(btdf_theta_in[i]),
		    gonio_T(btdf_theta_in[i]));
	out_printf(&o,
"\n"
"## BRDF (`brdf/grid.csv`)\n"
"\n"
"Sector grid in the registry convention: 5-degree bands 0..90 by\n"
"15-degree sectors (432 sectors) at incidence 0, and 20, 40, 60 degrees on\n"
"phi_in 0 and 90.  Model: diffuse Rd/pi with Rd = 0.21, plus a Gaussian\n"
"lobe (sigma 4 degrees, cut at 15 degrees) around the mirror direction\n"
"(theta_in, phi_in + 180) that holds Rs = 0.08 of the incident flux,\n"
"sector-averaged by 8 x 8 sub-points weighted by projected solid angle,\n"
"times (1 + uniform noise +-3 %%).  Sum of bsdf x (dphi/2)(cos^2 theta_lo -\n"
"cos^2 theta_hi) over one incidence is about 0.29.\n");
	out_close(&o);
}

static void
cmd_example(const char *outdir)
{
	char names[1 + 2 * N_BTDF_THETA][32];
	size_t n_names;

	mkdirs(outdir);
	example_btdf(outdir, names, &n_names);
	example_brdf(outdir);
	example_sphere(outdir);
	example_manifest(outdir, names, n_names);
	example_readme(outdir);
}

static long
parse_count(const char *s, long min, long max, const char *what)
{
	char *end;
	long v;

	errno = 0;
	v = strtol(s, &end, 10);
	if (end == s || *end != '\0' || errno != 0 || v < min || v > max)
		die("%s '%s': expected an integer in %ld..%ld", what, s, min,
		    max);
	return v;
}

static const struct prov large_prov = {
	"Synthetic Goniophotometry Lab",
	"video-goniophotometer (CCD camera, projection screen)",
	"synthetic benchmark data",
	"A. Example",
	"2005-03-01",
	"BENCH-01",
	"300 x 300 mm",
	280,
	-1,
	0.15,
	0.015,
	"front = exterior face; up = panel top edge",
	"synthetic benchmark set written by mkexample large"
};

static void
cmd_large(const char *outdir, long nfiles, long nsamples)
{
	char (*names)[32];
	char dir[PATH_CAP];
	double *theta, *phi;
	size_t n = 0, nt, np, i, j;
	long k, nphi_in;
	double phi_step;
	struct out o;

	/* 1 + nt * np >= nsamples with np about 4 nt (similar steps). */
	nt = (size_t)ceil(sqrt((double)(nsamples - 1) / 4.0));
	if (nt < 1)
		nt = 1;
	np = ((size_t)nsamples - 1 + nt - 1) / nt;
	if (np < 1)
		np = 1;
	theta = malloc((1 + nt * np) * sizeof(*theta));
	phi = malloc((1 + nt * np) * sizeof(*phi));
	names = malloc((size_t)nfiles * sizeof(*names));
	if (theta == NULL || phi == NULL || names == NULL)
		die("out of memory");
	theta[n] = 0.0;
	phi[n++] = 0.0;
	for (i = 1; i <= nt; i++)
		for (j = 0; j < np; j++) {
			theta[n] = 90.0 * (double)i / (double)(nt + 1);
			phi[n++] = 360.0 * (double)j / (double)np;
		}

	/* Incidences: normal, then theta_in 5..85 on ever more planes. */
	nphi_in = (nfiles - 1 + 16) / 17;
	phi_step = nphi_in > 0 ? 360.0 / (double)nphi_in : 0.0;
	join(dir, sizeof(dir), outdir, "btdf");
	mkdirs(dir);
	for (k = 0; k < nfiles; k++) {
		double ti = 0.0, pi = 0.0;

		if (k > 0) {
			ti = 5.0 + 5.0 * (double)((k - 1) % 17);
			pi = phi_step * (double)((k - 1) / 17);
		}
		snprintf(names[k], 32, "btdf/b%04ld.txt", k);
		write_pab(dir, names[k] + 5, "Bench Panel (synthetic)", ti, pi,
		    theta, phi, n, 5000 + (uint64_t)k, 4);
	}

	out_open(&o, outdir, "manifest.json");
	json_head(&o, "bench-panel", "Bench Panel (synthetic)",
	    "Synthetic benchmark product: large BTDF files");
	json_kv_str(&o, 2, "note", "synthetic benchmark data", 0);
	fputs("  \"measurements\": [\n", o.fp);
	fputs("    {\n", o.fp);
	json_kv_str(&o, 6, "kind", "btdf", 0);
	json_kv_str(&o, 6, "side", "front", 0);
	json_kv_str(&o, 6, "format", "pab-opto", 0);
	json_files(&o, 6, names, (size_t)nfiles);
	json_prov(&o, 6, &large_prov);
	fputs("    }\n", o.fp);
	fputs("  ]\n}\n", o.fp);
	out_close(&o);

	free(names);
	free(phi);
	free(theta);
}

/* Incidence k of n for the flat Klems set (bench-klems's incidences):
 * n 15: the example's (theta_in 0, then 15, 20, 30, 40, 45, 60, 75 on
 * phi_in 90 and 180); n 145: the centres of the Klems Full patches; any
 * other n: spread over theta_in 0..75 on phi_in 0. */
static void
klems_incidence(long k, long n, double *th, double *ph)
{
	static const double ex_th[] = { 15, 20, 30, 40, 45, 60, 75 };
	static const struct { double theta; int n; } full[] = {
		{ 0, 1 }, { 10, 8 }, { 20, 16 }, { 30, 20 }, { 40, 24 },
		{ 50, 24 }, { 60, 24 }, { 70, 16 }, { 82.5, 12 }
	};
	long b, left = k;

	if (n == 15) {
		*th = k == 0 ? 0 : ex_th[(k - 1) % 7];
		*ph = k == 0 ? 0 : k <= 7 ? 90 : 180;
		return;
	}
	if (n == 145) {
		for (b = 0; b < 9 && left >= full[b].n; b++)
			left -= full[b].n;
		*th = full[b].theta;
		*ph = 360.0 * (double)left / (double)full[b].n;
		return;
	}
	*th = n > 1 ? 75.0 * (double)k / (double)(n - 1) : 0;
	*ph = 0;
}

/* mkexample klems: NFILES PAB-Opto BTDF files of a Lambertian
 * transmitter T = 0.2 (every value 0.2 / pi, so the Klems matrix built
 * from them has columns summing to exactly 0.2: the analytic case the
 * Klems-path benchmark checks), each with NSAMPLES outgoing directions on
 * a golden-angle spiral, uniform in solid angle over the transmission
 * hemisphere and turned by a different angle per file. */
static void
cmd_klems(const char *outdir, long nfiles, long nsamples)
{
	const double golden = PI * (3.0 - sqrt(5.0));
	char (*names)[32];
	char dir[PATH_CAP], line[128];
	struct out o;
	long k, j;
	int len;

	names = malloc((size_t)nfiles * sizeof(*names));
	if (names == NULL)
		die("out of memory");
	join(dir, sizeof(dir), outdir, "btdf");
	mkdirs(dir);
	for (k = 0; k < nfiles; k++) {
		double ti, pi, turn = 0.7 * (double)k;

		klems_incidence(k, nfiles, &ti, &pi);
		snprintf(names[k], 32, "btdf/k%04ld.txt", k);
		out_open(&o, dir, names[k] + 5);
		out_printf(&o, "#sample_name \"Flat 0.2 (synthetic)\"\n");
		out_printf(&o, "#comment synthetic data written by mkexample\n");
		out_printf(&o, "#format: theta phi BSDF\n");
		out_printf(&o, "#intheta %g\n", ti);
		out_printf(&o, "#inphi %g\n", pi);
		out_printf(&o, "#upphi 0\n");
		out_printf(&o, "#colorimetry: CIE-Y\n");
		out_printf(&o, "#datapoints_in_file: %ld\n", nsamples);
		for (j = 0; j < nsamples; j++) {
			double z = 1.0 - ((double)j + 0.5) / (double)nsamples;
			double th = acos(z) / D2R;
			double ph = fmod((golden * (double)j + turn) / D2R,
			    360.0);

			len = snprintf(line, sizeof(line), "%.4f %.4f %.6f\n",
			    180.0 - th, ph, 0.2 / PI);
			if (len < 0 || (size_t)len >= sizeof(line))
				die("'%s': line too long", o.path);
			fputs(line, o.fp);
		}
		out_close(&o);
	}

	out_open(&o, outdir, "manifest.json");
	json_head(&o, "flat-klems", "Flat 0.2 (synthetic)",
	    "Synthetic benchmark product: a Lambertian transmitter T = 0.2");
	json_kv_str(&o, 2, "note", "synthetic benchmark data", 0);
	fputs("  \"measurements\": [\n", o.fp);
	fputs("    {\n", o.fp);
	json_kv_str(&o, 6, "kind", "btdf", 0);
	json_kv_str(&o, 6, "side", "front", 0);
	json_kv_str(&o, 6, "format", "pab-opto", 0);
	json_files(&o, 6, names, (size_t)nfiles);
	json_prov(&o, 6, &large_prov);
	fputs("    }\n", o.fp);
	fputs("  ]\n}\n", o.fp);
	out_close(&o);
	free(names);
}

int
main(int argc, char **argv)
{
	if (argc >= 2 && strcmp(argv[1], "example") == 0 && argc == 3)
		cmd_example(argv[2]);
	else if (argc >= 2 && strcmp(argv[1], "large") == 0 && argc == 5)
		cmd_large(argv[2],
		    parse_count(argv[3], 1, MAX_LARGE_FILES, "NFILES"),
		    parse_count(argv[4], 2, MAX_LARGE_SAMPLES, "NSAMPLES"));
	else if (argc >= 2 && strcmp(argv[1], "klems") == 0 && argc == 5)
		cmd_klems(argv[2],
		    parse_count(argv[3], 1, MAX_LARGE_FILES, "NFILES"),
		    parse_count(argv[4], 2, MAX_LARGE_SAMPLES, "NSAMPLES"));
	else
		usage();
	return 0;
}
