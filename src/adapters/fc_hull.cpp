// fc_hull.cpp: the CGAL adapter. Every CGAL call is here, and every exception is caught before it
// can reach C. Kernel: exact predicates, inexact constructions (robust orientation tests).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <array>
#include <exception>
#include <map>
#include <vector>

extern "C" {
#include "fc_hull.h"
#include <gsl/gsl_linalg.h>
}

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 P3;
typedef K::Point_2 P2;
typedef CGAL::Surface_mesh<P3> Mesh;

// The hull as a canonical polytope. CGAL's convex_hull_3 orders its output by pointer-keyed maps,
// so the triangles, their order and the triangulation of coplanar facets change from call to call
// (and with the thread that allocates); the volume summed over them then differs in the last
// bits. Here: vertices sorted; triangles merged into the polytope's facets where the exact
// predicate CGAL::coplanar says two neighbours lie in one plane; each facet re-triangulated as a
// fan from its smallest vertex; facets sorted; volume and area summed in that order. The result
// depends on the point set alone.
static int find_root(std::vector<int> &u, int i) {
  while (u[i] != i) {
    u[i] = u[u[i]];
    i = u[i];
  }
  return i;
}

static int canonical_hull(const Mesh &m, fc_hull *h) {
  std::vector<std::array<double, 3>> pv;
  for (Mesh::Vertex_index vi : m.vertices()) {
    const P3 &p = m.point(vi);
    pv.push_back({p.x(), p.y(), p.z()});
  }
  std::vector<std::array<double, 3>> sorted = pv;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> vid(m.number_of_vertices() + 1, -1);
  {
    int k = 0;
    for (Mesh::Vertex_index vi : m.vertices()) {
      vid[(size_t)vi] = (int)(std::lower_bound(sorted.begin(), sorted.end(), pv[k]) - sorted.begin());
      k++;
    }
  }
  const int nv = (int)sorted.size();
  /* faces, and the union of coplanar neighbours */
  std::vector<std::array<int, 3>> tri3;
  std::vector<int> fidx(m.number_of_faces() + 1, -1);
  for (Mesh::Face_index f : m.faces()) {
    std::array<int, 3> t;
    int j = 0;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (j < 3) t[j] = vid[(size_t)vi];
      j++;
    }
    if (j != 3) return -1;
    fidx[(size_t)f] = (int)tri3.size();
    tri3.push_back(t);
  }
  std::vector<int> uf(tri3.size());
  for (size_t i = 0; i < uf.size(); i++) uf[i] = (int)i;
  for (Mesh::Edge_index e : m.edges()) {
    Mesh::Halfedge_index h0 = m.halfedge(e), h1 = m.opposite(h0);
    if (m.is_border(h0) || m.is_border(h1)) continue;
    const P3 &p = m.point(m.source(h0)), &q = m.point(m.target(h0));
    const P3 &r = m.point(m.target(m.next(h0))), &t = m.point(m.target(m.next(h1)));
    if (CGAL::coplanar(p, q, r, t)) {
      int a = find_root(uf, fidx[(size_t)m.face(h0)]), b = find_root(uf, fidx[(size_t)m.face(h1)]);
      if (a != b) uf[a] < uf[b] ? uf[b] = a : uf[a] = b;
    }
  }
  std::map<int, std::vector<int>> groups; /* root -> faces */
  for (size_t i = 0; i < tri3.size(); i++) groups[find_root(uf, (int)i)].push_back((int)i);
  struct Facet {
    std::vector<int> v;
    int face;
  };
  std::vector<Facet> fac;
  for (auto &g : groups) {
    Facet F;
    for (int fi : g.second)
      for (int k = 0; k < 3; k++) F.v.push_back(tri3[fi][k]);
    std::sort(F.v.begin(), F.v.end());
    F.v.erase(std::unique(F.v.begin(), F.v.end()), F.v.end());
    /* the face of the group with the smallest sorted triple, for the outward sense */
    int best = g.second[0];
    std::array<int, 3> bk = tri3[best];
    std::sort(bk.begin(), bk.end());
    for (int fi : g.second) {
      std::array<int, 3> k = tri3[fi];
      std::sort(k.begin(), k.end());
      if (k < bk) {
        bk = k;
        best = fi;
      }
    }
    F.face = best;
    fac.push_back(F);
  }
  std::sort(fac.begin(), fac.end(), [](const Facet &a, const Facet &b) { return a.v < b.v; });
  auto sub = [&](int a, int b, double d[3]) {
    for (int k = 0; k < 3; k++) d[k] = sorted[a][k] - sorted[b][k];
  };
  auto cross = [](const double a[3], const double b[3], double c[3]) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  std::vector<int> tri;
  for (const Facet &F : fac) {
    /* the facet's outward normal from its own triangle (CGAL orients faces outward) */
    const std::array<int, 3> &t = tri3[F.face];
    double e1[3], e2[3], nd[3];
    sub(t[1], t[0], e1);
    sub(t[2], t[0], e2);
    cross(e1, e2, nd);
    double c[3] = {0, 0, 0};
    for (int v : F.v)
      for (int k = 0; k < 3; k++) c[k] += sorted[v][k] / F.v.size();
    double u[3] = {sorted[F.v[0]][0] - c[0], sorted[F.v[0]][1] - c[1], sorted[F.v[0]][2] - c[2]}, w[3];
    cross(nd, u, w);
    std::vector<std::pair<double, int>> ang;
    for (int v : F.v) {
      double d[3] = {sorted[v][0] - c[0], sorted[v][1] - c[1], sorted[v][2] - c[2]};
      double a = std::atan2(d[0] * w[0] + d[1] * w[1] + d[2] * w[2], d[0] * u[0] + d[1] * u[1] + d[2] * u[2]);
      if (a <= 0) a += 2 * M_PI; /* counter-clockwise from the first vertex: (0, 2 pi] */
      ang.push_back({v == F.v[0] ? -10.0 : a, v});
    }
    std::sort(ang.begin(), ang.end());
    for (size_t k = 1; k + 1 < ang.size(); k++) {
      tri.push_back(ang[0].second);
      tri.push_back(ang[k].second);
      tri.push_back(ang[k + 1].second);
    }
  }
  double vol = 0, area = 0;
  for (size_t k = 0; k < tri.size(); k += 3) {
    double a[3], b[3], cc[3], x[3];
    sub(tri[k], 0, a);
    sub(tri[k + 1], 0, b);
    sub(tri[k + 2], 0, cc);
    cross(b, cc, x);
    vol += a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
    double e1[3], e2[3], n[3];
    sub(tri[k + 1], tri[k], e1);
    sub(tri[k + 2], tri[k], e2);
    cross(e1, e2, n);
    area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  h->volume = std::fabs(vol) / 6;
  h->area = area;
  h->nv = nv;
  h->nf = (int)tri.size() / 3;
  h->v = (double *)std::malloc(sizeof(double) * 3 * (nv ? nv : 1));
  h->f = (int *)std::malloc(sizeof(int) * (tri.empty() ? 1 : tri.size()));
  if (!h->v || !h->f) return -2;
  for (int i = 0; i < nv; i++)
    for (int k = 0; k < 3; k++) h->v[3 * i + k] = sorted[i][k];
  for (size_t k = 0; k < tri.size(); k++) h->f[k] = tri[k];
  return 0;
}

// principal axes of the centred points: singular values s[3], axes V (columns)
static void principal(const double *pts, int n, double c[3], double s[3], double V[9]) {
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) c[k] += pts[3 * i + k] / n;
  double C[9] = {0};
  for (int i = 0; i < n; i++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) C[3 * a + b] += (pts[3 * i + a] - c[a]) * (pts[3 * i + b] - c[b]);
  gsl_matrix_view Cv = gsl_matrix_view_array(C, 3, 3);
  gsl_matrix_view Vv = gsl_matrix_view_array(V, 3, 3);
  double sv[3], work[3];
  gsl_vector_view Sv = gsl_vector_view_array(sv, 3), Wv = gsl_vector_view_array(work, 3);
  gsl_linalg_SV_decomp(&Cv.matrix, &Vv.matrix, &Sv.vector, &Wv.vector);
  for (int k = 0; k < 3; k++) s[k] = std::sqrt(sv[k] > 0 ? sv[k] : 0);
}

extern "C" int fc_hull2(const double *xy, int n, double *poly, double *area) {
  try {
    std::vector<P2> in, out;
    for (int i = 0; i < n; i++) in.push_back(P2(xy[2 * i], xy[2 * i + 1]));
    CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
    double a = 0;
    for (size_t i = 0; i < out.size(); i++) {
      const P2 &p = out[i], &q = out[(i + 1) % out.size()];
      a += p.x() * q.y() - q.x() * p.y();
      poly[2 * i] = p.x();
      poly[2 * i + 1] = p.y();
    }
    *area = 0.5 * std::fabs(a);
    return (int)out.size();
  } catch (...) {
    *area = 0;
    return 0;
  }
}

extern "C" int fc_hull3(const double *pts, int n, fc_hull *h, char *err, size_t errsz) {
  std::memset(h, 0, sizeof *h);
  if (n <= 0) {
    std::snprintf(err, errsz, "no points to hull");
    return -1;
  }
  try {
    double c[3], s[3], V[9];
    principal(pts, n, c, s, V);
    double scale = s[0] > 0 ? s[0] : 1;
    int dim = 0;
    for (int k = 0; k < 3; k++)
      if (s[k] > 1e-7 * scale && s[0] > 1e-300) dim = k + 1; /* thinner than 1e-7 of its size: flat */
    h->dim = dim;
    if (dim == 3) {
      std::vector<P3> in;
      for (int i = 0; i < n; i++) in.push_back(P3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]));
      Mesh m;
      CGAL::convex_hull_3(in.begin(), in.end(), m);
      int r = canonical_hull(m, h);
      if (r) {
        fc_hull_free(h);
        std::snprintf(err, errsz, r == -2 ? "out of memory" : "the hull has a face that is not a triangle");
        return -1;
      }
      return 0;
    }
    // flat sets: the extreme points in the set's own plane or line
    if (dim == 2) {
      std::vector<double> xy(2 * n), poly(2 * n);
      for (int i = 0; i < n; i++)
        for (int a = 0; a < 2; a++) {
          double d = 0;
          for (int k = 0; k < 3; k++) d += (pts[3 * i + k] - c[k]) * V[3 * k + a];
          xy[2 * i + a] = d;
        }
      double area;
      int np = fc_hull2(xy.data(), n, poly.data(), &area);
      h->area = area;
      h->nv = np;
      h->v = (double *)std::malloc(sizeof(double) * 3 * (np ? np : 1));
      for (int i = 0; i < np; i++)
        for (int k = 0; k < 3; k++) h->v[3 * i + k] = c[k] + poly[2 * i] * V[3 * k] + poly[2 * i + 1] * V[3 * k + 1];
      return 0;
    }
    // a segment or a point: its end points along the principal axis
    double lo = 1e300, hi = -1e300;
    int ilo = 0, ihi = 0;
    for (int i = 0; i < n; i++) {
      double d = 0;
      for (int k = 0; k < 3; k++) d += (pts[3 * i + k] - c[k]) * V[3 * k];
      if (d < lo) {
        lo = d;
        ilo = i;
      }
      if (d > hi) {
        hi = d;
        ihi = i;
      }
    }
    h->length = dim == 1 ? hi - lo : 0;
    h->nv = dim == 1 ? 2 : 1;
    h->v = (double *)std::malloc(sizeof(double) * 6);
    std::memcpy(h->v, pts + 3 * ilo, sizeof(double) * 3);
    if (dim == 1) std::memcpy(h->v + 3, pts + 3 * ihi, sizeof(double) * 3);
    return 0;
  } catch (const std::exception &e) {
    fc_hull_free(h);
    std::snprintf(err, errsz, "CGAL: %s", e.what());
    return -1;
  } catch (...) {
    fc_hull_free(h);
    std::snprintf(err, errsz, "CGAL: unknown failure");
    return -1;
  }
}

extern "C" void fc_hull_free(fc_hull *h) {
  if (!h) return;
  std::free(h->v);
  std::free(h->f);
  h->v = nullptr;
  h->f = nullptr;
  h->nv = h->nf = 0;
}

extern "C" double fc_hull_support(const fc_hull *h, const double d[3]) {
  double best = -1e300;
  for (int i = 0; i < h->nv; i++) {
    double s = d[0] * h->v[3 * i] + d[1] * h->v[3 * i + 1] + d[2] * h->v[3 * i + 2];
    if (s > best) best = s;
  }
  return best;
}
