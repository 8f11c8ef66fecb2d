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
      h->volume = CGAL::Polygon_mesh_processing::volume(m);
      h->area = CGAL::Polygon_mesh_processing::area(m);
      std::map<Mesh::Vertex_index, int> idx;
      h->nv = (int)m.number_of_vertices();
      h->nf = (int)m.number_of_faces();
      h->v = (double *)std::malloc(sizeof(double) * 3 * (h->nv ? h->nv : 1));
      h->f = (int *)std::malloc(sizeof(int) * 3 * (h->nf ? h->nf : 1));
      if (!h->v || !h->f) { fc_hull_free(h); std::snprintf(err, errsz, "out of memory"); return -1; }
      int k = 0;
      for (Mesh::Vertex_index vi : m.vertices()) {
        const P3 &p = m.point(vi);
        h->v[3 * k] = p.x(); h->v[3 * k + 1] = p.y(); h->v[3 * k + 2] = p.z();
        idx[vi] = k++;
      }
      int fi = 0;
      for (Mesh::Face_index f : m.faces()) {
        int j = 0;
        for (Mesh::Vertex_index vi : CGAL::vertices_around_face(m.halfedge(f), m)) if (j < 3) h->f[3 * fi + j++] = idx[vi];
        fi++;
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
