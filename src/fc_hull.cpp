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

#include <gmpxx.h>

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
// (and with the thread that allocates); their double-precision volume then differs in the last
// bits. Here: vertices sorted, triangles grouped into facets by their exact (rational) normal
// direction, each facet re-triangulated as a fan from its smallest vertex, facets sorted; volume
// and area vectors summed in exact rationals. The result depends on the point set alone.
typedef mpq_class Q;
struct QV { Q x, y, z; };
static QV qsub(const QV &a, const QV &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
static QV qcross(const QV &a, const QV &b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
static Q qdot(const QV &a, const QV &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static int canonical_hull(const Mesh &m, fc_hull *h) {
  std::vector<std::array<double, 3>> pv;
  for (Mesh::Vertex_index vi : m.vertices()) { const P3 &p = m.point(vi); pv.push_back({p.x(), p.y(), p.z()}); }
  std::vector<std::array<double, 3>> sorted = pv;
  std::sort(sorted.begin(), sorted.end());
  std::map<Mesh::Vertex_index, int> idx;
  {
    int k = 0;
    for (Mesh::Vertex_index vi : m.vertices()) {
      idx[vi] = (int)(std::lower_bound(sorted.begin(), sorted.end(), pv[k]) - sorted.begin());
      k++;
    }
  }
  const int nv = (int)sorted.size();
  std::vector<QV> q(nv);
  for (int i = 0; i < nv; i++) q[i] = {Q(sorted[i][0]), Q(sorted[i][1]), Q(sorted[i][2])};
  struct Facet { QV n; std::vector<int> v; QV area; };
  std::vector<Facet> fac;
  for (Mesh::Face_index f : m.faces()) {
    int t[3], j = 0;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(m.halfedge(f), m)) if (j < 3) t[j++] = idx[vi];
    if (j != 3) return -1;
    QV n = qcross(qsub(q[t[1]], q[t[0]]), qsub(q[t[2]], q[t[0]]));
    int g = -1;
    for (size_t a = 0; a < fac.size() && g < 0; a++) {
      QV c = qcross(fac[a].n, n);
      if (c.x == 0 && c.y == 0 && c.z == 0 && qdot(fac[a].n, n) > 0) g = (int)a;
    }
    if (g < 0) { fac.push_back({n, {}, {0, 0, 0}}); g = (int)fac.size() - 1; }
    for (int k = 0; k < 3; k++) fac[g].v.push_back(t[k]);
    fac[g].area = {fac[g].area.x + n.x, fac[g].area.y + n.y, fac[g].area.z + n.z};
  }
  for (Facet &F : fac) { std::sort(F.v.begin(), F.v.end()); F.v.erase(std::unique(F.v.begin(), F.v.end()), F.v.end()); }
  std::sort(fac.begin(), fac.end(), [](const Facet &a, const Facet &b) { return a.v < b.v; });
  // fans, counter-clockwise seen from outside (around the facet's normal)
  std::vector<int> tri;
  for (const Facet &F : fac) {
    double nd[3] = {F.n.x.get_d(), F.n.y.get_d(), F.n.z.get_d()}, c[3] = {0, 0, 0};
    for (int v : F.v) for (int k = 0; k < 3; k++) c[k] += sorted[v][k] / F.v.size();
    double u[3] = {sorted[F.v[0]][0] - c[0], sorted[F.v[0]][1] - c[1], sorted[F.v[0]][2] - c[2]};
    double w[3] = {nd[1] * u[2] - nd[2] * u[1], nd[2] * u[0] - nd[0] * u[2], nd[0] * u[1] - nd[1] * u[0]};
    std::vector<std::pair<double, int>> ang;
    for (int v : F.v) {
      double d[3] = {sorted[v][0] - c[0], sorted[v][1] - c[1], sorted[v][2] - c[2]};
      double a = std::atan2(d[0] * w[0] + d[1] * w[1] + d[2] * w[2], d[0] * u[0] + d[1] * u[1] + d[2] * u[2]);
      ang.push_back({v == F.v[0] ? -10.0 : a, v});
    }
    std::sort(ang.begin(), ang.end());
    for (size_t k = 1; k + 1 < ang.size(); k++) {
      int a = ang[0].second, b = ang[k].second, cc = ang[k + 1].second;
      QV n = qcross(qsub(q[b], q[a]), qsub(q[cc], q[a]));
      if (qdot(n, F.n) < 0) std::swap(b, cc);
      tri.push_back(a); tri.push_back(b); tri.push_back(cc);
    }
  }
  Q vol = 0;
  for (size_t k = 0; k < tri.size(); k += 3) {
    QV a = qsub(q[tri[k]], q[0]), b = qsub(q[tri[k + 1]], q[0]), c = qsub(q[tri[k + 2]], q[0]);
    vol += qdot(a, qcross(b, c));
  }
  h->volume = std::fabs(Q(vol / 6).get_d());
  double area = 0;
  for (const Facet &F : fac) area += 0.5 * std::sqrt(qdot(F.area, F.area).get_d());
  h->area = area;
  h->nv = nv;
  h->nf = (int)tri.size() / 3;
  h->v = (double *)std::malloc(sizeof(double) * 3 * (nv ? nv : 1));
  h->f = (int *)std::malloc(sizeof(int) * (tri.empty() ? 1 : tri.size()));
  if (!h->v || !h->f) return -2;
  for (int i = 0; i < nv; i++) for (int k = 0; k < 3; k++) h->v[3 * i + k] = sorted[i][k];
  for (size_t k = 0; k < tri.size(); k++) h->f[k] = tri[k];
  return 0;
}

// principal axes of the centred points: singular values s[3], axes V (columns)
static void principal(const double *pts, int n, double c[3], double s[3], double V[9]) {
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < n; i++) for (int k = 0; k < 3; k++) c[k] += pts[3 * i + k] / n;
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
      poly[2 * i] = p.x(); poly[2 * i + 1] = p.y();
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
  if (n <= 0) { std::snprintf(err, errsz, "no points to hull"); return -1; }
  try {
    double c[3], s[3], V[9];
    principal(pts, n, c, s, V);
    double scale = s[0] > 0 ? s[0] : 1;
    int dim = 0;
    for (int k = 0; k < 3; k++) if (s[k] > 1e-7 * scale && s[0] > 1e-300) dim = k + 1; /* thinner than 1e-7 of its size: flat */
    h->dim = dim;
    if (dim == 3) {
      std::vector<P3> in;
      for (int i = 0; i < n; i++) in.push_back(P3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]));
      Mesh m;
      CGAL::convex_hull_3(in.begin(), in.end(), m);
      int r = canonical_hull(m, h);
      if (r) { fc_hull_free(h); std::snprintf(err, errsz, r == -2 ? "out of memory" : "the hull has a face that is not a triangle"); return -1; }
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
      if (d < lo) { lo = d; ilo = i; }
      if (d > hi) { hi = d; ihi = i; }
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
  h->v = nullptr; h->f = nullptr;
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
