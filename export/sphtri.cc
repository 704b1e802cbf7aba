/* sphtri.cc - the spherical Delaunay triangulation behind sphtri.h.
 *
 * CGAL builds it (Delaunay_triangulation_on_sphere_2 with
 * Projection_on_sphere_traits_3 over the exact-predicates kernel, points
 * inserted in spatial order); the result is copied into flat arrays and
 * CGAL's structure is dropped.  Locating is a visibility walk over those
 * arrays: at triangle (a, b, c), counter-clockwise seen from outside,
 * the weight numerators are w0 = p.(b x c), w1 = p.(c x a),
 * w2 = p.(a x b); a negative one means p lies beyond the opposite edge,
 * and the walk crosses it.  All three >= 0 means p = w0 a + w1 b + w2 c
 * up to scale, inside.  The walk is bounded; past the bound (rounding
 * can make a walk cycle on near-degenerate input) every triangle is
 * tried in turn.  Every exception stops at the C boundary. */
#include <CGAL/Delaunay_triangulation_on_sphere_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_on_sphere_traits_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <new>
#include <vector>

#include "export/sphtri_int.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel	K;
typedef CGAL::Projection_on_sphere_traits_3<K>			Gt;
typedef CGAL::Triangulation_on_sphere_vertex_base_2<Gt>	Vb0;
typedef CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Gt, Vb0> Vb;
typedef CGAL::Triangulation_on_sphere_face_base_2<Gt>		Fb0;
typedef CGAL::Triangulation_face_base_with_info_2<std::uint32_t, Gt, Fb0> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb>		Tds;
typedef CGAL::Delaunay_triangulation_on_sphere_2<Gt, Tds>	Dtos;

const std::uint32_t NONE = UINT32_MAX;
const int GRID = 8;			/* start cells per cube face side */

struct Tri {
	double		n[3][3];	/* n[k] = v[k+1] x v[k+2] */
	std::uint32_t	v[3];		/* vertex numbers */
	std::uint32_t	nb[3];		/* nb[k] is across from v[k] */
	bool		ghost;
};

void
cross(const double a[3], const double b[3], double out[3])
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

double
dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Cube-face cell of a direction, for the start table. */
int
cell_of(const double p[3])
{
	double ax = std::fabs(p[0]), ay = std::fabs(p[1]), az = std::fabs(p[2]);
	double u, v, m;
	int face;

	if (ax >= ay && ax >= az) {
		face = p[0] > 0 ? 0 : 1;
		m = ax; u = p[1]; v = p[2];
	} else if (ay >= az) {
		face = p[1] > 0 ? 2 : 3;
		m = ay; u = p[0]; v = p[2];
	} else {
		face = p[2] > 0 ? 4 : 5;
		m = az; u = p[0]; v = p[1];
	}
	int i = (int)((u / m + 1) * 0.5 * GRID), j = (int)((v / m + 1) *
	    0.5 * GRID);
	i = i < 0 ? 0 : i >= GRID ? GRID - 1 : i;
	j = j < 0 ? 0 : j >= GRID ? GRID - 1 : j;
	return (face * GRID + i) * GRID + j;
}

/* Face of the cube, then the Morton code of 2^16 x 2^16 cells on it. */
std::uint64_t
morton_key(const K::Point_3 &q)
{
	double p[3] = { q.x(), q.y(), q.z() };
	double ax = std::fabs(p[0]), ay = std::fabs(p[1]), az = std::fabs(p[2]);
	double u, v, m;
	std::uint64_t face, key = 0;

	if (ax >= ay && ax >= az) {
		face = p[0] > 0 ? 0 : 1;
		m = ax; u = p[1]; v = p[2];
	} else if (ay >= az) {
		face = p[1] > 0 ? 2 : 3;
		m = ay; u = p[0]; v = p[2];
	} else {
		face = p[2] > 0 ? 4 : 5;
		m = az; u = p[0]; v = p[1];
	}
	std::uint32_t a = (std::uint32_t)std::min(65535.0, (u / m + 1) *
	    32768.0), b = (std::uint32_t)std::min(65535.0, (v / m + 1) *
	    32768.0);

	for (int bit = 15; bit >= 0; bit--)
		key = (key << 2) | (((a >> bit) & 1u) << 1) | ((b >> bit) & 1u);
	return (face << 32) | key;
}

void
set_err(char *buf, std::size_t len, const char *msg)
{
	if (len > 0)
		std::snprintf(buf, len, "%s", msg);
}

bool
unit(const double *in, double out[3])
{
	double r = std::sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]);

	if (!(r > 0) || !std::isfinite(r))
		return false;
	out[0] = in[0] / r;
	out[1] = in[1] / r;
	out[2] = in[2] / r;
	return true;
}

}	/* namespace */

struct tr_export__sphtri {
	std::vector<double>		xyz;	/* unit vertex vectors */
	std::vector<std::size_t>	id;	/* input index of each */
	std::vector<Tri>		tri;
	std::size_t			nreal;	/* non-ghost triangles */
	std::uint32_t			start[6 * GRID * GRID];
};

namespace {

/* Walk from triangle t towards p (unit).  Returns the triangle holding
 * p, or NONE when the walk reached a ghost triangle or ran too long
 * (*ghost tells which). */
std::uint32_t
walk(const tr_export__sphtri *s, std::uint32_t t, const double p[3], double w[3],
    bool *ghost)
{
	std::size_t limit = 4 * s->tri.size() + 64, step;

	*ghost = false;
	for (step = 0; step < limit; step++) {
		const Tri &tr = s->tri[t];
		int k, first = (int)(step % 3), next = -1;

		if (tr.ghost) {
			*ghost = true;
			return NONE;
		}
		for (k = 0; k < 3; k++) {
			int e = (first + k) % 3;

			w[e] = dot(p, tr.n[e]);
			if (w[e] < 0 && next < 0)
				next = e;
		}
		if (next < 0)
			return t;
		t = tr.nb[next];
	}
	return NONE;
}

std::size_t
nearest_vertex(const tr_export__sphtri *s, const double p[3])
{
	std::size_t i, best = 0;
	double bd = -2;

	for (i = 0; i < s->id.size(); i++) {
		double d = dot(p, &s->xyz[3 * i]);

		if (d > bd) {
			bd = d;
			best = i;
		}
	}
	return best;
}

int
locate(const tr_export__sphtri *s, const double dir[3], std::uint32_t t,
    std::uint32_t *found, std::size_t idx[3], double bary[3])
{
	double p[3], w[3], sum;
	bool ghost;
	std::uint32_t r;
	int k;

	if (!unit(dir, p))
		return -1;
	r = walk(s, t, p, w, &ghost);
	if (r == NONE && !ghost) {
		/* Rounding made the walk cycle: try every triangle. */
		for (std::size_t i = 0; i < s->tri.size(); i++) {
			const Tri &tr = s->tri[i];

			if (tr.ghost)
				continue;
			for (k = 0; k < 3; k++)
				if ((w[k] = dot(p, tr.n[k])) < -1e-15)
					break;
			if (k == 3) {
				r = (std::uint32_t)i;
				break;
			}
		}
	}
	if (r == NONE) {
		std::size_t v = nearest_vertex(s, p);

		idx[0] = idx[1] = idx[2] = s->id[v];
		bary[0] = 1;
		bary[1] = bary[2] = 0;
		*found = t;
		return 1;
	}
	*found = r;
	for (k = 0; k < 3; k++)
		if (w[k] < 0)
			w[k] = 0;
	sum = w[0] + w[1] + w[2];
	for (k = 0; k < 3; k++) {
		idx[k] = s->id[s->tri[r].v[k]];
		bary[k] = sum > 0 ? w[k] / sum : k == 0;
	}
	/* Make the weights sum to 1 exactly as far as doubles go. */
	bary[0] = 1 - bary[1] - bary[2];
	if (bary[0] < 0)
		bary[0] = 0;
	return 0;
}

tr_export__sphtri *
build(const double *xyz, std::size_t n, char *errbuf, std::size_t errlen)
{
	std::vector<K::Point_3> pts;
	std::vector<std::size_t> order(n);
	std::size_t i;

	pts.reserve(n);
	for (i = 0; i < n; i++) {
		double u[3];

		if (!unit(xyz + 3 * i, u)) {
			set_err(errbuf, errlen, "a zero or non-finite direction");
			return nullptr;
		}
		pts.push_back(K::Point_3(u[0], u[1], u[2]));
		order[i] = i;
	}
	/* Insert in Morton order over the faces of the cube: neighbours in
	 * the order are neighbours on the sphere, so each walk is short.
	 * Ties keep the input order (deterministic). */
	std::vector<std::uint64_t> key(n);

	for (i = 0; i < n; i++)
		key[i] = morton_key(pts[i]);
	std::sort(order.begin(), order.end(), [&key](std::size_t a,
	    std::size_t b) { return key[a] != key[b] ? key[a] < key[b] :
	    a < b; });

	Gt traits(CGAL::ORIGIN, 1.0);
	Dtos dt(traits);
	Dtos::Face_handle hint;

	for (i = 0; i < n; i++) {
		std::size_t before = dt.number_of_vertices();
		Dtos::Vertex_handle v = dt.insert(
		    traits.construct_point_on_sphere_2_object()(pts[order[i]]),
		    hint);

		if (v == Dtos::Vertex_handle())
			continue;
		if (dt.number_of_vertices() > before)
			v->info() = order[i];
		else if (order[i] < v->info())
			v->info() = order[i];	/* merged: earliest wins */
		if (dt.dimension() == 2)
			hint = v->face();
	}
	if (dt.dimension() < 2) {
		set_err(errbuf, errlen, dt.number_of_vertices() < 3 ?
		    "fewer than 3 distinct directions" :
		    "all directions on one great circle");
		return nullptr;
	}

	tr_export__sphtri *s = new tr_export__sphtri;
	std::uint32_t nv = 0, nf = 0;

	s->xyz.reserve(3 * dt.number_of_vertices());
	s->id.reserve(dt.number_of_vertices());
	for (Dtos::Vertex_handle v : dt.vertex_handles()) {
		const K::Point_3 &q = v->point().get_projection(CGAL::ORIGIN, 1.0);

		s->xyz.push_back(q.x());
		s->xyz.push_back(q.y());
		s->xyz.push_back(q.z());
		s->id.push_back(v->info());
		v->info() = nv++;	/* now the vertex number */
	}
	for (Dtos::All_faces_iterator f = dt.all_faces_begin();
	    f != dt.all_faces_end(); ++f)
		f->info() = nf++;
	s->tri.resize(nf);
	s->nreal = 0;
	for (Dtos::All_faces_iterator f = dt.all_faces_begin();
	    f != dt.all_faces_end(); ++f) {
		Tri &t = s->tri[f->info()];
		int k;

		for (k = 0; k < 3; k++) {
			t.v[k] = (std::uint32_t)f->vertex(k)->info();
			t.nb[k] = f->neighbor(k)->info();
		}
		for (k = 0; k < 3; k++)
			cross(&s->xyz[3 * t.v[(k + 1) % 3]],
			    &s->xyz[3 * t.v[(k + 2) % 3]], t.n[k]);
		t.ghost = dt.is_ghost(f) ||
		    !(dot(&s->xyz[3 * t.v[0]], t.n[0]) > 0);
		if (!t.ghost)
			s->nreal++;
	}
	/* Start table: the triangle holding each cube cell's centre. */
	std::uint32_t t = 0;

	for (i = 0; i < 6 * GRID * GRID; i++) {
		int face = (int)(i / (GRID * GRID)), ci = (int)(i / GRID % GRID);
		int cj = (int)(i % GRID);
		double a = (ci + 0.5) * 2.0 / GRID - 1, b = (cj + 0.5) * 2.0 /
		    GRID - 1, sg = face % 2 == 0 ? 1 : -1, c[3], w[3];
		bool ghost;

		if (face < 2) {
			c[0] = sg; c[1] = a; c[2] = b;
		} else if (face < 4) {
			c[0] = a; c[1] = sg; c[2] = b;
		} else {
			c[0] = a; c[1] = b; c[2] = sg;
		}
		unit(c, c);
		std::uint32_t r = walk(s, t, c, w, &ghost);

		s->start[i] = r == NONE ? t : r;
		t = s->start[i];
	}
	return s;
}

}	/* namespace */

extern "C" int
tr_export__sphtri_build(struct tr_export__sphtri **out, const double *xyz, size_t n,
    char *errbuf, size_t errlen)
{
	*out = nullptr;
	if (n > TR_EXPORT__SPHTRI_MAX_POINTS) {
		set_err(errbuf, errlen, "too many directions");
		return -1;
	}
	try {
		*out = build(xyz, n, errbuf, errlen);
	} catch (const std::bad_alloc &) {
		set_err(errbuf, errlen, "out of memory");
	} catch (const std::exception &e) {
		if (errlen > 0)
			std::snprintf(errbuf, errlen, "triangulation failed: %s",
			    e.what());
	} catch (...) {
		set_err(errbuf, errlen, "triangulation failed");
	}
	return *out != nullptr ? 0 : -1;
}

extern "C" int
tr_export__sphtri_locate_from(const struct tr_export__sphtri *t, const double dir[3],
    size_t *hint, size_t idx[3], double bary[3])
{
	std::uint32_t found, h = *hint < t->tri.size() ?
	    (std::uint32_t)*hint : 0;
	int rc = locate(t, dir, h, &found, idx, bary);

	if (rc >= 0)
		*hint = found;
	return rc;
}

extern "C" int
tr_export__sphtri_locate(const struct tr_export__sphtri *t, const double dir[3],
    size_t idx[3], double bary[3])
{
	double p[3];
	std::uint32_t found;

	if (!unit(dir, p))
		return -1;
	return locate(t, p, t->start[cell_of(p)], &found, idx, bary);
}

extern "C" size_t
tr_export__sphtri_nvertices(const struct tr_export__sphtri *t)
{
	return t->id.size();
}

extern "C" size_t
tr_export__sphtri_ntriangles(const struct tr_export__sphtri *t)
{
	return t->nreal;
}

extern "C" void
tr_export__sphtri_free(struct tr_export__sphtri *t)
{
	delete t;
}
