/* model.h - the in-memory data model: what a submission holds.
 *
 * ingest/ produces these structs, db/ stores and loads them, qa/ and
 * export/ consume them.  Angles follow the registry convention
 * (docs/conventions.md): every theta is 0..90 degrees from the normal of
 * its own hemisphere, every phi is 0..360 degrees in the front frame
 * (X right and Y up as seen from the front face, counter-clockwise seen
 * from the front).  BSDF values are in sr^-1. */
#ifndef TR_COMMON_MODEL_H
#define TR_COMMON_MODEL_H

#include <stddef.h>

#include "common/err.h"

enum tr_kind { TR_KIND_BTDF = 0, TR_KIND_BRDF = 1 };
enum tr_side { TR_SIDE_FRONT = 0, TR_SIDE_BACK = 1 };
enum tr_layout { TR_LAYOUT_POINTS = 0, TR_LAYOUT_SECTORS = 1 };
enum tr_quantity {
	TR_Q_TRANSMITTANCE = 0,		/* directional-hemispherical */
	TR_Q_REFLECTANCE = 1
};

/* Caps on what one submission may hold (docs/manifest.md). */
#define TR_MAX_FILE_BYTES	(64UL << 20)	/* one input file */
#define TR_MAX_MANIFEST_BYTES	(1UL << 20)
#define TR_MAX_SAMPLES		200000		/* per incidence */
#define TR_MAX_INCIDENCES	4096		/* per measurement set */
#define TR_MAX_SETS		64		/* per submission */
#define TR_MAX_FILES		8192		/* per submission */
#define TR_MAX_SPHERE_POINTS	1000
#define TR_MAX_TEXT		4096		/* any text field */

/* Provenance of one measurement set or sphere curve.  Strings are
 * malloc'ed or NULL; numbers are < 0 when unknown. */
struct tr_provenance {
	char	*lab;
	char	*instrument;
	char	*method;		/* method or standard */
	char	*operator_name;
	char	*measured_on;		/* YYYY-MM-DD */
	char	*sample_id;
	char	*sample_size;		/* free text, e.g. "300 x 300 mm" */
	double	 illuminated_diameter_mm;
	double	 detector_solid_angle_sr;
	double	 relative_uncertainty;	/* e.g. 0.15 */
	double	 detection_limit;	/* sr^-1, noise floor, if known */
	char	*orientation;		/* what the file and lab said */
	char	*notes;
};

/* The outgoing samples of one incident direction.  For TR_LAYOUT_POINTS
 * theta/phi are the sample directions; for TR_LAYOUT_SECTORS they are the
 * sector centres and the bounds arrays give each sector's extent (phi_hi
 * may exceed 360 for a sector that wraps). */
struct tr_incidence {
	double	 theta_in_deg;
	double	 phi_in_deg;
	size_t	 n;
	double	*theta_deg;
	double	*phi_deg;
	double	*value;			/* BSDF, sr^-1 */
	double	*theta_lo_deg, *theta_hi_deg;	/* sectors only */
	double	*phi_lo_deg, *phi_hi_deg;
	char	*source;		/* raw file path it came from */
};

struct tr_gonio_set {
	enum tr_kind	 kind;
	enum tr_side	 side;
	enum tr_layout	 layout;
	char		*format;	/* "pab-opto", "sector-grid" */
	struct tr_provenance prov;
	size_t		 n_inc;
	struct tr_incidence *inc;
};

struct tr_sphere_curve {
	enum tr_quantity quantity;
	enum tr_side	 side;
	char		*format;	/* "csv" */
	struct tr_provenance prov;
	size_t		 n;
	double		*theta_deg;	/* strictly increasing, 0..90 */
	double		*value;		/* 0..1 */
	double		*uncertainty;	/* absolute */
	char		*source;
};

/* A BSDF XML file as it came in (docs/formats.md, "BSDF XML"): every
 * band and direction block, the header's fields, its comments.  The sets
 * of the band the manifest selects are also made gonio sets (for QA and
 * the derived models); this is what the bsdf-xml export writes back. */
struct tr_bsdf_field {
	char	*name;		/* "WindowElementType", "Material/Thickness";
				 * of a second Layer "Layer2/Material/Name" */
	char	*unit;		/* its unit attribute as written, or NULL */
	char	*value;		/* its text, white space trimmed */
};

struct tr_bsdf_block {
	char	*wavelength;		/* as written: "Visible", "Solar", "550" */
	char	*wavelength_unit;	/* "Integral", "Nanometer" or NULL */
	char	*wavelength_type;	/* its type attribute, or NULL */
	int	 layer;			/* 0-based Layer element (Radiance
					 * and the gonio sets use layer 0) */
	char	*layer_number;		/* LayerNumber as written ("System",
					 * "1"), or NULL: none */
	char	*comments;		/* its WavelengthData's Comments
					 * element, or NULL */
	char	*source_spectrum;	/* or NULL */
	char	*detector_spectrum;	/* or NULL */
	char	*direction;		/* "Transmission Front", ... */
	char	*column_basis;		/* Klems basis name; NULL: tree */
	char	*row_basis;
	char	*data_type;		/* ScatteringDataType, or NULL */
	int	 tree;			/* 0: Klems matrix; 3, 4: tensor tree */
	size_t	 n_rows, n_cols;	/* matrix: outgoing x incident */
	size_t	 n;			/* values */
	double	*value;			/* matrix: value[o * n_cols + i];
					 * tree: the leaves in file order */
	char	*tree_shape;		/* tree: '{', '}' and '#' per value */
};

#define TR_MAX_BSDF_BLOCKS	256	/* per document */
#define TR_MAX_BSDF_FIELDS	512	/* Material and Thermal elements */

struct tr_bsdf_doc {
	char	*source;		/* raw file path (relative) */
	char	*structure;		/* IncidentDataStructure as written */
	char	*comments;		/* the file's XML comments, or NULL */
	size_t	 n_fields;
	struct tr_bsdf_field *fields;
	size_t	 n_blocks;
	struct tr_bsdf_block *blocks;
};

struct tr_rawfile {
	char		*path;		/* as given, relative to the manifest */
	unsigned char	*data;
	size_t		 size;
	char		 sha256[65];
};

struct tr_submission {
	char	*manufacturer_slug, *manufacturer_name, *manufacturer_contact;
	char	*product_slug, *product_name, *product_type, *description;
	double	 thickness_mm;		/* < 0 unknown */
	char	*note;
	char	*submitter;
	double	 diffuse_reflectance;	/* declared; < 0 when absent */
	double	 specular_reflectance;
	char	*manifest_json;		/* canonical (sorted, compact) */
	size_t	 n_sets;
	struct tr_gonio_set *sets;
	size_t	 n_curves;
	struct tr_sphere_curve *curves;
	size_t	 n_raw;
	struct tr_rawfile *raw;		/* raw[0] is the manifest itself */
	size_t	 n_docs;
	struct tr_bsdf_doc *docs;	/* bsdf-xml files, as they came in */
	char	 content_sha256[65];
};

const char	*tr_kind_name(enum tr_kind k);
const char	*tr_side_name(enum tr_side s);
const char	*tr_layout_name(enum tr_layout l);
const char	*tr_quantity_name(enum tr_quantity q);
int		 tr_kind_parse(const char *s, enum tr_kind *out);
int		 tr_side_parse(const char *s, enum tr_side *out);
int		 tr_layout_parse(const char *s, enum tr_layout *out);
int		 tr_quantity_parse(const char *s, enum tr_quantity *out);

void	tr_provenance_init(struct tr_provenance *p);
void	tr_provenance_release(struct tr_provenance *p);

/* Allocate the arrays of inc for n samples (bounds too if sectors). */
int	tr_incidence_alloc(struct tr_incidence *inc, size_t n, int sectors,
	    struct tr_err *err);
void	tr_incidence_release(struct tr_incidence *inc);
void	tr_gonio_set_release(struct tr_gonio_set *s);
int	tr_sphere_curve_alloc(struct tr_sphere_curve *c, size_t n,
	    struct tr_err *err);
void	tr_sphere_curve_release(struct tr_sphere_curve *c);
void	tr_rawfile_release(struct tr_rawfile *f);
void	tr_bsdf_block_release(struct tr_bsdf_block *b);
void	tr_bsdf_doc_release(struct tr_bsdf_doc *d);
/* The field-name prefix of Material k (0-based) of Layer layer: "Material"
 * (0, 0), "Material2" (0, 1), "Layer2/Material" (1, 0), "Layer2/
 * Material3" (1, 2); the fields are "PREFIX/Name" and so on. */
void	tr_bsdf_material_path(char *buf, size_t len, int layer, int k);
/* The block of d's first Layer for band wl and direction dir
 * (case-insensitive), or NULL. */
const struct tr_bsdf_block *tr_bsdf_doc_find(const struct tr_bsdf_doc *d,
	    const char *wl, const char *dir);
void	tr_submission_init(struct tr_submission *s);
void	tr_submission_release(struct tr_submission *s);
void	tr_submission_free(struct tr_submission *s);

/* Compute s->content_sha256 over the canonical manifest and every raw
 * file's path, size and hash (docs/manifest.md, "content hash"). */
void	tr_submission_hash(struct tr_submission *s);

/* Whether s is a slug: 1..64 of a-z, 0-9 and '-', not starting with '-'
 * (manufacturers, products).  Slugs are the only registry text written
 * unquoted into exports (file names, Radiance identifiers). */
int	tr_slug_valid(const char *s);

/* strdup that returns NULL for NULL and caps at TR_MAX_TEXT. */
char	*tr_strdup(const char *s);

#endif
