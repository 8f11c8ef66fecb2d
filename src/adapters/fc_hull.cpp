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

struct Facet {
  std::vector<int> v; /* the vertices' indices, sorted */
  double nd[3];       /* an outward normal */
};
static int canonical_facets(const std::vector<std::array<double, 3>> &sorted, std::vector<Facet> &fac, fc_hull *h);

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
  std::vector<Facet> fac;
  for (auto &g : groups) {
    Facet F;
    for (int fi : g.second)
      for (int k = 0; k < 3; k++) F.v.push_back(tri3[fi][k]);
    std::sort(F.v.begin(), F.v.end());
    F.v.erase(std::unique(F.v.begin(), F.v.end()), F.v.end());
    /* the face of the group with the smallest sorted triple: its normal, the outward sense */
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
    /* the facet's outward normal from that triangle (CGAL orients faces outward) */
    const std::array<int, 3> &t = tri3[best];
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
      e1[k] = sorted[t[1]][k] - sorted[t[0]][k];
      e2[k] = sorted[t[2]][k] - sorted[t[0]][k];
    }
    F.nd[0] = e1[1] * e2[2] - e1[2] * e2[1];
    F.nd[1] = e1[2] * e2[0] - e1[0] * e2[2];
    F.nd[2] = e1[0] * e2[1] - e1[1] * e2[0];
    fac.push_back(F);
  }
  return canonical_facets(sorted, fac, h);
}

/* the polytope from its sorted vertices and its facets (each: its vertices' indices, sorted, and
   an outward normal of any length): facets sorted, each triangulated as a fan from its first
   vertex counter-clockwise seen from outside, volume and area summed in that order */
static int canonical_facets(const std::vector<std::array<double, 3>> &sorted, std::vector<Facet> &fac, fc_hull *h) {
  const int nv = (int)sorted.size();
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
    const double *nd = F.nd;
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

// The zonotope {sum_i b_i g_i : b in [0, 1]^n} + corner 0 from its generators, without a general
// hull. Each pair of generators spans a plane; the generators in that plane (to 1e-12 of their
// directions) are the facet's free ones, every other generator is fixed at the sign of its
// component along the normal: so the facet with outward normal +n (and its twin, -n) is the
// zonogon of the free generators at those fixed signs, and its vertices are the corners whose
// free bits follow the signs of u . g as u turns in the plane. The vertices are the given corner
// points themselves (the same arithmetic as a hull of them) and the polytope is put in the same
// canonical form, so the result is the general hull's: a parallelogram facet whose four corners are
// not exactly coplanar (rounding) is split along the diagonal the exact orientation predicate
// keeps convex, as the exact hull splits it. Degenerate generator sets (parallel generators, a
// set flat to 1e-12, a generator within 1e-8 of a plane without lying in it, three generators in
// one plane) go to the general hull.
extern "C" int fc_zonotope3(const double *corners, int n, const double (*g)[3], fc_hull *h, char *err, size_t errsz) {
  std::memset(h, 0, sizeof *h);
  const int nc = 1 << n;
  if (n < 3 || n > 16) return fc_hull3(corners, nc, h, err, errsz);
  try {
    std::vector<int> nz;
    double u[16][3];
    for (int i = 0; i < n; i++) {
      double l = std::sqrt(g[i][0] * g[i][0] + g[i][1] * g[i][1] + g[i][2] * g[i][2]);
      if (l == 0) continue; /* a fixed tendon: no extent */
      for (int k = 0; k < 3; k++) u[i][k] = g[i][k] / l;
      nz.push_back(i);
    }
    const int m = (int)nz.size();
    auto general = [&]() { return fc_hull3(corners, nc, h, err, errsz); };
    if (m < 3) return general();
    struct Plane {
      unsigned free;
      double nrm[3];
    };
    std::vector<Plane> planes;
    for (int a = 0; a < m; a++)
      for (int b = a + 1; b < m; b++) {
        const double *p = u[nz[a]], *q = u[nz[b]];
        double nn[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
        double l = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        if (l < 1e-9) return general(); /* parallel generators */
        for (int k = 0; k < 3; k++) nn[k] /= l;
        unsigned fr = 0;
        for (int c = 0; c < m; c++) {
          const double sc = nn[0] * u[nz[c]][0] + nn[1] * u[nz[c]][1] + nn[2] * u[nz[c]][2];
          if (std::fabs(sc) <= 1e-12) fr |= 1u << nz[c];
          else if (std::fabs(sc) < 1e-8) return general(); /* nearly in the plane: the exact hull decides */
        }
        bool seen = false;
        for (const Plane &pl : planes) seen |= pl.free == fr;
        if (!seen) planes.push_back({fr, {nn[0], nn[1], nn[2]}});
      }
    unsigned all = 0;
    for (int i : nz) all |= 1u << i;
    for (const Plane &pl : planes)
      if (pl.free == all) return general(); /* every generator in one plane: a flat set */
    /* the facets as corner masks */
    std::vector<std::vector<unsigned>> fmask;
    std::vector<std::array<double, 3>> fnorm;
    for (const Plane &pl : planes)
      for (int side = 0; side < 2; side++) {
        const double sg = side ? -1 : 1;
        double nd[3] = {sg * pl.nrm[0], sg * pl.nrm[1], sg * pl.nrm[2]};
        unsigned base = 0;
        std::vector<int> fr;
        for (int i : nz) {
          if (pl.free >> i & 1u) {
            fr.push_back(i);
            continue;
          }
          if (nd[0] * g[i][0] + nd[1] * g[i][1] + nd[2] * g[i][2] > 0) base |= 1u << i;
        }
        /* an in-plane basis (a, b) and the directions where a free generator's sign changes */
        const double *a = u[fr[0]];
        double bb[3] = {nd[1] * a[2] - nd[2] * a[1], nd[2] * a[0] - nd[0] * a[2], nd[0] * a[1] - nd[1] * a[0]};
        std::vector<double> ang;
        for (int i : fr) {
          double pa = a[0] * u[i][0] + a[1] * u[i][1] + a[2] * u[i][2];
          double pb = bb[0] * u[i][0] + bb[1] * u[i][1] + bb[2] * u[i][2];
          double t = std::atan2(pb, pa) + M_PI / 2; /* u . g_i = 0 there, and half a turn on */
          for (int r = 0; r < 2; r++) {
            double x = std::fmod(t + r * M_PI + 4 * M_PI, 2 * M_PI);
            ang.push_back(x);
          }
        }
        std::sort(ang.begin(), ang.end());
        std::vector<unsigned> vm;
        for (size_t k = 0; k < ang.size(); k++) {
          double t = k + 1 < ang.size() ? 0.5 * (ang[k] + ang[k + 1]) : 0.5 * (ang[k] + ang[0] + 2 * M_PI);
          double dir[3];
          for (int c = 0; c < 3; c++) dir[c] = std::cos(t) * a[c] + std::sin(t) * bb[c];
          unsigned mk = base;
          for (int i : fr)
            if (dir[0] * g[i][0] + dir[1] * g[i][1] + dir[2] * g[i][2] > 0) mk |= 1u << i;
          vm.push_back(mk);
        }
        if (vm.size() != 4) return general(); /* three generators or more in a plane: the hull decides */
        /* a parallelogram (vm counter-clockwise seen from outside) whose corners, as computed, are
           not exactly coplanar is two triangles for the exact hull: the diagonal that keeps it convex */
        P3 c4[4];
        for (int k = 0; k < 4; k++) c4[k] = P3(corners[3 * vm[k]], corners[3 * vm[k] + 1], corners[3 * vm[k] + 2]);
        if (CGAL::coplanar(c4[0], c4[1], c4[2], c4[3])) {
          fmask.push_back(vm);
          fnorm.push_back({nd[0], nd[1], nd[2]});
        } else if (CGAL::orientation(c4[0], c4[1], c4[2], c4[3]) == CGAL::POSITIVE) {
          fmask.push_back({vm[0], vm[1], vm[3]}); /* the fourth corner is outside (0, 1, 2) */
          fmask.push_back({vm[1], vm[2], vm[3]});
          fnorm.push_back({nd[0], nd[1], nd[2]});
          fnorm.push_back({nd[0], nd[1], nd[2]});
        } else {
          fmask.push_back({vm[0], vm[1], vm[2]});
          fmask.push_back({vm[0], vm[2], vm[3]});
          fnorm.push_back({nd[0], nd[1], nd[2]});
          fnorm.push_back({nd[0], nd[1], nd[2]});
        }
      }
    /* the vertices, sorted as the general hull sorts them, and the facets on them */
    std::vector<unsigned> vmask;
    for (auto &f : fmask) vmask.insert(vmask.end(), f.begin(), f.end());
    std::sort(vmask.begin(), vmask.end());
    vmask.erase(std::unique(vmask.begin(), vmask.end()), vmask.end());
    std::vector<std::array<double, 3>> sorted;
    for (unsigned mk : vmask) sorted.push_back({corners[3 * mk], corners[3 * mk + 1], corners[3 * mk + 2]});
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return general();
    std::vector<Facet> fac;
    for (size_t f = 0; f < fmask.size(); f++) {
      Facet F;
      for (unsigned mk : fmask[f]) {
        std::array<double, 3> p = {corners[3 * mk], corners[3 * mk + 1], corners[3 * mk + 2]};
        F.v.push_back((int)(std::lower_bound(sorted.begin(), sorted.end(), p) - sorted.begin()));
      }
      std::sort(F.v.begin(), F.v.end());
      for (int k = 0; k < 3; k++) F.nd[k] = fnorm[f][k];
      fac.push_back(F);
    }
    h->dim = 3;
    int r = canonical_facets(sorted, fac, h);
    if (r) {
      fc_hull_free(h);
      std::snprintf(err, errsz, "out of memory");
      return -1;
    }
    return 0;
  } catch (const std::exception &e) {
    fc_hull_free(h);
    std::snprintf(err, errsz, "zonotope: %s", e.what());
    return -1;
  }
}
